//! Distortion of a UV layout: per-triangle Jacobians, their singular values, every measure of
//! the lecture, summaries, local bijectivity (flips) and global bijectivity (overlaps).
//!
//! Per triangle, the map `f` from the surface to UV space is affine; its Jacobian `J_f` (2 × 2,
//! in an orthonormal frame of the triangle's plane) has singular values `s1 ≥ s2`. The lecture
//! writes its measures for the parametrization `P = f⁻¹` (UV → surface, Jacobian `[P_u P_v]`),
//! whose singular values are `σ1 = 1/s2 ≥ σ2 = 1/s1`. Each measure is evaluated in a chosen
//! [`Direction`]; the default is the lecture's, [`Direction::UvToSurface`]. Symmetric measures
//! (conformal ratio, MIPS, symmetric Dirichlet, angle distortion) are the same both ways.
//!
//! Before measuring, each chart's UVs are scaled so that its UV area equals its 3D area:
//! otherwise a uniform scale, which a texture's resolution absorbs, would read as distortion.

mod measures;
mod overlap;

pub use measures::{Direction, Measure, MeasureOptions};
pub use overlap::{overlapping_pairs, overlapping_pairs_among};

use glam::{DVec2, DVec3};

use crate::mesh::{TriMesh, UvLayout};

/// A triangle counts as degenerate in UV when its normalized area ratio is below this.
const DEGENERATE_AREA_RATIO: f64 = 1e-12;

/// The affine map of one triangle, surface → UV, after per-chart area normalization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleMap {
    /// Jacobian of surface → UV in the triangle's orthonormal frame (columns: images of the
    /// frame's axes).
    pub jacobian: [[f64; 2]; 2],
    /// Largest singular value `s1` of the Jacobian (surface → UV).
    pub s1: f64,
    /// Smallest singular value `s2` (non-negative).
    pub s2: f64,
    /// True when the triangle's orientation in UV is opposite to its chart's.
    pub flipped: bool,
    /// True when the UV triangle has (nearly) no area.
    pub degenerate: bool,
    /// Mean |UV angle − 3D angle| of the three corners, in degrees.
    pub angle_distortion_degrees: f64,
    /// 3D area, the weight in summaries.
    pub area: f64,
}

impl TriangleMap {
    /// Singular values (largest first) in the given direction.
    pub fn singular_values(&self, direction: Direction) -> (f64, f64) {
        match direction {
            Direction::SurfaceToUv => (self.s1, self.s2),
            Direction::UvToSurface => (1.0 / self.s2, 1.0 / self.s1),
        }
    }
}

/// Closed-form singular values of a 2 × 2 matrix `[[a, b], [c, d]]` (row-major), with the sign
/// of its determinant on the smaller one: returns `(s1, signed s2)`, `s1 ≥ |s2|`.
pub fn singular_values_2x2(m: [[f64; 2]; 2]) -> (f64, f64) {
    let [[a, b], [c, d]] = m;
    // Split into a similarity (E, H) and an anti-similarity (F, G): s = |q| ± |r|.
    let e = 0.5 * (a + d);
    let f = 0.5 * (a - d);
    let g = 0.5 * (c + b);
    let h = 0.5 * (c - b);
    let q = e.hypot(h);
    let r = f.hypot(g);
    (q + r, q - r)
}

/// Per-triangle maps of `layout`, with each chart scaled to its 3D area first.
pub fn triangle_maps(mesh: &TriMesh, layout: &UvLayout) -> Vec<TriangleMap> {
    let face_count = mesh.face_count();
    // Per chart: 3D area, signed UV area (for its orientation) and unsigned UV area.
    let mut area_3d = vec![0.0; layout.chart_count];
    let mut signed_uv = vec![0.0; layout.chart_count];
    let mut unsigned_uv = vec![0.0; layout.chart_count];
    let uv_triangle =
        |f: usize| -> [DVec2; 3] { layout.face_uvs(crate::mesh::FaceId::from_index(f)) };
    let face_area: Vec<f64> = (0..face_count).map(|f| mesh.triangle_area(f)).collect();
    for f in 0..face_count {
        let chart = layout.face_chart[f] as usize;
        let [a, b, c] = uv_triangle(f);
        let uv_area = 0.5 * (b - a).perp_dot(c - a);
        area_3d[chart] += face_area[f];
        signed_uv[chart] += uv_area;
        unsigned_uv[chart] += uv_area.abs();
    }
    let scale: Vec<f64> = (0..layout.chart_count)
        .map(|c| (area_3d[c] / unsigned_uv[c].max(1e-300)).sqrt())
        .collect();

    (0..face_count)
        .map(|f| {
            let chart = layout.face_chart[f] as usize;
            let [p0, p1, p2] = mesh.triangle_positions(f);
            let [w0, w1, w2] = uv_triangle(f).map(|w| w * scale[chart]);
            let area = face_area[f];
            let e1 = (p1 - p0).normalize_or_zero();
            let e2 = (p1 - p0).cross(p2 - p0).normalize_or_zero().cross(e1);
            let (q1, q2) = (
                DVec2::new((p1 - p0).length(), 0.0),
                DVec2::new((p2 - p0).dot(e1), (p2 - p0).dot(e2)),
            );
            let det_q = q1.x * q2.y - q2.x * q1.y;
            let (d1, d2) = (w1 - w0, w2 - w0);
            // J = [d1 d2] · [q1 q2]⁻¹
            let inv = [[q2.y / det_q, -q2.x / det_q], [-q1.y / det_q, q1.x / det_q]];
            let jacobian = [
                [
                    d1.x * inv[0][0] + d2.x * inv[1][0],
                    d1.x * inv[0][1] + d2.x * inv[1][1],
                ],
                [
                    d1.y * inv[0][0] + d2.y * inv[1][0],
                    d1.y * inv[0][1] + d2.y * inv[1][1],
                ],
            ];
            let (s1, signed_s2) = singular_values_2x2(jacobian);
            let determinant = jacobian[0][0] * jacobian[1][1] - jacobian[0][1] * jacobian[1][0];
            let orientation = if signed_uv[chart] >= 0.0 { 1.0 } else { -1.0 };
            let degenerate = determinant.abs().partial_cmp(&DEGENERATE_AREA_RATIO)
                != Some(std::cmp::Ordering::Greater)
                || !det_q.is_finite()
                || det_q == 0.0;
            TriangleMap {
                jacobian,
                s1,
                s2: signed_s2.abs(),
                flipped: !degenerate && determinant * orientation < 0.0,
                degenerate,
                angle_distortion_degrees: angle_distortion([p0, p1, p2], [w0, w1, w2]),
                area,
            }
        })
        .collect()
}

/// Mean |UV angle − 3D angle| over the corners, in degrees. The third corner's difference
/// follows from the first two, since both triangles' angles sum to π (for a flipped triangle
/// the UV angles are measured unsigned and still sum to π).
fn angle_distortion(surface: [DVec3; 3], uv: [DVec2; 3]) -> f64 {
    let angle3 = |k: usize| {
        let (a, b) = (
            surface[(k + 1) % 3] - surface[k],
            surface[(k + 2) % 3] - surface[k],
        );
        a.cross(b).length().atan2(a.dot(b))
    };
    let angle2 = |k: usize| {
        let (a, b) = (uv[(k + 1) % 3] - uv[k], uv[(k + 2) % 3] - uv[k]);
        a.perp_dot(b).abs().atan2(a.dot(b))
    };
    let (d0, d1) = (angle2(0) - angle3(0), angle2(1) - angle3(1));
    (d0.abs() + d1.abs() + (d0 + d1).abs()).to_degrees() / 3.0
}

/// Area-weighted statistics of one measure over the non-degenerate triangles.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Summary {
    pub mean: f64,
    pub max: f64,
    pub median: f64,
    pub p95: f64,
}

/// Area-weighted mean, max, median and 95th percentile of `(value, weight)` pairs; NaN and
/// infinite values are left out. The quantiles are found by weighted selection, in linear
/// time: a full sort of every measure was most of the report's cost.
pub fn summarize(mut samples: Vec<(f64, f64)>) -> Summary {
    samples.retain(|(v, w)| v.is_finite() && w.is_finite());
    if samples.is_empty() {
        return Summary::default();
    }
    let total: f64 = samples.iter().map(|s| s.1).sum();
    let mean = if total > 0.0 {
        samples.iter().map(|(v, w)| v * w).sum::<f64>() / total
    } else {
        samples.iter().map(|s| s.0).sum::<f64>() / samples.len() as f64
    };
    let max = samples
        .iter()
        .map(|s| s.0)
        .fold(f64::NEG_INFINITY, f64::max);
    let median = weighted_quantile(&mut samples, 0.5 * total);
    let p95 = weighted_quantile(&mut samples, 0.95 * total);
    Summary {
        mean,
        max,
        median,
        p95,
    }
}

/// The smallest value whose cumulative weight (values in increasing order) reaches `target`.
fn weighted_quantile(samples: &mut [(f64, f64)], mut target: f64) -> f64 {
    let mut slice = &mut samples[..];
    loop {
        if slice.len() == 1 {
            return slice[0].0;
        }
        let mid = slice.len() / 2;
        slice.select_nth_unstable_by(mid, |a, b| a.0.total_cmp(&b.0));
        let below: f64 = slice[..mid].iter().map(|s| s.1).sum();
        if below >= target && mid > 0 {
            slice = &mut slice[..mid];
        } else if below + slice[mid].1 >= target {
            return slice[mid].0;
        } else if mid + 1 == slice.len() {
            // Rounding left the target just above the total: the largest value.
            return slice[mid].0;
        } else {
            target -= below + slice[mid].1;
            slice = &mut slice[mid + 1..];
        }
    }
}

/// Everything `uvlab stats` reports about a layout.
#[derive(Clone, Debug, serde::Serialize)]
pub struct DistortionReport {
    pub charts: usize,
    /// Direction the measures are evaluated in.
    pub direction: Direction,
    /// Summary per measure (in [`Measure::ALL`] order, serialized by the measure's name).
    pub measures: std::collections::BTreeMap<Measure, Summary>,
    pub flipped_triangles: usize,
    pub degenerate_triangles: usize,
    /// Pairs of UV triangles whose interiors overlap (`None` when not computed).
    pub overlapping_pairs: Option<usize>,
    /// Total UV area over the unit square's area (1): meaningful after packing.
    pub uv_area: f64,
    /// Whether every UV lies in the unit square.
    pub inside_unit_square: bool,
}

impl DistortionReport {
    pub fn measure(&self, measure: Measure) -> Summary {
        self.measures.get(&measure).copied().unwrap_or_default()
    }
}

/// Summarizes every measure, flips and (when `with_overlaps`) overlaps of `layout`.
pub fn report(
    mesh: &TriMesh,
    layout: &UvLayout,
    options: MeasureOptions,
    with_overlaps: bool,
) -> DistortionReport {
    let maps = triangle_maps(mesh, layout);
    let mut report = report_from_maps(mesh, layout, &maps, options);
    report.overlapping_pairs = with_overlaps.then(|| overlapping_pairs(mesh, layout).len());
    report
}

/// [`report`] from triangle maps already computed (by [`triangle_maps`] on the same layout),
/// without the overlap count.
pub fn report_from_maps(
    mesh: &TriMesh,
    layout: &UvLayout,
    maps: &[TriangleMap],
    options: MeasureOptions,
) -> DistortionReport {
    let measures = Measure::ALL
        .iter()
        .map(|&m| {
            let samples = maps
                .iter()
                .filter(|t| !t.degenerate)
                .map(|t| (m.evaluate(t, options), t.area))
                .collect();
            (m, summarize(samples))
        })
        .collect();
    let uv_area = (0..mesh.face_count())
        .map(|f| {
            let [a, b, c] = layout.face_uvs(crate::mesh::FaceId::from_index(f));
            0.5 * (b - a).perp_dot(c - a).abs()
        })
        .sum();
    let inside = layout
        .corner_uvs
        .iter()
        .all(|uv| (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y));
    DistortionReport {
        charts: layout.chart_count,
        direction: options.direction,
        measures,
        flipped_triangles: maps.iter().filter(|t| t.flipped).count(),
        degenerate_triangles: maps.iter().filter(|t| t.degenerate).count(),
        overlapping_pairs: None,
        uv_area,
        inside_unit_square: inside,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn singular_values_of_known_matrices() {
        let close =
            |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12;
        assert!(close(
            singular_values_2x2([[3.0, 0.0], [0.0, 2.0]]),
            (3.0, 2.0)
        ));
        assert!(close(
            singular_values_2x2([[2.0, 0.0], [0.0, -5.0]]),
            (5.0, -2.0)
        ));
        // A rotation by 30° times diag(4, 0.5) times a rotation by −70°.
        let rot = |t: f64| [[t.cos(), -t.sin()], [t.sin(), t.cos()]];
        let mul = |a: [[f64; 2]; 2], b: [[f64; 2]; 2]| {
            [
                [
                    a[0][0] * b[0][0] + a[0][1] * b[1][0],
                    a[0][0] * b[0][1] + a[0][1] * b[1][1],
                ],
                [
                    a[1][0] * b[0][0] + a[1][1] * b[1][0],
                    a[1][0] * b[0][1] + a[1][1] * b[1][1],
                ],
            ]
        };
        let m = mul(mul(rot(0.52), [[4.0, 0.0], [0.0, 0.5]]), rot(-1.22));
        assert!(close(singular_values_2x2(m), (4.0, 0.5)));
        // Shear [[1, 1], [0, 1]]: σ = golden ratio and its inverse.
        let phi = (1.0 + 5f64.sqrt()) / 2.0;
        assert!(close(
            singular_values_2x2([[1.0, 1.0], [0.0, 1.0]]),
            (phi, 1.0 / phi)
        ));
    }

    #[test]
    fn weighted_summary() {
        let s = summarize(vec![
            (1.0, 1.0),
            (2.0, 1.0),
            (10.0, 2.0),
            (f64::INFINITY, 5.0),
        ]);
        assert_eq!(s.max, 10.0);
        assert!((s.mean - 23.0 / 4.0).abs() < 1e-12);
        assert_eq!(s.median, 2.0);
        assert_eq!(s.p95, 10.0);
    }

    fn single_triangle_layout(uv: [DVec2; 3]) -> (TriMesh, UvLayout) {
        let mesh = TriMesh::new(vec![DVec3::ZERO, DVec3::X, DVec3::Y], vec![[0, 1, 2]]);
        let layout = UvLayout {
            corner_uvs: uv.to_vec(),
            face_chart: vec![0],
            chart_count: 1,
        };
        (mesh, layout)
    }

    #[test]
    fn uniform_scale_is_no_distortion_after_normalization() {
        let (mesh, layout) =
            single_triangle_layout([DVec2::ZERO, DVec2::new(7.0, 0.0), DVec2::new(0.0, 7.0)]);
        let t = triangle_maps(&mesh, &layout)[0];
        assert!((t.s1 - 1.0).abs() < 1e-12 && (t.s2 - 1.0).abs() < 1e-12);
        assert!(!t.flipped && !t.degenerate);
        assert!(t.angle_distortion_degrees < 1e-9);
    }

    #[test]
    fn stretch_along_u_is_seen_in_the_singular_values() {
        // u stretched 4×, then normalized to the same area: s1 = 2, s2 = 1/2.
        let (mesh, layout) =
            single_triangle_layout([DVec2::ZERO, DVec2::new(4.0, 0.0), DVec2::new(0.0, 1.0)]);
        let t = triangle_maps(&mesh, &layout)[0];
        assert!(
            (t.s1 - 2.0).abs() < 1e-12 && (t.s2 - 0.5).abs() < 1e-12,
            "{t:?}"
        );
        assert_eq!(t.singular_values(Direction::UvToSurface), (2.0, 0.5));
        assert!(t.angle_distortion_degrees > 1.0);
    }

    #[test]
    fn mirrored_triangle_in_a_chart_is_flipped() {
        let mesh = TriMesh::new(
            vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(1.0, 1.0, 0.0)],
            vec![[0, 1, 2], [1, 3, 2]],
        );
        // Second triangle folded over the first.
        let corner_uvs = vec![
            DVec2::ZERO,
            DVec2::X,
            DVec2::Y,
            DVec2::X,
            DVec2::new(0.2, 0.2),
            DVec2::Y,
        ];
        let layout = UvLayout {
            corner_uvs,
            face_chart: vec![0, 0],
            chart_count: 1,
        };
        let maps = triangle_maps(&mesh, &layout);
        assert!(!maps[0].flipped && maps[1].flipped);
    }
}
