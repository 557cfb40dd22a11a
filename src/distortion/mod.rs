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

pub mod chart_overlaps;
pub mod histogram;
mod measures;
mod one_pass_summary;
mod overlap;
mod overlap_regions;
mod surface_frames;
pub mod tissot;

pub use measures::{Direction, Measure, MeasureOptions};
pub use overlap::{overlapping_pairs, overlapping_pairs_among, overlapping_pairs_testing_all};
pub use surface_frames::forget_kept_frames;

use surface_frames::SurfaceFrame;

use glam::DVec2;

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
    let frames = surface_frames::frames_of(mesh);
    let frames = &frames.frames;
    let charts = ChartNormalization::of(mesh, layout, frames, count, &face);
    crate::parallel::map_ranges(count, |range| {
        range
            .map(|k| {
                let f = face(k);
                charts.triangle_map(layout, &frames[f], f)
            })
            .collect()
    })
}

/// Per chart, the scale that makes its UV area its 3D area, and its orientation.
struct ChartNormalization {
    scale: Vec<f64>,
    /// ±1: the sign of the chart's signed UV area.
    orientation: Vec<f64>,
}

impl ChartNormalization {
    /// From the faces `face(0..count)`, which hold every face of each chart they touch.
    fn of(
        mesh: &TriMesh,
        layout: &UvLayout,
        frames: &[SurfaceFrame],
        count: usize,
        face: impl Fn(usize) -> usize + Sync,
    ) -> Self {
        debug_assert_eq!(frames.len(), mesh.face_count());
        // Each face's signed UV area on all cores (gathering its corners is the cost), then
        // per chart, in face order: 3D area, signed UV area (for its orientation) and
        // unsigned UV area.
        let face_uv_areas = crate::parallel::map_ranges(count, |range| {
            range
                .map(|k| {
                    let [a, b, c] = layout.face_uvs(crate::mesh::FaceId::from_index(face(k)));
                    0.5 * (b - a).perp_dot(c - a)
                })
                .collect()
        });
        let mut area_3d = vec![0.0; layout.chart_count];
        let mut signed_uv = vec![0.0; layout.chart_count];
        let mut unsigned_uv = vec![0.0; layout.chart_count];
        for (k, uv_area) in face_uv_areas.into_iter().enumerate() {
            let f = face(k);
            let chart = layout.face_chart[f] as usize;
            area_3d[chart] += frames[f].area;
            signed_uv[chart] += uv_area;
            unsigned_uv[chart] += uv_area.abs();
        }
        Self {
            scale: (0..layout.chart_count)
                .map(|c| (area_3d[c] / unsigned_uv[c].max(1e-300)).sqrt())
                .collect(),
            orientation: signed_uv
                .iter()
                .map(|&a| if a >= 0.0 { 1.0 } else { -1.0 })
                .collect(),
        }
    }

    /// The map of face `f`, whose surface frame is `surface`.
    #[inline]
    fn triangle_map(&self, layout: &UvLayout, surface: &SurfaceFrame, f: usize) -> TriangleMap {
        let chart = layout.face_chart[f] as usize;
        let uv = layout
            .face_uvs(crate::mesh::FaceId::from_index(f))
            .map(|w| w * self.scale[chart]);
        triangle_map(surface, uv, self.orientation[chart])
    }
}

/// The map of one triangle from its surface frame to its (normalized) UV corners;
/// `orientation` is its chart's (±1).
#[inline]
fn triangle_map(surface: &SurfaceFrame, uv: [DVec2; 3], orientation: f64) -> TriangleMap {
    let [w0, w1, w2] = uv;
    let (d1, d2) = (w1 - w0, w2 - w0);
    // J = [d1 d2] · Q⁻¹
    let [i00, i01, i11] = surface.inverse;
    let jacobian = [
        [d1.x * i00, d1.x * i01 + d2.x * i11],
        [d1.y * i00, d1.y * i01 + d2.y * i11],
    ];
    let (s1, signed_s2) = singular_values_2x2(jacobian);
    let determinant = jacobian[0][0] * jacobian[1][1] - jacobian[0][1] * jacobian[1][0];
    let degenerate = determinant.abs().partial_cmp(&DEGENERATE_AREA_RATIO)
        != Some(std::cmp::Ordering::Greater)
        || !surface.twice_area.is_finite()
        || surface.twice_area == 0.0;
    TriangleMap {
        jacobian,
        s1,
        s2: signed_s2.abs(),
        flipped: !degenerate && determinant * orientation < 0.0,
        degenerate,
        angle_distortion_degrees: angle_distortion(surface, uv, d1.perp_dot(d2).abs()),
        area: surface.area,
    }
}

/// Mean |UV angle − 3D angle| over the corners, in degrees, given twice the UV triangle's
/// area. The third corner's difference follows from the first two, since both triangles'
/// angles sum to π (for a flipped triangle the UV angles are measured unsigned and still sum
/// to π).
#[inline]
fn angle_distortion(surface: &SurfaceFrame, uv: [DVec2; 3], twice_area_uv: f64) -> f64 {
    // The difference of two angles from one atan2: arg(z_uv · conj(z_3d)), where each z is
    // (dot, |cross|) of the corner's edges; |cross| is twice the area at every corner. Both
    // angles lie in [0, π], so the difference lies in [−π, π] and atan2 returns it; two calls
    // per triangle instead of four.
    let (s3, s2) = (surface.twice_area, twice_area_uv);
    let difference = |k: usize| {
        let c3 = surface.corner_dots[k];
        let c2 = (uv[(k + 1) % 3] - uv[k]).dot(uv[(k + 2) % 3] - uv[k]);
        small_angle_atan2(s2 * c3 - c2 * s3, c2 * c3 + s2 * s3)
    };
    let (d0, d1) = (difference(0), difference(1));
    (d0.abs() + d1.abs() + (d0 + d1).abs()).to_degrees() / 3.0
}

/// `y.atan2(x)`, by its Taylor series where the angle is small (|y| ≤ x / 8, under 7.1°:
/// a map of low distortion changes most angles by less), otherwise by `atan2` itself. Nine
/// terms of `atan z = z − z³/3 + z⁵/5 − …` leave under 3e-18 relative error at z = 1/8, and
/// cost a fraction of the library call, which was a fifth of a distortion summary.
#[inline]
fn small_angle_atan2(y: f64, x: f64) -> f64 {
    if x > 0.0 && y.abs() <= x * 0.125 {
        let z = y / x;
        let z2 = z * z;
        // 1/1, 1/3, …, 1/17: the series' coefficients, from the highest term down by Horner.
        const INVERSE_ODD: [f64; 9] = [
            1.0,
            1.0 / 3.0,
            1.0 / 5.0,
            1.0 / 7.0,
            1.0 / 9.0,
            1.0 / 11.0,
            1.0 / 13.0,
            1.0 / 15.0,
            1.0 / 17.0,
        ];
        let series = INVERSE_ODD[..8]
            .iter()
            .rev()
            .fold(INVERSE_ODD[8], |higher, &c| c - z2 * higher);
        z * series
    } else {
        y.atan2(x)
    }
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
pub fn summarize(samples: Vec<(f64, f64)>) -> Summary {
    let (values, weights): (Vec<f64>, Vec<f64>) = samples.into_iter().unzip();
    summarize_weighted(&values, &weights)
}

/// [`summarize`] of values and their weights in two slices of one length.
pub fn summarize_values(values: &[f64], weights: &[f64]) -> Summary {
    summarize_weighted(values, weights)
}

fn summarize_weighted(values: &[f64], weights: &[f64]) -> Summary {
    summarize_with_totals(values, weights, Totals::of(values, weights))
}

/// [`summarize_weighted`] with the samples' totals read already.
fn summarize_with_totals(values: &[f64], weights: &[f64], totals: Totals) -> Summary {
    if !totals.finite {
        let (values, weights): (Vec<f64>, Vec<f64>) = values
            .iter()
            .zip(weights)
            .filter(|(v, w)| v.is_finite() && w.is_finite())
            .unzip();
        return summarize_weighted(&values, &weights);
    }
    if values.is_empty() {
        return Summary::default();
    }
    let mean = if totals.weight > 0.0 {
        totals.weighted / totals.weight
    } else {
        totals.sum / values.len() as f64
    };
    let samples = Samples {
        values,
        weights,
        low: totals.low,
        high: totals.high,
    };
    let total = totals.weight;
    let [median, p95] = weighted_quantiles(samples, [0.5 * total, 0.95 * total]);
    Summary {
        mean,
        max: totals.max,
        median,
        p95,
    }
}

/// What one read of the samples gives: the sums for the mean, the max, the range of the
/// order keys and whether every value and weight is finite.
#[derive(Clone, Copy)]
struct Totals {
    weight: f64,
    weighted: f64,
    sum: f64,
    max: f64,
    low: u64,
    high: u64,
    finite: bool,
}

impl Totals {
    const EMPTY: Self = Self {
        weight: 0.0,
        weighted: 0.0,
        sum: 0.0,
        max: f64::NEG_INFINITY,
        low: u64::MAX,
        high: 0,
        finite: true,
    };

    fn of(values: &[f64], weights: &[f64]) -> Self {
        let mut lanes = [Self::EMPTY; 4];
        for (i, (&v, &w)) in values.iter().zip(weights).enumerate() {
            lanes[i % 4].add(v, w);
        }
        Self::joined(lanes)
    }

    /// The totals of `value(t)` weighted by each triangle's area, the values pushed onto
    /// `values` as they are read.
    fn evaluating(
        measured: &[MeasuredTriangle],
        values: &mut Vec<f64>,
        value: impl Fn(&MeasuredTriangle) -> f64,
    ) -> Self {
        let mut lanes = [Self::EMPTY; 4];
        let quads = measured.chunks_exact(4);
        let tail = quads.remainder();
        for quad in quads {
            for (lane, t) in lanes.iter_mut().zip(quad) {
                let v = value(t);
                lane.add(v, t.area);
                values.push(v);
            }
        }
        for (lane, t) in lanes.iter_mut().zip(tail) {
            let v = value(t);
            lane.add(v, t.area);
            values.push(v);
        }
        Self::joined(lanes)
    }

    /// Four interleaved running totals joined: one running total waits for the addition
    /// before it at every value, four keep the adder busy. (The sums' rounding depends on the
    /// values' order only, not on the machine.)
    fn joined([a, b, c, d]: [Self; 4]) -> Self {
        a.join(b).join(c.join(d))
    }

    fn add(&mut self, v: f64, w: f64) {
        self.finite &= v.is_finite() & w.is_finite();
        self.weight += w;
        self.weighted += v * w;
        self.sum += v;
        self.max = self.max.max(v);
        let key = order_key(v);
        self.low = self.low.min(key);
        self.high = self.high.max(key);
    }

    fn join(self, other: Self) -> Self {
        Self {
            weight: self.weight + other.weight,
            weighted: self.weighted + other.weighted,
            sum: self.sum + other.sum,
            max: self.max.max(other.max),
            low: self.low.min(other.low),
            high: self.high.max(other.high),
            finite: self.finite & other.finite,
        }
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

/// Values with their weights, and the lowest and highest of their order keys.
#[derive(Clone, Copy)]
struct Samples<'a> {
    values: &'a [f64],
    weights: &'a [f64],
    low: u64,
    high: u64,
}

/// The values (and weights) that one pass of the selection keeps, with their keys' range.
#[derive(Clone)]
struct Kept {
    values: Vec<f64>,
    weights: Vec<f64>,
    low: u64,
    high: u64,
}

impl Kept {
    fn samples(&self) -> Samples<'_> {
        Samples {
            values: &self.values,
            weights: &self.weights,
            low: self.low,
            high: self.high,
        }
    }
}

/// One pass of the radix selection: the weight and count of the values per digit, where the
/// digit is the key's offset from the lowest key, shifted right until the highest key's fits
/// in 11 bits (so the keys' range spreads over 1,024 to 2,048 digits).
struct DigitPass {
    low: u64,
    shift: u32,
    weights: Vec<f64>,
    counts: Vec<u32>,
}

impl DigitPass {
    /// `None` when there are too few values, or all are equal, for a pass to pay.
    fn new(samples: Samples) -> Option<Self> {
        let (low, high) = (samples.low, samples.high);
        if samples.values.len() <= 32 || low >= high {
            return None;
        }
        let range_bits = 64 - (high - low).leading_zeros();
        let mut pass = Self {
            low,
            shift: range_bits.saturating_sub(QUANTILE_DIGIT_BITS),
            weights: vec![0.0; 1 << QUANTILE_DIGIT_BITS],
            counts: vec![0; 1 << QUANTILE_DIGIT_BITS],
        };
        for (&v, &w) in samples.values.iter().zip(samples.weights) {
            let d = pass.digit(v);
            pass.weights[d] += w;
            pass.counts[d] += 1;
        }
        Some(pass)
    }

    fn digit(&self, value: f64) -> usize {
        ((order_key(value) - self.low) >> self.shift) as usize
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

    /// The values in each of `digits`, in one read of the samples: strict subsets, since the
    /// lowest and highest keys fall in different digits.
    fn values_in<const K: usize>(&self, samples: Samples, digits: [usize; K]) -> [Kept; K] {
        let mut kept = digits.map(|d| Kept {
            values: Vec::with_capacity(self.counts[d] as usize),
            weights: Vec::with_capacity(self.counts[d] as usize),
            low: u64::MAX,
            high: 0,
        });
        for (&v, &w) in samples.values.iter().zip(samples.weights) {
            let d = self.digit(v);
            for (k, &digit) in kept.iter_mut().zip(&digits) {
                if d == digit {
                    let key = order_key(v);
                    k.values.push(v);
                    k.weights.push(w);
                    (k.low, k.high) = (k.low.min(key), k.high.max(key));
                }
            }
        }
        kept
    }
}

/// For each target, the smallest value whose cumulative weight (values in increasing order)
/// reaches it. A radix selection on the values' order keys: each pass splits the remaining
/// keys' range into up to 2,048 equal digits (keys grow with the value's logarithm, so for
/// values that span decades the digits are a log scale), sums the weights per digit, and
/// keeps only the digit where the cumulative weight reaches the target. A pass reads the data
/// twice and moves nothing, where a selection moves elements at every step; each narrows the
/// range by 2¹⁰ or more, so there are at most seven, whatever the values, and the first is
/// shared by all targets. The answer is exact.
fn weighted_quantiles<const K: usize>(samples: Samples, targets: [f64; K]) -> [f64; K] {
    let Some(first) = DigitPass::new(samples) else {
        return targets.map(|t| quantile_by_sorting(samples, t));
    };
    let chosen = targets.map(|target| first.choose(target));
    let kept = first.values_in(samples, chosen.map(|(digit, _)| digit));
    let mut answers = targets;
    for ((answer, (_, below)), mut kept) in answers.iter_mut().zip(chosen).zip(kept) {
        let mut target = *answer - below;
        while let Some(pass) = DigitPass::new(kept.samples()) {
            let (digit, below) = pass.choose(target);
            let [narrower] = pass.values_in(kept.samples(), [digit]);
            kept = narrower;
            target -= below;
        }
        *answer = quantile_by_sorting(kept.samples(), target);
    }
    answers
}

/// [`weighted_quantiles`] on a few values (or values the bins cannot split): sort and walk.
fn quantile_by_sorting(samples: Samples, target: f64) -> f64 {
    let mut sorted: Vec<(f64, f64)> = samples
        .values
        .iter()
        .copied()
        .zip(samples.weights.iter().copied())
        .collect();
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

/// What the measures read of a non-degenerate triangle's map.
struct MeasuredTriangle {
    sigma1: f64,
    sigma2: f64,
    angle: f64,
    area: f64,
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
    // Each triangle's map is made where it is measured, not kept in a list first.
    let frames = surface_frames::frames_of(mesh);
    let frames = &frames.frames;
    let charts = ChartNormalization::of(mesh, layout, frames, mesh.face_count(), |k| k);
    let measured = one_pass_summary::summarize_triangles(
        mesh.face_count(),
        |f| charts.triangle_map(layout, &frames[f], f),
        options,
    );
    let mut report = report_of(mesh, layout, options, measured);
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
    let measured = one_pass_summary::summarize_triangles(maps.len(), |k| maps[k], options);
    report_of(mesh, layout, options, measured)
}

/// The report of `layout` with its triangles measured.
fn report_of(
    mesh: &TriMesh,
    layout: &UvLayout,
    options: MeasureOptions,
    measured: one_pass_summary::MeasuredLayout,
) -> DistortionReport {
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
        measures: Measure::ALL.into_iter().zip(measured.summaries).collect(),
        flipped_triangles: measured.flipped,
        degenerate_triangles: measured.degenerate,
        overlapping_pairs: None,
        uv_area,
        inside_unit_square: inside,
    }
}

/// The summary of one measure, `value(t)` of each measured triangle, by the full selection.
fn summarize_measure(
    measured: &[MeasuredTriangle],
    value: impl Fn(&MeasuredTriangle) -> f64,
) -> Summary {
    let weights: Vec<f64> = measured.iter().map(|t| t.area).collect();
    let mut values = Vec::with_capacity(measured.len());
    let totals = Totals::evaluating(measured, &mut values, value);
    summarize_with_totals(&values, &weights, totals)
}

/// For each target, the smallest of `values` whose cumulative weight (in increasing order)
/// reaches it.
fn weighted_quantiles_of<const K: usize>(
    values: &[f64],
    weights: &[f64],
    targets: [f64; K],
) -> [f64; K] {
    let keys = values.iter().map(|&v| order_key(v));
    let samples = Samples {
        values,
        weights,
        low: keys.clone().min().unwrap_or(0),
        high: keys.max().unwrap_or(0),
    };
    weighted_quantiles(samples, targets)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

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
                let (values, weights): (Vec<f64>, Vec<f64>) = samples.iter().copied().unzip();
                let keys = values.iter().map(|&v| order_key(v));
                let samples = Samples {
                    values: &values,
                    weights: &weights,
                    low: keys.clone().min().unwrap(),
                    high: keys.max().unwrap(),
                };
                let pair = [target, 0.95 * total];
                assert_eq!(
                    weighted_quantiles(samples, pair),
                    pair.map(|t| quantile_by_sorting(samples, t)),
                    "case {case}, n {n}, fractions {fraction} and 0.95"
                );
                assert_eq!(
                    weighted_quantiles(samples, [target])[0],
                    quantile_by_sorting(samples, target),
                    "case {case}, n {n}, fraction {fraction}"
                );
            }
        }
    }

    /// The series agrees with the library's `atan2` to a unit in the last place or two over
    /// the whole range it serves, and hands everything else to `atan2`.
    #[test]
    fn small_angle_atan2_is_atan2() {
        let mut state = 11u64;
        let mut worst: f64 = 0.0;
        for _ in 0..200_000 {
            let x = 1e-3 + crate::fixtures::noise(&mut state).abs() * 1e3;
            let y = x * 0.125 * 2.0 * crate::fixtures::noise(&mut state);
            let (ours, theirs) = (super::small_angle_atan2(y, x), y.atan2(x));
            if theirs != 0.0 {
                worst = worst.max(((ours - theirs) / theirs).abs());
            }
        }
        assert!(worst <= 2.0 * f64::EPSILON, "relative error {worst:e}");
        for (y, x) in [
            (1.0, 1.0),
            (0.2, 1.0),
            (1.0, -1.0),
            (0.0, -1.0),
            (-1.0, 0.0),
        ] {
            assert_eq!(super::small_angle_atan2(y, x), f64::atan2(y, x), "{y}, {x}");
        }
        assert!(super::small_angle_atan2(f64::NAN, 1.0).is_nan());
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
