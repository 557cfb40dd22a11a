//! Parametrization benches: the targets of the parametrization-core issue, side by side with
//! the libigl figures in docs/PERFORMANCE.md.

use uvlab::fixtures;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec2;
use uvlab::mesh::{ChartVertexId, Topology};
use uvlab::param::lscm::{LscmOrdering, LscmSolver};
use uvlab::param::{self, BoundaryShape, BoundarySpacing, Pin};

fn camelhead(c: &mut Criterion) {
    let mesh = fixtures::shared_mesh("camelhead.obj");
    let topology = Topology::build(&mesh);
    let pins = [
        Pin {
            vertex: ChartVertexId(3261),
            uv: DVec2::ZERO,
        },
        Pin {
            vertex: ChartVertexId(4359),
            uv: DVec2::X,
        },
    ];
    let mut group = c.benchmark_group("camelhead");
    group.sample_size(20);
    group.bench_function("lscm", |b| {
        b.iter(|| param::lscm(&mesh, &topology, &pins).unwrap())
    });
    group.bench_function(
        "lscm, first solve of the pattern (ordering and analysis too)",
        |b| {
            b.iter(|| {
                uvlab::param::lscm::forget_kept_analyses();
                param::lscm(&mesh, &topology, &pins).unwrap()
            })
        },
    );
    group.bench_function(
        "lscm, AMD on the full matrix (the default before the Schur complement)",
        |b| {
            b.iter(|| {
                let solver =
                    LscmSolver::new(&mesh, &topology, &[3261, 4359], LscmOrdering::FullMatrix)
                        .unwrap();
                let uvs = solver.solve(&[DVec2::ZERO, DVec2::X]);
                solver.residual(&uvs)
            })
        },
    );
    group.bench_function("lscm vertex-graph ordering", |b| {
        b.iter(|| {
            LscmSolver::new(&mesh, &topology, &[3261, 4359], LscmOrdering::VertexGraph)
                .unwrap()
                .solve(&[DVec2::ZERO, DVec2::X])
        })
    });
    group.bench_function("harmonic", |b| {
        b.iter(|| {
            param::harmonic(
                &mesh,
                &topology,
                BoundaryShape::Circle,
                BoundarySpacing::ArcLength,
            )
            .unwrap()
        })
    });
    group.bench_function("tutte", |b| {
        b.iter(|| {
            param::tutte(
                &mesh,
                &topology,
                BoundaryShape::Circle,
                BoundarySpacing::ArcLength,
            )
            .unwrap()
        })
    });
    group.bench_function("mean value", |b| {
        b.iter(|| {
            param::mean_value(
                &mesh,
                &topology,
                BoundaryShape::Circle,
                BoundarySpacing::ArcLength,
            )
            .unwrap()
        })
    });
    group.bench_function("spectral conformal", |b| {
        b.iter(|| param::spectral_conformal(&mesh, &topology).unwrap())
    });
    group.finish();
}

fn armadillo(c: &mut Criterion) {
    let (mesh, topology) = fixtures::armadillo_cut();
    let boundary = &topology.boundary_loops[0];
    let (a, b) = (boundary[0], boundary[boundary.len() / 2]);
    let mut group = c.benchmark_group("armadillo cut");
    group.sample_size(10);
    let pins = [
        Pin {
            vertex: ChartVertexId(a),
            uv: DVec2::ZERO,
        },
        Pin {
            vertex: ChartVertexId(b),
            uv: DVec2::X,
        },
    ];
    group.bench_function("lscm", |bench| {
        bench.iter(|| param::lscm(&mesh, &topology, &pins).unwrap())
    });
    let solver = LscmSolver::new(&mesh, &topology, &[a, b], LscmOrdering::default()).unwrap();
    let mut step = 0.0;
    group.bench_function("move a pin (back-substitution)", |bench| {
        bench.iter(|| {
            step += 1e-3;
            solver.solve(&[DVec2::ZERO, DVec2::new(1.0, step)])
        })
    });
    group.finish();
}

criterion_group!(benches, camelhead, armadillo);
criterion_main!(benches);
