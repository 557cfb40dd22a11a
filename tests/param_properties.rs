//! Properties of the parametrization methods that follow from geometry, not numbers copied from
//! the output.

mod common;

use glam::{DVec2, DVec3};
use uvlab::distortion::{Measure, MeasureOptions, triangle_maps};
use uvlab::linalg::operators::EdgeWeights;
use uvlab::mesh::{ChartVertexId, Topology, TriMesh, UvLayout};
use uvlab::param::{self, BoundaryShape, BoundarySpacing, Pin};

use uvlab::fixtures::{cone_patch, cylinder_patch, grid, obtuse_strip, perturbed_planar};

fn layout_of(mesh: &TriMesh, uvs: &[DVec2]) -> UvLayout {
    UvLayout::single_chart(mesh, uvs)
}

fn flipped(mesh: &TriMesh, uvs: &[DVec2]) -> usize {
    triangle_maps(mesh, &layout_of(mesh, uvs))
        .iter()
        .filter(|t| t.flipped || t.degenerate)
        .count()
}

/// Largest deviation from 1 of the conformal ratio and the area ratio over all triangles.
fn worst_isometry_error(mesh: &TriMesh, uvs: &[DVec2]) -> f64 {
    triangle_maps(mesh, &layout_of(mesh, uvs))
        .iter()
        .map(|t| {
            let options = MeasureOptions::default();
            let ratio = Measure::ConformalRatio.evaluate(t, options);
            let area = Measure::AreaRatio.evaluate(t, options);
            (ratio - 1.0).abs().max((area - 1.0).abs())
        })
        .fold(0.0, f64::max)
}

#[test]
fn developable_surfaces_flatten_without_distortion_under_lscm_and_scp() {
    for (name, mesh) in [("cylinder", cylinder_patch(12)), ("cone", cone_patch(12))] {
        let topology = Topology::build(&mesh);
        let lscm = param::lscm(&mesh, &topology, &[]).unwrap();
        assert!(lscm.diagnostics.automatic_pins);
        let error = worst_isometry_error(&mesh, &lscm.uvs);
        assert!(error < 1e-6, "{name} LSCM: {error}");
        let scp = param::spectral_conformal(&mesh, &topology).unwrap();
        let error = worst_isometry_error(&mesh, &scp.uvs);
        assert!(error < 1e-6, "{name} SCP: {error}");
        // Not a tautology: a fixed boundary does distort it.
        let tutte = param::tutte(
            &mesh,
            &topology,
            BoundaryShape::Circle,
            BoundarySpacing::ArcLength,
        )
        .unwrap();
        assert!(
            worst_isometry_error(&mesh, &tutte.uvs) > 0.1,
            "{name} Tutte should distort"
        );
    }
}

#[test]
fn lscm_is_invariant_to_a_similarity_of_its_pins_and_honours_them() {
    let mesh = grid(10, |s, t| {
        DVec3::new(s, t, 0.3 * (s * s - t * t) + 0.2 * s * t)
    });
    let topology = Topology::build(&mesh);
    let pins = [
        Pin {
            vertex: ChartVertexId(0),
            uv: DVec2::new(0.1, 0.2),
        },
        Pin {
            vertex: ChartVertexId(120),
            uv: DVec2::new(1.3, 0.9),
        },
    ];
    let base = param::lscm(&mesh, &topology, &pins).unwrap();
    assert!(!base.diagnostics.automatic_pins);
    for pin in &pins {
        assert_eq!(base.uvs[pin.vertex.index()], pin.uv, "pinned vertex moved");
    }
    // Rotate by 40°, scale by 2.5, translate: the whole result must follow.
    let similarity =
        |p: DVec2| DVec2::from_angle(40f64.to_radians()).rotate(p) * 2.5 + DVec2::new(-3.0, 7.0);
    let moved: Vec<Pin> = pins
        .iter()
        .map(|p| Pin {
            vertex: p.vertex,
            uv: similarity(p.uv),
        })
        .collect();
    let result = param::lscm(&mesh, &topology, &moved).unwrap();
    for (a, b) in base.uvs.iter().zip(&result.uvs) {
        assert!((similarity(*a) - *b).length() < 1e-9, "{a} → {b}");
    }
    assert!(
        base.diagnostics.residual < 1e-9,
        "residual {}",
        base.diagnostics.residual
    );
}

#[test]
fn dragging_a_pin_only_back_substitutes_and_matches_a_fresh_solve() {
    let mesh = grid(12, |s, t| DVec3::new(s, t, (3.0 * s).sin() * 0.2));
    let topology = Topology::build(&mesh);
    let solver = param::LscmSolver::new(
        &mesh,
        &topology,
        &[0, 168],
        param::lscm::LscmOrdering::default(),
    )
    .unwrap();
    for target in [
        DVec2::new(1.0, 0.0),
        DVec2::new(0.7, 0.4),
        DVec2::new(-0.2, 1.1),
    ] {
        let dragged = solver.solve(&[DVec2::ZERO, target]);
        let fresh = param::lscm(
            &mesh,
            &topology,
            &[
                Pin {
                    vertex: ChartVertexId(0),
                    uv: DVec2::ZERO,
                },
                Pin {
                    vertex: ChartVertexId(168),
                    uv: target,
                },
            ],
        )
        .unwrap();
        assert_eq!(dragged[168], target);
        for (a, b) in dragged.iter().zip(&fresh.uvs) {
            assert!((*a - *b).length() < 1e-10);
        }
    }
    // The orderings give the same solution.
    let vertex_graph = param::LscmSolver::new(
        &mesh,
        &topology,
        &[0, 168],
        param::lscm::LscmOrdering::VertexGraph,
    )
    .unwrap();
    for (a, b) in vertex_graph
        .solve(&[DVec2::ZERO, DVec2::X])
        .iter()
        .zip(&solver.solve(&[DVec2::ZERO, DVec2::X]))
    {
        assert!((*a - *b).length() < 1e-10);
    }
}

#[test]
fn tutte_and_mean_value_never_flip_with_a_convex_boundary() {
    let camelhead = uvlab::io::load(&common::shared_mesh("camelhead.obj"))
        .unwrap()
        .mesh;
    let mut meshes: Vec<(String, TriMesh)> = vec![
        ("camelhead".into(), camelhead),
        ("obtuse".into(), obtuse_strip()),
    ];
    for seed in 1..=6u64 {
        meshes.push((
            format!("perturbed {seed}"),
            perturbed_planar(14, seed * 7919, 0.9),
        ));
    }
    for (name, mesh) in &meshes {
        let topology = Topology::build(mesh);
        for shape in [BoundaryShape::Circle, BoundaryShape::Square] {
            for spacing in [BoundarySpacing::Uniform, BoundarySpacing::ArcLength] {
                let tutte = param::tutte(mesh, &topology, shape, spacing).unwrap();
                assert_eq!(
                    flipped(mesh, &tutte.uvs),
                    0,
                    "{name} Tutte {shape:?} {spacing:?}"
                );
                let mvc = param::mean_value(mesh, &topology, shape, spacing).unwrap();
                assert_eq!(
                    flipped(mesh, &mvc.uvs),
                    0,
                    "{name} mean value {shape:?} {spacing:?}"
                );
            }
        }
    }
}

#[test]
fn negative_cotan_weights_are_reported() {
    let mesh = obtuse_strip();
    let topology = Topology::build(&mesh);
    let harmonic = param::harmonic(
        &mesh,
        &topology,
        BoundaryShape::Circle,
        BoundarySpacing::ArcLength,
    )
    .unwrap();
    assert!(harmonic.diagnostics.negative_cotan_weights > 0);
    assert!(
        harmonic
            .diagnostics
            .notes
            .iter()
            .any(|n| n.contains("negative cotan"))
    );
    let regular = grid(6, |s, t| DVec3::new(s, t, 0.0));
    let result = param::harmonic(
        &regular,
        &Topology::build(&regular),
        BoundaryShape::Circle,
        BoundarySpacing::Uniform,
    )
    .unwrap();
    assert_eq!(result.diagnostics.negative_cotan_weights, 0);
}

#[test]
fn planar_mesh_with_its_own_boundary_reproduces_itself() {
    for seed in [3u64, 11, 29] {
        // Vertices move at most 0.28 of a cell: less than the smallest altitude (0.71), so the
        // planar mesh stays an embedding, which linear precision needs.
        let mut mesh = perturbed_planar(10, seed, 0.4);
        mesh.positions.iter_mut().for_each(|p| p.z = 0.0);
        let topology = Topology::build(&mesh);
        let own: Vec<DVec2> = mesh.positions.iter().map(|p| p.truncate()).collect();
        assert_eq!(
            flipped(&mesh, &own),
            0,
            "the test mesh itself must not fold"
        );
        let boundary = &topology.boundary_loops[0];
        let fixed: Vec<(u32, DVec2)> = boundary
            .iter()
            .map(|&v| (v, mesh.positions[v as usize].truncate()))
            .collect();
        for weights in [EdgeWeights::Cotan, EdgeWeights::MeanValue] {
            let result = param::fixed_boundary(&mesh, &topology, weights, &fixed).unwrap();
            for (uv, p) in result.uvs.iter().zip(&mesh.positions) {
                assert!(
                    (*uv - p.truncate()).length() < 1e-10,
                    "{weights:?} seed {seed}: {uv} vs {p}"
                );
            }
        }
        // Uniform weights do not have linear precision on an irregular mesh.
        let tutte = param::fixed_boundary(&mesh, &topology, EdgeWeights::Uniform, &fixed).unwrap();
        let moved = tutte
            .uvs
            .iter()
            .zip(&mesh.positions)
            .any(|(uv, p)| (*uv - p.truncate()).length() > 1e-4);
        assert!(moved);
    }
}

#[test]
fn lscm_is_resolution_independent() {
    // The same curved patch at two resolutions; the fine grid contains the coarse vertices.
    let shape = |s: f64, t: f64| {
        DVec3::new(
            s,
            t,
            0.5 * (s - 0.5).powi(2) - 0.4 * (t - 0.5).powi(2) + 0.3 * s * t,
        )
    };
    let (coarse_n, fine_n) = (8, 32);
    let coarse = grid(coarse_n, shape);
    let fine = grid(fine_n, shape);
    let corner = |n: usize| (n * (n + 1) + n) as u32; // vertex (n, n)
    let run = |mesh: &TriMesh, n: usize| {
        let pins = [
            Pin {
                vertex: ChartVertexId(0),
                uv: DVec2::ZERO,
            },
            Pin {
                vertex: ChartVertexId(corner(n)),
                uv: DVec2::ONE,
            },
        ];
        param::lscm(mesh, &Topology::build(mesh), &pins)
            .unwrap()
            .uvs
    };
    let (coarse_uv, fine_uv) = (run(&coarse, coarse_n), run(&fine, fine_n));
    let step = fine_n / coarse_n;
    let mut worst: f64 = 0.0;
    for j in 0..=coarse_n {
        for i in 0..=coarse_n {
            let a = coarse_uv[j * (coarse_n + 1) + i];
            let b = fine_uv[(j * step) * (fine_n + 1) + i * step];
            worst = worst.max((a - b).length());
        }
    }
    // The pins are √2 apart: shared vertices agree to within 1% of that.
    assert!(worst < 0.014, "coarse and fine LSCM differ by {worst}");
    let mean_ratio = |mesh: &TriMesh, uvs: &[DVec2]| {
        let maps = triangle_maps(mesh, &layout_of(mesh, uvs));
        let total: f64 = maps.iter().map(|t| t.area).sum();
        maps.iter()
            .map(|t| t.area * Measure::ConformalRatio.evaluate(t, MeasureOptions::default()))
            .sum::<f64>()
            / total
    };
    let (a, b) = (mean_ratio(&coarse, &coarse_uv), mean_ratio(&fine, &fine_uv));
    assert!(
        a < 1.02 && b < 1.02 && (a - b).abs() < 0.01,
        "mean conformal ratio {a} vs {b}"
    );
}

#[test]
fn non_disk_charts_are_refused_with_a_reason() {
    let tetrahedron = uvlab::fixtures::tetrahedron();
    let topology = Topology::build(&tetrahedron);
    let error = param::lscm(&tetrahedron, &topology, &[])
        .unwrap_err()
        .to_string();
    assert!(error.contains("closed"), "{error}");
    let error = param::tutte(
        &tetrahedron,
        &topology,
        BoundaryShape::Circle,
        BoundarySpacing::Uniform,
    )
    .unwrap_err()
    .to_string();
    assert!(error.contains("not a disk"), "{error}");
}
