//! ARAP (Liu et al. 2008) and its ASAP blend: properties from geometry. (Not yet a `--method`:
//! issue 10 wires it in. On camelhead it settles with about 3% of the triangles folded, from
//! LSCM, Tutte or harmonic starts alike; that wants a side-by-side run against libigl.)

use glam::DVec2;
use uvlab::distortion::{Measure, MeasureOptions, triangle_maps};
use uvlab::fixtures::{cone_patch, cylinder_patch, shared_mesh};
use uvlab::mesh::{Topology, TriMesh, UvLayout};
use uvlab::param::arap::{ArapOptions, arap};
use uvlab::param::{self, BoundaryShape, BoundarySpacing};

fn tutte_start(mesh: &TriMesh, topology: &Topology) -> Vec<DVec2> {
    param::tutte(
        mesh,
        topology,
        BoundaryShape::Circle,
        BoundarySpacing::ArcLength,
    )
    .unwrap()
    .uvs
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
