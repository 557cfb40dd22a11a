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
mod overlap_regions;

pub use measures::{Direction, Measure, MeasureOptions};
pub use overlap::{overlapping_pairs, overlapping_pairs_among, overlapping_pairs_testing_all};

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
    // √(x² + y²) is several times faster than hypot; hypot only where the squares overflow.
    let norm = |x: f64, y: f64| {
        let squared = x * x + y * y;
        if squared.is_finite() {
            squared.sqrt()
        } else {
            x.hypot(y)
        }
    };
    let q = norm(e, h);
    let r = norm(f, g);
    (q + r, q - r)
}

/// Per-triangle maps of `layout`, with each chart scaled to its 3D area first.
pub fn triangle_maps(mesh: &TriMesh, layout: &UvLayout) -> Vec<TriangleMap> {
    maps_of_faces(mesh, layout, mesh.face_count(), |k| k)
}

/// [`triangle_maps`] of the faces `faces` only, in their order. They must hold every face of
/// each chart they touch, since a chart is scaled by its whole area.
pub fn triangle_maps_among(mesh: &TriMesh, layout: &UvLayout, faces: &[u32]) -> Vec<TriangleMap> {
    maps_of_faces(mesh, layout, faces.len(), |k| faces[k] as usize)
}

/// The maps of the faces `face(0..count)`.
fn maps_of_faces(
    mesh: &TriMesh,
    layout: &UvLayout,
    count: usize,
    face: impl Fn(usize) -> usize + Sync,
) -> Vec<TriangleMap> {
    // Per chart: 3D area, signed UV area (for its orientation) and unsigned UV area.
    let mut area_3d = vec![0.0; layout.chart_count];
    let mut signed_uv = vec![0.0; layout.chart_count];
    let mut unsigned_uv = vec![0.0; layout.chart_count];
    let uv_triangle =
        |f: usize| -> [DVec2; 3] { layout.face_uvs(crate::mesh::FaceId::from_index(f)) };
    let face_area: Vec<f64> = (0..count).map(|k| mesh.triangle_area(face(k))).collect();
    for (k, &area) in face_area.iter().enumerate() {
        let f = face(k);
        let chart = layout.face_chart[f] as usize;
        let [a, b, c] = uv_triangle(f);
        let uv_area = 0.5 * (b - a).perp_dot(c - a);
        area_3d[chart] += area;
        signed_uv[chart] += uv_area;
        unsigned_uv[chart] += uv_area.abs();
    }
    let scale: Vec<f64> = (0..layout.chart_count)
        .map(|c| (area_3d[c] / unsigned_uv[c].max(1e-300)).sqrt())
        .collect();

    crate::parallel::map_ranges(count, |range| {
        range
            .map(|k| {
                let f = face(k);
                let chart = layout.face_chart[f] as usize;
                let orientation = if signed_uv[chart] >= 0.0 { 1.0 } else { -1.0 };
                let uv = uv_triangle(f).map(|w| w * scale[chart]);
                triangle_map(mesh.triangle_positions(f), uv, face_area[k], orientation)
            })
            .collect()
    })
}

/// The map of one triangle from its surface corners to its (normalized) UV corners;
/// `orientation` is its chart's (±1).
fn triangle_map(surface: [DVec3; 3], uv: [DVec2; 3], area: f64, orientation: f64) -> TriangleMap {
    let [p0, p1, p2] = surface;
    let [w0, w1, w2] = uv;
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
        angle_distortion_degrees: angle_distortion(surface, uv),
        area,
    }
}

/// Mean |UV angle − 3D angle| over the corners, in degrees. The third corner's difference
/// follows from the first two, since both triangles' angles sum to π (for a flipped triangle
/// the UV angles are measured unsigned and still sum to π).
fn angle_distortion(surface: [DVec3; 3], uv: [DVec2; 3]) -> f64 {
    // The difference of two angles from one atan2: arg(z_uv · conj(z_3d)), where each z is
    // (dot, |cross|) of the corner's edges. Both angles lie in [0, π], so the difference lies
    // in [−π, π] and atan2 returns it; two calls per triangle instead of four.
    let difference = |k: usize| {
        let (a, b) = (
            surface[(k + 1) % 3] - surface[k],
            surface[(k + 2) % 3] - surface[k],
        );
        let (c3, s3) = (a.dot(b), a.cross(b).length());
        let (a, b) = (uv[(k + 1) % 3] - uv[k], uv[(k + 2) % 3] - uv[k]);
        let (c2, s2) = (a.dot(b), a.perp_dot(b).abs());
        (s2 * c3 - c2 * s3).atan2(c2 * c3 + s2 * s3)
    };
    let (d0, d1) = (difference(0), difference(1));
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
/// infinite values are left out.
pub fn summarize(mut samples: Vec<(f64, f64)>) -> Summary {
    if !samples.iter().all(|(v, w)| v.is_finite() && w.is_finite()) {
        samples.retain(|(v, w)| v.is_finite() && w.is_finite());
    }
    if samples.is_empty() {
        return Summary::default();
    }
    let (total, weighted, sum, max) = samples.iter().fold(
        (0.0, 0.0, 0.0, f64::NEG_INFINITY),
        |(total, weighted, sum, max), &(v, w)| (total + w, weighted + v * w, sum + v, max.max(v)),
    );
    let mean = if total > 0.0 {
        weighted / total
    } else {
        sum / samples.len() as f64
    };
    let [median, p95] = weighted_quantiles(&samples, [0.5 * total, 0.95 * total]);
    Summary {
        mean,
        max,
        median,
        p95,
    }
}

/// Bits of the order key read by one narrowing pass of [`weighted_quantiles`].
const QUANTILE_DIGIT_BITS: u32 = 11;

/// A key whose unsigned order is the values' total order (`f64::total_cmp`).
fn order_key(value: f64) -> u64 {
    let bits = value.to_bits();
    if bits >> 63 == 1 {
        !bits
    } else {
        bits | 1 << 63
    }
}

/// One pass of the radix selection: the weight and count of the values per digit, where the
/// digit is the 11 bits of the order key below the bits all the values share.
struct DigitPass {
    shift: u32,
    mask: u64,
    weights: Vec<f64>,
    counts: Vec<u32>,
}

impl DigitPass {
    /// `None` when there are too few values, or all are equal, for a pass to pay.
    fn new(samples: &[(f64, f64)]) -> Option<Self> {
        let (low, high) = samples.iter().fold((u64::MAX, 0), |(lo, hi), s| {
            let key = order_key(s.0);
            (lo.min(key), hi.max(key))
        });
        if samples.len() <= 32 || low == high {
            return None;
        }
        let differing = 64 - (low ^ high).leading_zeros();
        let shift = differing.saturating_sub(QUANTILE_DIGIT_BITS);
        let mut pass = Self {
            shift,
            mask: (1u64 << (differing - shift)) - 1,
            weights: vec![0.0; 1 << QUANTILE_DIGIT_BITS],
            counts: vec![0; 1 << QUANTILE_DIGIT_BITS],
        };
        for &(v, w) in samples {
            let d = pass.digit(v);
            pass.weights[d] += w;
            pass.counts[d] += 1;
        }
        Some(pass)
    }

    fn digit(&self, value: f64) -> usize {
        ((order_key(value) >> self.shift) & self.mask) as usize
    }

    /// The first digit with values where the cumulative weight reaches `target`, and the
    /// weight below it; rounding that leaves the target just above the total means the last.
    fn choose(&self, target: f64) -> (usize, f64) {
        let mut below = 0.0;
        let mut last = 0;
        for d in 0..self.weights.len() {
            if self.counts[d] > 0 {
                last = d;
                if below + self.weights[d] >= target {
                    return (d, below);
                }
            }
            below += self.weights[d];
        }
        (last, below - self.weights[last])
    }

    /// The values in `digit`: a strict subset, since the lowest and highest keys differ in
    /// the digit's top bit.
    fn values_in(&self, samples: &[(f64, f64)], digit: usize) -> Vec<(f64, f64)> {
        let mut kept = Vec::with_capacity(self.counts[digit] as usize);
        kept.extend(samples.iter().filter(|s| self.digit(s.0) == digit));
        kept
    }
}

/// For each target, the smallest value whose cumulative weight (values in increasing order)
/// reaches it. A radix selection on the values' order keys: each pass takes the next 11 bits
/// below the bits all remaining values share (for values that span decades, the first pass
/// reads their exponents: a log scale), sums the weights per digit, and keeps only the digit
/// where the cumulative weight reaches the target. A pass reads the data twice and moves
/// nothing, where a selection moves elements at every step; there are at most six, whatever
/// the values, and the first is shared by all targets. The answer is exact.
fn weighted_quantiles<const K: usize>(samples: &[(f64, f64)], targets: [f64; K]) -> [f64; K] {
    let Some(first) = DigitPass::new(samples) else {
        return targets.map(|t| quantile_by_sorting(samples, t));
    };
    targets.map(|target| {
        let (digit, below) = first.choose(target);
        let mut kept = first.values_in(samples, digit);
        let mut target = target - below;
        while let Some(pass) = DigitPass::new(&kept) {
            let (digit, below) = pass.choose(target);
            kept = pass.values_in(&kept, digit);
            target -= below;
        }
        quantile_by_sorting(&kept, target)
    })
}

/// [`weighted_quantiles`] on a few values (or values the bins cannot split): sort and walk.
fn quantile_by_sorting(samples: &[(f64, f64)], target: f64) -> f64 {
    let mut sorted = samples.to_vec();
    sorted.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    let mut cumulative = 0.0;
    for &(v, w) in &sorted {
        cumulative += w;
        if cumulative >= target {
            return v;
        }
    }
    sorted.last().map_or(f64::NAN, |s| s.0)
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
    // Each measure's samples and summary on a thread of its own: they share nothing.
    let measured: Vec<&TriangleMap> = maps.iter().filter(|t| !t.degenerate).collect();
    let summaries = crate::parallel::map_items(&Measure::ALL, |&m| {
        summarize(
            measured
                .iter()
                .map(|t| (m.evaluate(t, options), t.area))
                .collect(),
        )
    });
    let measures = Measure::ALL.into_iter().zip(summaries).collect();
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

    #[test]
    fn binned_quantiles_equal_sorted_ones() {
        // Pseudo-random values with ties, negatives, a wide range and zero weights, against a
        // full sort.
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..40 {
            let n = 1 + case * 997 % 20_000;
            let samples: Vec<(f64, f64)> = (0..n)
                .map(|i| {
                    let v = match i % 5 {
                        0 => 1.0,
                        1 => next().powi(8) * 1e6,
                        2 => (0.3 - next()).powi(3) * 1e3,
                        _ => (next() * 50.0).round() / 7.0,
                    };
                    let w = if i % 9 == 0 { 0.0 } else { next() };
                    (v, w)
                })
                .collect();
            let total: f64 = samples.iter().map(|s| s.1).sum();
            // (Not 1: there, which of the largest values is reached depends on rounding.)
            for fraction in [0.0, 0.01, 0.5, 0.95, 0.999] {
                let target = fraction * total;
                assert_eq!(
                    weighted_quantiles(&samples, [target])[0],
                    quantile_by_sorting(&samples, target),
                    "case {case}, n {n}, fraction {fraction}"
                );
            }
        }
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
