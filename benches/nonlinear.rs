//! The non-linear methods' benches, for the aims of the non-linear methods issue: SLIM (20
//! iterations, symmetric Dirichlet, from Tutte), ARAP (100 iterations, from LSCM) and ABF++ on
//! camelhead and the cut armadillo, beside libigl's bare calls measured in the same run by
//! tests/reference/make_libigl_slim_reference.py. The start map is computed once, outside the
//! timed loop, as libigl's is.

use criterion::{Criterion, criterion_group, criterion_main};
use uvlab::fixtures;
use uvlab::mesh::{Topology, TriMesh};
use uvlab::param;
use uvlab::param::abf::{AbfOptions, abf};
use uvlab::param::arap::{ArapOptions, arap};
use uvlab::param::slim::{SlimOptions, slim};

fn slim_runs(c: &mut Criterion, group: &str, mesh: &TriMesh, topology: &Topology) {
    let start = fixtures::tutte_unit_circle(mesh, topology);
    let mut group = c.benchmark_group(group);
    group.sample_size(10);
    for iterations in [1, 20] {
        let options = SlimOptions {
            iterations,
            tolerance: 0.0,
            ..Default::default()
        };
        group.bench_function(format!("slim {iterations} iterations"), |b| {
            b.iter(|| slim(mesh, topology, &start, &[], options, &mut |_| true).unwrap())
        });
    }
    let lscm = param::lscm(mesh, topology, &[]).unwrap().uvs;
    let options = ArapOptions {
        iterations: 100,
        tolerance: 0.0,
        ..Default::default()
    };
    group.bench_function("arap 100 iterations", |b| {
        b.iter(|| arap(mesh, topology, &lscm, options, &mut |_| true).unwrap())
    });
    group.bench_function("abf++ with the angle-based lscm", |b| {
        b.iter(|| {
            abf(
                mesh,
                topology,
                &[],
                AbfOptions::default(),
                false,
                &mut |_| true,
            )
            .unwrap()
        })
    });
    group.finish();
}

fn camelhead(c: &mut Criterion) {
    let mesh = fixtures::shared_mesh("camelhead.obj");
    let topology = Topology::build(&mesh);
    slim_runs(c, "camelhead", &mesh, &topology);
}

fn armadillo(c: &mut Criterion) {
    let (mesh, topology) = fixtures::armadillo_cut();
    slim_runs(c, "armadillo cut", &mesh, &topology);
}

criterion_group!(benches, camelhead, armadillo);
criterion_main!(benches);
