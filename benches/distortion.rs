//! Distortion benches at 86k faces: the summary of every measure, and the overlap check.

use uvlab::fixtures;

use criterion::{Criterion, criterion_group, criterion_main};
use uvlab::distortion::{self, MeasureOptions};
use uvlab::mesh::Topology;
use uvlab::param;

fn armadillo(c: &mut Criterion) {
    let (mesh, topology) = fixtures::armadillo_cut();
    let uvs = param::lscm(&mesh, &topology, &[]).unwrap().uvs;
    let layout = uvlab::mesh::UvLayout::single_chart(&mesh, &uvs);
    assert_eq!(
        distortion::overlapping_pairs(&mesh, &layout),
        distortion::overlapping_pairs_testing_all(&mesh, &layout)
    );
    let mut group = c.benchmark_group("armadillo cut, 86k faces");
    group.sample_size(20);
    group.bench_function("distortion summary (no overlaps)", |b| {
        b.iter(|| distortion::report(&mesh, &layout, MeasureOptions::default(), false))
    });
    group.bench_function(
        "distortion summary, first measure of the mesh (surface frames too)",
        |b| {
            b.iter(|| {
                distortion::forget_kept_frames();
                distortion::report(&mesh, &layout, MeasureOptions::default(), false)
            })
        },
    );
    group.bench_function("triangle maps only", |b| {
        b.iter(|| distortion::triangle_maps(&mesh, &layout))
    });
    group.bench_function("overlap check", |b| {
        b.iter(|| distortion::overlapping_pairs(&mesh, &layout))
    });
    group.bench_function("overlap check, every pair whose boxes meet", |b| {
        b.iter(|| distortion::overlapping_pairs_testing_all(&mesh, &layout))
    });
    group.bench_function("topology", |b| b.iter(|| Topology::build(&mesh)));
    group.finish();
}

criterion_group!(benches, armadillo);
criterion_main!(benches);
