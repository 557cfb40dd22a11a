//! The teaching views' arithmetic, without a window: the histogram that the editor brushes,
//! and the legend's scale it lies on.

use uvlab::distortion::Measure;
use uvlab::distortion::histogram::Histogram;
use uvlab::fixtures::shared_mesh;
use uvlab::mesh::Topology;
use uvlab::render::heat_scale::{HeatRange, HeatScale};
use uvlab::render::scene::face_values;
use uvlab::unwrap::pipeline::{self, Progress};
use uvlab::unwrap::{Method, Settings};

/// Camelhead under LSCM: long tails in every measure, so all three kinds of bin are used.
fn camelhead_lscm() -> (uvlab::mesh::TriMesh, pipeline::Outcome) {
    let mesh = shared_mesh("camelhead.obj");
    let topology = Topology::build(&mesh);
    let settings = Settings {
        method: Method::Lscm,
        ..Default::default()
    };
    let outcome = pipeline::compute(&mesh, &topology, &settings, &Progress::default()).unwrap();
    (mesh, outcome)
}

fn surface_area(mesh: &uvlab::mesh::TriMesh) -> f64 {
    mesh.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| mesh.positions[v as usize]);
            0.5 * (b - a).cross(c - a).length()
        })
        .sum()
}

/// The histogram on the legend's axis, for `measure`, with 40 bins between the ends.
fn histogram_of(outcome: &pipeline::Outcome, measure: Measure) -> (Vec<f64>, Histogram) {
    let values = face_values(&outcome.maps, measure);
    let areas: Vec<f64> = outcome.maps.iter().map(|m| m.area).collect();
    let scale = HeatScale::new(measure, &values, &areas, HeatRange::Auto);
    let histogram = Histogram::new(&values, &areas, scale.low, scale.high, 40, scale.is_log());
    (values, histogram)
}

#[test]
fn histogram_bins_sum_to_the_surface_area() {
    let (mesh, outcome) = camelhead_lscm();
    let area = surface_area(&mesh);
    for measure in [
        Measure::ConformalRatio,
        Measure::Dirichlet,
        Measure::AreaRatio,
        Measure::AngleDistortion,
    ] {
        let (_, histogram) = histogram_of(&outcome, measure);
        let counted = histogram.total() + histogram.undefined_area;
        assert!(
            (counted - area).abs() <= 1e-9 * area,
            "{measure:?}: bins hold {counted}, the surface is {area}"
        );
        let inner: f64 = histogram.area[1..=40].iter().sum();
        assert!(
            inner > 0.5 * area,
            "{measure:?}: most of the area is on the bar"
        );
        assert!(
            histogram.area[41] > 0.0,
            "{measure:?}: the tail above the 95th percentile has its own bin"
        );
    }
}

/// Brushing bins selects the faces whose values lie in those bins' value range, and no
/// other: checked against the ranges themselves, not against `bin_of`.
#[test]
fn brushing_a_bin_range_selects_exactly_the_triangles_in_it() {
    let (_, outcome) = camelhead_lscm();
    for measure in [Measure::ConformalRatio, Measure::Dirichlet] {
        let (values, histogram) = histogram_of(&outcome, measure);
        for (first, last) in [(1, 1), (5, 12), (30, 40), (38, 41), (0, 3)] {
            let low = if first == 0 {
                f64::NEG_INFINITY
            } else {
                histogram.bin_range(first).0
            };
            let high = if last == 41 {
                f64::INFINITY
            } else {
                histogram.bin_range(last).1
            };
            let brushed = histogram.faces_in(&values, first, last);
            let brushed_set: std::collections::BTreeSet<u32> = brushed.iter().copied().collect();
            let mut within = 0;
            for (f, &v) in values.iter().enumerate() {
                let inside = v >= low && (v < high || (v == high && last >= 40));
                // A value within a rounding step of a bin edge may fall on either side.
                let near_edge = (v - low).abs() <= 1e-12 * v.abs().max(1.0)
                    || (v - high).abs() <= 1e-12 * v.abs().max(1.0);
                if near_edge {
                    continue;
                }
                assert_eq!(
                    brushed_set.contains(&(f as u32)),
                    inside,
                    "{measure:?} bins {first}..={last}: face {f} with value {v} (range {low}..{high})"
                );
                within += inside as usize;
            }
            assert!(
                first == 0 || within > 0,
                "{measure:?} bins {first}..={last} hold triangles"
            );
        }
    }
}

/// Each chart's 3D length per UV length, as the measures normalize it.
fn chart_scale(mesh: &uvlab::mesh::TriMesh, layout: &uvlab::mesh::UvLayout, chart: u32) -> f64 {
    let (mut area_3d, mut area_uv) = (0.0, 0.0);
    for (f, t) in mesh.triangles.iter().enumerate() {
        if layout.face_chart[f] != chart {
            continue;
        }
        let [a, b, c] = t.map(|v| mesh.positions[v as usize]);
        area_3d += 0.5 * (b - a).cross(c - a).length();
        let [x, y, z] = layout.face_uvs(uvlab::mesh::FaceId(f as u32));
        area_uv += 0.5 * (y - x).perp_dot(z - x).abs();
    }
    (area_3d / area_uv).sqrt()
}

/// Tissot's ellipse of a triangle has the triangle's singular values for semi-axes: in UV
/// (the image of a unit circle) `s1` and `s2`, on the surface (the preimage of a unit circle)
/// `1/s1` and `1/s2`, as `distortion::triangle_maps` computes them. And it is the image: points
/// of a circle in the triangle's plane, carried to UV by the triangle's own barycentric
/// interpolation, lie on it.
#[test]
fn tissot_axes_are_the_singular_values() {
    use uvlab::distortion::tissot::{TissotOptions, indicatrix, sample_faces};
    let (mesh, outcome) = camelhead_lscm();
    let layout = &outcome.layout;
    let (faces, _) = sample_faces(
        &mesh,
        TissotOptions {
            samples: 200,
            size: 0.35,
        },
    );
    assert!(faces.len() > 100, "{} samples", faces.len());
    let scale = chart_scale(&mesh, layout, 0);
    for &f in &faces {
        let map = &outcome.maps[f as usize];
        let t = indicatrix(&mesh, layout, f, scale, 1.0).expect("a proper triangle");
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-7 * b.abs().max(1e-12);
        assert!(close(t.s1, map.s1) && close(t.s2, map.s2), "face {f}");
        let [a, b] = t.uv_axes.map(|v| v * scale);
        assert!(
            close(a.length(), map.s1) && close(b.length(), map.s2),
            "face {f}"
        );
        assert!(
            a.dot(b).abs() <= 1e-9 * a.length() * b.length(),
            "face {f}: orthogonal"
        );
        let [p, q] = t.surface_axes;
        assert!(close(p.length(), 1.0 / map.s1) && close(q.length(), 1.0 / map.s2));
        // The image of a small circle about the centroid, through the triangle's own map.
        let [p0, p1, p2] = mesh.triangles[f as usize].map(|v| mesh.positions[v as usize]);
        let [w0, w1, w2] = layout.face_uvs(uvlab::mesh::FaceId(f));
        let x = (p1 - p0).normalize();
        let y = t.normal.cross(x);
        let r = 1e-3 * (p1 - p0).length();
        for k in 0..8 {
            let angle = k as f64 * std::f64::consts::TAU / 8.0;
            let point = t.center_surface + (x * angle.cos() + y * angle.sin()) * r;
            // Barycentric coordinates of `point` in the triangle.
            let (e1, e2, d) = (p1 - p0, p2 - p0, point - p0);
            let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
            let (d1, d2) = (d.dot(e1), d.dot(e2));
            let det = d11 * d22 - d12 * d12;
            let (beta, gamma) = ((d22 * d1 - d12 * d2) / det, (d11 * d2 - d12 * d1) / det);
            let uv = w0 + (w1 - w0) * beta + (w2 - w0) * gamma;
            let offset = (uv - t.center_uv) * scale / r;
            let on = (offset.dot(a) / a.length_squared()).powi(2)
                + (offset.dot(b) / b.length_squared()).powi(2);
            assert!(
                (on - 1.0).abs() < 1e-6,
                "face {f}: the image is on the ellipse ({on})"
            );
        }
    }
}

/// The stereographic projection is conformal and Lambert's is equiareal, to the mesh's
/// resolution: on a cap with four times the rings, the largest conformal ratio of the one and
/// the largest area ratio of the other come (at least linearly) closer to 1, and each stays far better at its own property than the other projection.
#[test]
fn stereographic_is_conformal_and_lambert_equiareal_to_the_resolution() {
    use uvlab::lessons::projections::Projection;
    use uvlab::mesh::UvLayout;
    let measure = |rings: usize, projection: Projection| {
        let mesh = uvlab::fixtures::sphere_cap(rings, 3 * rings, 70.0);
        let uvs = projection.project_all(&mesh.positions);
        let layout = UvLayout::single_chart(&mesh, &uvs);
        let report = uvlab::distortion::report(&mesh, &layout, Default::default(), false);
        assert_eq!(report.flipped_triangles, 0);
        (
            report.measure(Measure::ConformalRatio).max - 1.0,
            report.measure(Measure::AreaRatio).max - 1.0,
        )
    };
    let (stereo_coarse, _) = measure(8, Projection::Stereographic);
    let (stereo_fine, stereo_area) = measure(32, Projection::Stereographic);
    let (lambert_angle, lambert_coarse) = measure(8, Projection::LambertEqualArea);
    let (_, lambert_fine) = measure(32, Projection::LambertEqualArea);
    assert!(
        stereo_fine < 0.35 * stereo_coarse && stereo_fine < 0.03,
        "stereographic conformal ratio − 1: {stereo_coarse} → {stereo_fine}"
    );
    assert!(
        lambert_fine < 0.35 * lambert_coarse && lambert_fine < 0.03,
        "Lambert area ratio − 1: {lambert_coarse} → {lambert_fine}"
    );
    assert!(
        stereo_area > 0.3,
        "stereographic grows areas: {stereo_area}"
    );
    assert!(
        lambert_angle > 0.3,
        "Lambert shears shapes: {lambert_angle}"
    );
}
