//! The non-linear methods, properties from geometry: ARAP (Liu et al. 2008) with its ASAP
//! blend, and SLIM (Rabinovich et al. 2017) with its energies, pins and stream.
//!
//! ARAP on camelhead settles with 727 folded triangles (3%); libigl's ARAP from its harmonic
//! start folds the same 727 (`tests/reference/make_libigl_slim_reference.py` prints it), so
//! that is ARAP's, not a bug of ours. SLIM folds none.

use glam::DVec2;
use uvlab::distortion::{Measure, MeasureOptions, triangle_maps};
use uvlab::fixtures::{cone_patch, cylinder_patch, shared_mesh};
use uvlab::mesh::{Topology, TriMesh, UvLayout};
use uvlab::param::arap::{ArapOptions, arap};
use uvlab::param::slim::{SlimEnergy, SlimOptions, SoftPinDrag, slim};
use uvlab::param::{self, Pin, folded_triangles};

fn tutte_start(mesh: &TriMesh, topology: &Topology) -> Vec<DVec2> {
    uvlab::fixtures::tutte_circle(mesh, topology)
}

/// The area-weighted mean of `measure`, with the UVs scaled to the surface's area first (as
/// `uvlab stats` does), so maps of different scales compare.
fn mean(mesh: &TriMesh, uvs: &[DVec2], measure: Measure) -> f64 {
    let layout = UvLayout::single_chart(mesh, uvs);
    let uv_area: f64 = (0..mesh.face_count())
        .map(|f| {
            let [a, b, c] = layout.face_uvs(uvlab::mesh::FaceId::from_index(f));
            0.5 * (b - a).perp_dot(c - a).abs()
        })
        .sum();
    let scale = (mesh.total_area() / uv_area).sqrt();
    let scaled: Vec<DVec2> = uvs.iter().map(|uv| *uv * scale).collect();
    let maps = triangle_maps(mesh, &UvLayout::single_chart(mesh, &scaled));
    let (sum, area) = maps.iter().fold((0.0, 0.0), |(s, a), t| {
        (
            s + measure.evaluate(t, MeasureOptions::default()) * t.area,
            a + t.area,
        )
    });
    sum / area
}

#[test]
fn arap_flattens_a_developable_patch_to_an_isometry() {
    for mesh in [cylinder_patch(10), cone_patch(10)] {
        let topology = Topology::build(&mesh);
        let start = tutte_start(&mesh, &topology);
        let before = mean(&mesh, &start, Measure::SymmetricDirichlet);
        let options = ArapOptions {
            iterations: 2000,
            tolerance: 1e-14,
            ..Default::default()
        };
        let result = arap(&mesh, &topology, &start, options, &mut |_| true).unwrap();
        let after = mean(&mesh, &result.uvs, Measure::SymmetricDirichlet);
        assert!(before > 1.1, "the Tutte start is distorted: {before}");
        assert!(
            after - 1.0 < 1e-6,
            "symmetric Dirichlet {after} after {} iterations",
            result.diagnostics.iterations
        );
    }
}

#[test]
fn arap_energy_never_increases() {
    let mesh = shared_mesh("camelhead.obj");
    let topology = Topology::build(&mesh);
    let start = param::lscm(&mesh, &topology, &[]).unwrap().uvs;
    let options = ArapOptions {
        iterations: 30,
        tolerance: 0.0,
        ..Default::default()
    };
    let result = arap(&mesh, &topology, &start, options, &mut |_| true).unwrap();
    let energies = &result.diagnostics.energies;
    assert_eq!(energies.len(), 30);
    for pair in energies.windows(2) {
        assert!(
            pair[1] <= pair[0] * (1.0 + 1e-12),
            "{} then {}",
            pair[0],
            pair[1]
        );
    }
    assert!(energies[29] < energies[0], "{energies:?}");
    // Closer to isometric than the start it came from (both at the surface's scale).
    let d = |uvs: &[DVec2]| mean(&mesh, uvs, Measure::StretchL2);
    assert!(
        d(&result.uvs) < d(&start),
        "{} vs {}",
        d(&result.uvs),
        d(&start)
    );
}

#[test]
fn asap_is_conformal_on_a_developable_patch() {
    let mesh = cone_patch(10);
    let topology = Topology::build(&mesh);
    let start = tutte_start(&mesh, &topology);
    let options = ArapOptions {
        iterations: 2000,
        rigidity: 0.0,
        tolerance: 1e-14,
    };
    let result = arap(&mesh, &topology, &start, options, &mut |_| true).unwrap();
    let ratio = mean(&mesh, &result.uvs, Measure::ConformalRatio);
    assert!(ratio - 1.0 < 1e-5, "conformal ratio {ratio}");
}

#[test]
fn a_stream_stopped_mid_run_keeps_the_last_iterate() {
    let mesh = cylinder_patch(8);
    let topology = Topology::build(&mesh);
    let start = tutte_start(&mesh, &topology);
    let mut seen = Vec::new();
    let result = arap(
        &mesh,
        &topology,
        &start,
        ArapOptions::default(),
        &mut |it| {
            seen.push((it.iteration, it.uvs.to_vec(), it.energy));
            it.iteration < 3
        },
    )
    .unwrap();
    assert_eq!(result.diagnostics.iterations, 3);
    assert_eq!(seen.len(), 3);
    assert_eq!(
        result.uvs, seen[2].1,
        "the result is the last iterate reported"
    );
}

#[test]
fn a_bad_start_is_a_named_error() {
    let mesh = cylinder_patch(4);
    let topology = Topology::build(&mesh);
    let mut start = tutte_start(&mesh, &topology);
    start[3] = DVec2::NAN;
    let error = arap(
        &mesh,
        &topology,
        &start,
        ArapOptions::default(),
        &mut |_| true,
    )
    .unwrap_err()
    .to_string();
    assert!(error.contains("finite UV"), "{error}");
}

#[test]
fn arap_on_a_sphere_cap_keeps_every_triangle_upright() {
    let mesh = uvlab::fixtures::sphere_cap(12, 36, 70.0);
    let topology = Topology::build(&mesh);
    let start = tutte_start(&mesh, &topology);
    let result = arap(
        &mesh,
        &topology,
        &start,
        ArapOptions::default(),
        &mut |_| true,
    )
    .unwrap();
    let flips = triangle_maps(&mesh, &UvLayout::single_chart(&mesh, &result.uvs))
        .iter()
        .filter(|t| t.flipped)
        .count();
    let d = |uvs: &[DVec2]| mean(&mesh, uvs, Measure::SymmetricDirichlet);
    assert_eq!(flips, 0);
    assert!(d(&result.uvs) < d(&start));
}

/// The area-weighted mean of (σ₁² + σ₁⁻² + σ₂² + σ₂⁻²)/4 at the map's own scale (the energy
/// SLIM minimizes; the library's measures rescale each chart first), from each triangle's
/// Jacobian in a frame of its own: ‖J‖²_F (1 + 1/det²)/4.
fn raw_symmetric_dirichlet(mesh: &TriMesh, uvs: &[DVec2]) -> f64 {
    let (mut sum, mut area) = (0.0, 0.0);
    for tri in &mesh.triangles {
        let [p0, p1, p2] = tri.map(|v| mesh.positions[v as usize]);
        let [w0, w1, w2] = tri.map(|v| uvs[v as usize]);
        let (e1, e2) = (p1 - p0, p2 - p0);
        let normal = e1.cross(e2);
        let x = e1.normalize();
        let y = normal.normalize().cross(x);
        let q = [[e1.dot(x), e2.dot(x)], [e1.dot(y), e2.dot(y)]];
        let det_q = q[0][0] * q[1][1] - q[0][1] * q[1][0];
        let inv = [
            [q[1][1] / det_q, -q[0][1] / det_q],
            [-q[1][0] / det_q, q[0][0] / det_q],
        ];
        let d = [[w1.x - w0.x, w2.x - w0.x], [w1.y - w0.y, w2.y - w0.y]];
        let j = |r: usize, c: usize| d[r][0] * inv[0][c] + d[r][1] * inv[1][c];
        let frobenius = j(0, 0).powi(2) + j(0, 1).powi(2) + j(1, 0).powi(2) + j(1, 1).powi(2);
        let det = j(0, 0) * j(1, 1) - j(0, 1) * j(1, 0);
        let a = 0.5 * normal.length();
        sum += a * frobenius * (1.0 + 1.0 / (det * det)) / 4.0;
        area += a;
    }
    sum / area
}

/// The area-weighted mean angle distortion of a single-chart map, in degrees.
fn mean_angle_distortion(mesh: &TriMesh, uvs: &[DVec2]) -> f64 {
    let maps = triangle_maps(mesh, &UvLayout::single_chart(mesh, uvs));
    let (sum, area) = maps.iter().fold((0.0, 0.0), |(s, a), t| {
        (s + t.angle_distortion_degrees * t.area, a + t.area)
    });
    sum / area
}

/// Asserts that one of a method's notes contains `needle`.
fn assert_note(diagnostics: &param::Diagnostics, needle: &str) {
    assert!(
        diagnostics.notes.iter().any(|n| n.contains(needle)),
        "no note with {needle:?}: {:?}",
        diagnostics.notes
    );
}

/// SLIM from Tutte with every iterate's energy, checking on the way that no iterate folds a
/// triangle and the energy never rises.
fn slim_checked(mesh: &TriMesh, options: SlimOptions, what: &str) -> Vec<DVec2> {
    let topology = Topology::build(mesh);
    let start = tutte_start(mesh, &topology);
    assert_eq!(
        folded_triangles(mesh, &start),
        0,
        "{what}: Tutte is injective"
    );
    let mut previous = f64::INFINITY;
    let result = slim(mesh, &topology, &start, &[], options, &mut |it| {
        assert_eq!(
            folded_triangles(mesh, it.uvs),
            0,
            "{what}: iteration {} folds",
            it.iteration
        );
        assert!(
            it.energy <= previous,
            "{what}: energy rose from {previous} to {} at iteration {}",
            it.energy,
            it.iteration
        );
        assert!(it.step > 0.0 && it.step <= 1.0, "{what}: step {}", it.step);
        previous = it.energy;
        true
    })
    .unwrap();
    assert!(result.uvs.iter().all(|uv| uv.is_finite()), "{what}");
    result.uvs
}

#[test]
fn slim_never_folds_and_never_raises_its_energy() {
    let options = SlimOptions {
        iterations: 30,
        tolerance: 0.0,
        ..Default::default()
    };
    for seed in 1..=4 {
        let mesh = uvlab::fixtures::perturbed_planar(12, seed, 0.8);
        slim_checked(&mesh, options, &format!("perturbed planar, seed {seed}"));
    }
    slim_checked(&uvlab::fixtures::obtuse_strip(), options, "obtuse strip");
    let cap = uvlab::fixtures::sphere_cap(12, 36, 70.0);
    for energy in [SlimEnergy::ExpSymmetricDirichlet, SlimEnergy::Conformal] {
        slim_checked(
            &cap,
            SlimOptions { energy, ..options },
            &format!("{energy:?}"),
        );
    }
}

#[test]
fn slim_on_camelhead_never_folds_and_lowers_the_energy() {
    let mesh = shared_mesh("camelhead.obj");
    let uvs = slim_checked(&mesh, SlimOptions::default(), "camelhead");
    let topology = Topology::build(&mesh);
    let start = tutte_start(&mesh, &topology);
    let d = |uvs: &[DVec2]| mean(&mesh, uvs, Measure::SymmetricDirichlet);
    assert!(d(&uvs) < 0.2 * d(&start), "{} from {}", d(&uvs), d(&start));
}

#[test]
fn slim_flattens_a_developable_patch_to_an_isometry() {
    for (mesh, what) in [(cylinder_patch(10), "cylinder"), (cone_patch(10), "cone")] {
        let options = SlimOptions {
            iterations: 200,
            tolerance: 1e-15,
            ..Default::default()
        };
        let uvs = slim_checked(&mesh, options, what);
        // SLIM's energy is scale-dependent: an isometry at the surface's own scale is the
        // only map with symmetric Dirichlet 1, so no rescaling here.
        let energy = raw_symmetric_dirichlet(&mesh, &uvs);
        assert!(energy - 1.0 < 1e-6, "{what}: symmetric Dirichlet {energy}");
    }
}

#[test]
fn slim_holds_hard_pins_and_meets_soft_ones_without_folding() {
    let mesh = uvlab::fixtures::flat_square(8);
    let topology = Topology::build(&mesh);
    let start = tutte_start(&mesh, &topology);
    let corner = |v: u32| Pin {
        vertex: uvlab::mesh::ChartVertexId(v),
        uv: start[v as usize],
    };
    // Hard: the two pins stay where the start has them.
    let hard = [corner(0), corner(80)];
    let result = slim(
        &mesh,
        &topology,
        &start,
        &hard,
        SlimOptions::default(),
        &mut |_| true,
    )
    .unwrap();
    for pin in &hard {
        assert_eq!(result.uvs[pin.vertex.index()], pin.uv);
    }
    // Hard pins the start does not meet are a named error.
    let moved = [Pin {
        uv: start[0] + DVec2::new(0.3, 0.0),
        ..hard[0]
    }];
    let error = slim(
        &mesh,
        &topology,
        &start,
        &moved,
        SlimOptions::default(),
        &mut |_| true,
    )
    .unwrap_err()
    .to_string();
    assert!(error.contains("soft pins"), "{error}");
    // Soft: a pin dragged far across the chart pulls it there, and nothing folds.
    let target = start[40] + DVec2::new(2.0, 1.0);
    let soft = [Pin {
        vertex: uvlab::mesh::ChartVertexId(40),
        uv: target,
    }];
    let options = SlimOptions {
        iterations: 100,
        soft_pin_weight: Some(1e5),
        ..Default::default()
    };
    let result = slim(&mesh, &topology, &start, &soft, options, &mut |it| {
        assert_eq!(folded_triangles(&mesh, it.uvs), 0);
        true
    })
    .unwrap();
    let miss = result.uvs[40].distance(target);
    assert!(miss < 1e-2, "the soft pin is {miss} from its target");
}

#[test]
fn slim_stream_stopped_mid_run_keeps_the_last_iterate() {
    let mesh = cylinder_patch(8);
    let topology = Topology::build(&mesh);
    let start = tutte_start(&mesh, &topology);
    let mut seen = Vec::new();
    let result = slim(
        &mesh,
        &topology,
        &start,
        &[],
        SlimOptions::default(),
        &mut |it| {
            seen.push(it.uvs.to_vec());
            it.iteration < 3
        },
    )
    .unwrap();
    assert_eq!(result.diagnostics.iterations, 3);
    assert_eq!(result.diagnostics.energies.len(), 3);
    assert_eq!(result.diagnostics.steps.len(), 3);
    assert_eq!(result.uvs, seen[2]);
}

#[test]
fn slim_refuses_a_folded_start_and_survives_degenerate_triangles() {
    let mesh = uvlab::fixtures::flat_square(6);
    let topology = Topology::build(&mesh);
    let mut start = tutte_start(&mesh, &topology);
    // Drag one interior vertex across its neighbours: its fan folds.
    start[24] += DVec2::new(0.5, 0.5);
    let error = slim(
        &mesh,
        &topology,
        &start,
        &[],
        SlimOptions::default(),
        &mut |_| true,
    )
    .unwrap_err()
    .to_string();
    assert!(error.contains("injective start"), "{error}");

    // Two vertices at the same 3D position: the triangles between them have no area.
    let mut degenerate = uvlab::fixtures::flat_square(6);
    degenerate.positions[9] = degenerate.positions[8];
    let topology = Topology::build(&degenerate);
    let start = tutte_start(&degenerate, &topology);
    let result = slim(
        &degenerate,
        &topology,
        &start,
        &[],
        SlimOptions::default(),
        &mut |_| true,
    )
    .unwrap();
    assert!(result.uvs.iter().all(|uv| uv.is_finite()));
    assert_note(&result.diagnostics, "without area");
}

/// libigl's SLIM (symmetric Dirichlet, 20 iterations, the same Tutte start) on camelhead, from
/// tests/reference/make_libigl_slim_reference.py: the same start energy, and after 20
/// iterations an energy within 1% of libigl's and no higher than 1% above it.
#[test]
fn slim_agrees_with_libigl_on_camelhead() {
    let reference: serde_json::Value =
        serde_json::from_str(include_str!("reference/camelhead-libigl-slim.json")).unwrap();
    let theirs: Vec<f64> = reference["energies"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e.as_f64().unwrap())
        .collect();
    let mesh = shared_mesh("camelhead.obj");
    let topology = Topology::build(&mesh);
    let start = uvlab::fixtures::tutte_unit_circle(&mesh, &topology);
    let start_energy = raw_symmetric_dirichlet(&mesh, &start);
    assert!(
        (start_energy - theirs[0]).abs() < 1e-6 * theirs[0],
        "start energy {start_energy}, libigl's {}",
        theirs[0]
    );
    let options = SlimOptions {
        iterations: 20,
        tolerance: 0.0,
        ..Default::default()
    };
    let result = slim(&mesh, &topology, &start, &[], options, &mut |_| true).unwrap();
    let ours = *result.diagnostics.energies.last().unwrap();
    let measured = raw_symmetric_dirichlet(&mesh, &result.uvs);
    assert!(
        (ours - measured).abs() < 1e-9 * ours,
        "reported {ours}, measured {measured}"
    );
    let libigl = theirs[20];
    assert_eq!(result.diagnostics.energies.len(), 20);
    assert!(
        (ours - libigl).abs() < 0.01 * libigl,
        "after 20 iterations: ours {ours}, libigl {libigl}"
    );
}

/// ABF++ with its default options, no pins and no listener.
fn abf_unpinned(mesh: &TriMesh, topology: &Topology) -> param::ParamResult {
    use uvlab::param::abf::{AbfOptions, abf};
    abf(
        mesh,
        topology,
        &[],
        AbfOptions::default(),
        false,
        &mut |_| true,
    )
    .unwrap()
}

/// Per-triangle and per-interior-vertex angle sums of ABF++'s angles, worst error of each.
fn angle_sum_errors(mesh: &TriMesh, topology: &Topology, angles: &[[f64; 3]]) -> (f64, f64) {
    let mut boundary = vec![false; mesh.vertex_count()];
    for &v in topology.boundary_loops.iter().flatten() {
        boundary[v as usize] = true;
    }
    let mut sums = vec![0.0; mesh.vertex_count()];
    let mut triangle = 0.0f64;
    for (tri, a) in mesh.triangles.iter().zip(angles) {
        triangle = triangle.max((a.iter().sum::<f64>() - std::f64::consts::PI).abs());
        for k in 0..3 {
            sums[tri[k] as usize] += a[k];
        }
    }
    let vertex = (0..mesh.vertex_count())
        .filter(|&v| !boundary[v])
        .map(|v| (sums[v] - std::f64::consts::TAU).abs())
        .fold(0.0, f64::max);
    (triangle, vertex)
}

#[test]
fn abf_angles_close_up_around_every_triangle_and_interior_vertex() {
    use uvlab::param::abf::{AbfOptions, abf_angles};
    for (mesh, what) in [
        (uvlab::fixtures::sphere_cap(12, 36, 70.0), "sphere cap"),
        (shared_mesh("camelhead.obj"), "camelhead"),
    ] {
        let topology = Topology::build(&mesh);
        let angles =
            abf_angles(&mesh, &topology, AbfOptions::default(), &mut |_, _, _| true).unwrap();
        assert!(angles.converged, "{what}: {:?}", angles.residuals);
        let (triangle, vertex) = angle_sum_errors(&mesh, &topology, &angles.angles);
        assert!(
            triangle < 1e-8 && vertex < 1e-8,
            "{what}: {triangle:e} {vertex:e}"
        );
        // The sphere is curved: the angles had to move, so the constraints did something.
        let result = abf_unpinned(&mesh, &topology);
        assert_eq!(folded_triangles(&mesh, &result.uvs), 0, "{what}");
        assert!(result.uvs.iter().all(|uv| uv.is_finite()));
    }
}

#[test]
fn abf_recovers_a_developable_patch_and_falls_back_when_it_cannot_converge() {
    use uvlab::param::abf::{AbfOptions, abf, abf_angles};
    let mesh = cone_patch(10);
    let topology = Topology::build(&mesh);
    let angles = abf_angles(&mesh, &topology, AbfOptions::default(), &mut |_, _, _| true).unwrap();
    for (tri, a) in mesh.triangles.iter().zip(&angles.angles) {
        for k in 0..3 {
            let p = tri.map(|v| mesh.positions[v as usize]);
            let own = (p[(k + 1) % 3] - p[k]).angle_between(p[(k + 2) % 3] - p[k]);
            assert!((a[k] - own).abs() < 1e-9, "{} vs {own}", a[k]);
        }
    }
    let result = abf_unpinned(&mesh, &topology);
    let ratio = mean(&mesh, &result.uvs, Measure::ConformalRatio);
    let symmetric = mean(&mesh, &result.uvs, Measure::SymmetricDirichlet);
    assert!(
        ratio - 1.0 < 1e-6 && symmetric - 1.0 < 1e-6,
        "{ratio} {symmetric}"
    );

    // No Newton step allowed on a curved patch: not converged, LSCM instead, and said.
    let cap = uvlab::fixtures::sphere_cap(8, 24, 60.0);
    let topology = Topology::build(&cap);
    let result = abf(
        &cap,
        &topology,
        &[],
        AbfOptions { iterations: 0 },
        false,
        &mut |_| true,
    )
    .unwrap();
    let lscm = param::lscm(&cap, &topology, &[]).unwrap();
    assert_eq!(result.uvs, lscm.uvs);
    assert_note(&result.diagnostics, "fell back to LSCM");
}

/// Blender 5.0's "angle based" unwrap (its ABF++) on camelhead has a mean angle distortion of
/// 1.6149° (tests/reference/camelhead-blender.json, from benches/peers/blender_unwrap.py);
/// ours must be no higher, with no flip.
#[test]
fn abf_on_camelhead_distorts_angles_no_more_than_blender() {
    let reference: serde_json::Value =
        serde_json::from_str(include_str!("reference/camelhead-blender.json")).unwrap();
    let blender = reference["angle_based"]["angle_distortion_mean_degrees"]
        .as_f64()
        .unwrap();
    let mesh = shared_mesh("camelhead.obj");
    let topology = Topology::build(&mesh);
    let result = abf_unpinned(&mesh, &topology);
    assert_eq!(folded_triangles(&mesh, &result.uvs), 0);
    let ours = mean_angle_distortion(&mesh, &result.uvs);
    assert!(ours <= blender, "ours {ours}°, Blender's {blender}°");
    // And lower than LSCM's on the surface's own angles, which ABF++ starts from.
    let lscm = param::lscm(&mesh, &topology, &[]).unwrap();
    let theirs = mean_angle_distortion(&mesh, &lscm.uvs);
    assert!(ours < theirs, "ours {ours}°, LSCM's {theirs}°");
}

#[test]
fn abf_streams_each_newton_step_and_a_stop_keeps_the_angles_reached() {
    use uvlab::param::abf::{AbfOptions, abf};
    // Camelhead takes six steps (a sphere cap only one).
    let mesh = shared_mesh("camelhead.obj");
    let topology = Topology::build(&mesh);
    let mut seen = Vec::new();
    let result = abf(
        &mesh,
        &topology,
        &[],
        AbfOptions::default(),
        true,
        &mut |it| {
            assert_eq!(it.uvs.len(), mesh.vertex_count());
            assert_eq!(folded_triangles(&mesh, it.uvs), 0);
            seen.push((it.energy, it.uvs.to_vec()));
            it.iteration < 2
        },
    )
    .unwrap();
    assert_eq!(seen.len(), 2, "stopped within one step");
    assert_eq!(result.diagnostics.iterations, 2);
    assert_eq!(result.uvs, seen[1].1, "the result is the last step's map");
    assert!(
        seen[1].0 < seen[0].0,
        "the residual falls: {} then {}",
        seen[0].0,
        seen[1].0
    );
}

/// A pin dragged under SLIM: from a SLIM map, one pin is pulled three chart-widths away over
/// 40 frames of two iterations each while another holds. No frame folds a triangle, the
/// dragged vertex follows the pointer, and the held one stays put.
#[test]
fn a_soft_pin_drag_under_slim_never_folds_and_follows_the_pointer() {
    let mesh = uvlab::fixtures::perturbed_planar(16, 11, 0.3);
    let topology = Topology::build(&mesh);
    let start = slim(
        &mesh,
        &topology,
        &tutte_start(&mesh, &topology),
        &[],
        SlimOptions::default(),
        &mut |_| true,
    )
    .unwrap()
    .uvs;
    let boundary = &topology.boundary_loops[0];
    let (held, dragged) = (boundary[0] as usize, boundary[boundary.len() / 2] as usize);
    let pin = |v: usize| Pin {
        vertex: uvlab::mesh::ChartVertexId::from_index(v),
        uv: start[v],
    };
    let mut drag = SoftPinDrag::new(
        mesh.clone(),
        &start,
        &[pin(held), pin(dragged)],
        SlimEnergy::SymmetricDirichlet,
    )
    .unwrap();
    let width = start
        .iter()
        .map(|uv| uv.x)
        .fold(f64::NEG_INFINITY, f64::max)
        - start.iter().map(|uv| uv.x).fold(f64::INFINITY, f64::min);
    let away = (start[dragged] - start[held]).normalize() * 3.0 * width;
    let mut target = start[dragged];
    for frame in 1..=40 {
        target = start[dragged] + away * (frame as f64 / 40.0);
        let uvs = drag.step(&[start[held], target], 2).unwrap().to_vec();
        assert_eq!(folded_triangles(&mesh, &uvs), 0, "frame {frame} folds");
    }
    let uvs = drag.step(&[start[held], target], 20).unwrap().to_vec();
    assert_eq!(folded_triangles(&mesh, &uvs), 0);
    assert!(
        uvs[dragged].distance(target) < 0.01 * width,
        "dragged pin at {:?}, pointer at {target:?}",
        uvs[dragged]
    );
    assert!(uvs[held].distance(start[held]) < 0.01 * width);
}

/// Writes the cut armadillo the benches use to `target/armadillo-cut.obj`, for
/// `tests/reference/make_libigl_slim_reference.py target/armadillo-cut.obj` to time libigl on
/// the same disk: `cargo test --release --test nonlinear -- --ignored write_the_cut_armadillo`.
#[test]
#[ignore = "a tool for the peer comparison, not a check"]
fn write_the_cut_armadillo() {
    use std::fmt::Write;
    let (mesh, _) = uvlab::fixtures::armadillo_cut();
    let mut text = String::new();
    for p in &mesh.positions {
        writeln!(text, "v {} {} {}", p.x, p.y, p.z).unwrap();
    }
    for t in &mesh.triangles {
        writeln!(text, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1).unwrap();
    }
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/armadillo-cut.obj");
    std::fs::write(&path, text).unwrap();
}
