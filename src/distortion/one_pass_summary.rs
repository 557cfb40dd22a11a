//! Every measure's summary (mean, max, median, 95th percentile) in one read of the triangles.
//!
//! Summarizing measure by measure writes each measure's values out and reads them back two or
//! three times for the quantiles: at 86k triangles that is about 75 MB of memory traffic for
//! twelve measures, and the bandwidth, not the arithmetic, sets the time. Here a sample of the
//! triangles (every `k`-th, about 4,096 of them) gives each quantile a bracket of values wide
//! enough to hold it with a margin of several standard errors. Then one pass over the
//! triangles, in fixed chunks on all cores, evaluates every measure of each triangle once,
//! totals them for the means and maxima, adds up the weight below each bracket, and keeps only
//! the values inside the brackets (a few percent). The quantile is then selected among those.
//!
//! The answer is exact, not an estimate: the kept values are every value inside the bracket,
//! and the bracket is used only when the weight below it and the weight up to its top show
//! that the quantile lies inside it. A measure whose bracket missed (a sample that was
//! unlucky), or that has a non-finite value, is summarized again from all its values by the
//! full selection. The chunks do not depend on the core count and are joined in order, so the
//! result is the same bits on any machine.

use super::{Measure, MeasureOptions, MeasuredTriangle, Summary, TriangleMap};

/// Triangles per chunk of the pass: fixed, so that sums are joined in the same order on any
/// core count.
const CHUNK: usize = 8192;

/// About this many triangles are sampled for the brackets.
const SAMPLE: usize = 4096;

/// Below this many triangles the summaries are taken by the full selection directly: the
/// sample would be most of them.
const SAMPLED_FROM: usize = 8 * SAMPLE;

/// The quantiles reported, as fractions of the total weight.
const QUANTILES: [f64; 2] = [0.5, 0.95];

/// A bracket's half-width, in standard errors of the sample's quantile.
const BRACKET_STANDARD_ERRORS: f64 = 4.0;

const MEASURES: usize = Measure::ALL.len();

/// The measures' places in [`Measure::ALL`].
const ALL_MEASURES: [usize; MEASURES] = {
    let mut all = [0; MEASURES];
    let mut m = 0;
    while m < MEASURES {
        all[m] = m;
        m += 1;
    }
    all
};

/// The summaries of every measure over the triangles `map_of(0..count)`, with the number of
/// flipped and degenerate triangles. Degenerate triangles are left out of the summaries.
pub(super) fn summarize_triangles(
    count: usize,
    map_of: impl Fn(usize) -> TriangleMap + Sync,
    options: MeasureOptions,
) -> MeasuredLayout {
    let evaluate = Evaluator { options };
    let brackets = if count >= SAMPLED_FROM {
        sample_brackets(count, &map_of, &evaluate)
    } else {
        None
    };
    let Some(brackets) = brackets else {
        return summarize_by_selection(count, &map_of, &evaluate, &[true; MEASURES]);
    };
    let chunks: Vec<std::ops::Range<usize>> = (0..count)
        .step_by(CHUNK)
        .map(|start| start..(start + CHUNK).min(count))
        .collect();
    let totals = crate::parallel::map_items(&chunks, |range| {
        ChunkTotals::of(range.clone(), &map_of, &evaluate, &brackets)
    })
    .into_iter()
    .fold(ChunkTotals::EMPTY, ChunkTotals::join);

    let found: Vec<Option<Summary>> =
        crate::parallel::map_items(&ALL_MEASURES, |&m| totals.summary(m));
    let mut summaries = [Summary::default(); MEASURES];
    let mut missed = [false; MEASURES];
    for (m, found) in found.into_iter().enumerate() {
        match found {
            Some(summary) => summaries[m] = summary,
            None => missed[m] = true,
        }
    }
    if missed.contains(&true) {
        let again = summarize_by_selection(count, &map_of, &evaluate, &missed);
        for m in (0..MEASURES).filter(|&m| missed[m]) {
            summaries[m] = again.summaries[m];
        }
    }
    MeasuredLayout {
        summaries,
        flipped: totals.flipped,
        degenerate: totals.degenerate,
    }
}

/// What [`summarize_triangles`] finds.
pub(super) struct MeasuredLayout {
    /// In [`Measure::ALL`] order.
    pub summaries: [Summary; MEASURES],
    pub flipped: usize,
    pub degenerate: usize,
}

/// Every measure's value of one triangle.
struct Evaluator {
    options: MeasureOptions,
}

impl Evaluator {
    fn measured(&self, map: &TriangleMap) -> MeasuredTriangle {
        let (sigma1, sigma2) = map.singular_values(self.options.direction);
        MeasuredTriangle {
            sigma1,
            sigma2,
            angle: map.angle_distortion_degrees,
            area: map.area,
        }
    }

    /// Measure `M` of [`Measure::ALL`], compiled for that measure alone.
    #[inline(always)]
    fn value_of<const M: usize>(&self, sigma1: f64, sigma2: f64, angle: f64, theta: f64) -> f64 {
        measure_value(Measure::ALL[M], sigma1, sigma2, angle, theta)
    }

    fn value(&self, m: Measure, t: &MeasuredTriangle) -> f64 {
        measure_value(m, t.sigma1, t.sigma2, t.angle, self.options.amips_theta)
    }
}

/// Measure `m` from the singular values and the angle distortion.
#[inline(always)]
fn measure_value(m: Measure, sigma1: f64, sigma2: f64, angle: f64, theta: f64) -> f64 {
    if m == Measure::AngleDistortion {
        angle
    } else {
        m.from_singular_values(sigma1, sigma2, theta)
    }
}

/// For each measure and quantile, the values `[low, high]` that should hold it.
struct Brackets {
    low: [[f64; 2]; MEASURES],
    high: [[f64; 2]; MEASURES],
}

/// Brackets from every `count / SAMPLE`-th triangle; `None` when too few of them can be
/// measured for a sample to say anything.
fn sample_brackets(
    count: usize,
    map_of: &(impl Fn(usize) -> TriangleMap + Sync),
    evaluate: &Evaluator,
) -> Option<Brackets> {
    let stride = count / SAMPLE;
    let sampled: Vec<usize> = (0..SAMPLE).map(|k| k * stride).collect();
    let blocks: Vec<&[usize]> = sampled.chunks(SAMPLE / 4).collect();
    let measured: Vec<MeasuredTriangle> = crate::parallel::map_items(&blocks, |block| {
        block
            .iter()
            .map(|&k| map_of(k))
            .filter(|map| !map.degenerate)
            .map(|map| evaluate.measured(&map))
            .collect::<Vec<_>>()
    })
    .into_iter()
    .flatten()
    .collect();
    if measured.len() < SAMPLE / 4 {
        return None;
    }
    // Per measure, the sample's quantiles at each fraction ∓ its margin.
    let ends = crate::parallel::map_items(&Measure::ALL, |&measure| {
        let (values, weights): (Vec<f64>, Vec<f64>) = measured
            .iter()
            .map(|t| (evaluate.value(measure, t), t.area))
            .filter(|(v, w)| v.is_finite() && w.is_finite())
            .unzip();
        let total: f64 = weights.iter().sum();
        let squares: f64 = weights.iter().map(|w| w * w).sum();
        if values.is_empty() || total <= 0.0 || squares <= 0.0 {
            // An empty bracket: the pass misses it and the full selection answers.
            return [[f64::INFINITY; 2], [f64::NEG_INFINITY; 2]];
        }
        // The sample's effective size under its weights, for the quantiles' standard error.
        let effective = total * total / squares;
        let margin = |fraction: f64| {
            BRACKET_STANDARD_ERRORS * (fraction * (1.0 - fraction) / effective).sqrt()
                + 2.0 / effective
        };
        let [m0, m1] = QUANTILES.map(margin);
        let [f0, f1] = QUANTILES;
        let fractions = [f0 - m0, f0 + m0, f1 - m1, f1 + m1];
        let at = super::weighted_quantiles_of(&values, &weights, fractions.map(|f| f * total));
        let end = |k: usize, beyond: f64| {
            if (0.0..1.0).contains(&fractions[k]) && fractions[k] > 0.0 {
                at[k]
            } else {
                beyond
            }
        };
        [
            [end(0, f64::NEG_INFINITY), end(2, f64::NEG_INFINITY)],
            [end(1, f64::INFINITY), end(3, f64::INFINITY)],
        ]
    });
    Some(Brackets {
        low: std::array::from_fn(|m| ends[m][0]),
        high: std::array::from_fn(|m| ends[m][1]),
    })
}

/// One chunk's totals per measure, and the values it found inside each bracket.
struct ChunkTotals {
    weight: f64,
    count: usize,
    measures: [MeasureTotals; MEASURES],
    flipped: usize,
    degenerate: usize,
}

/// One measure's totals over a chunk.
#[derive(Clone, Default)]
struct MeasureTotals {
    weighted: f64,
    max: f64,
    finite: bool,
    /// The weight of the values below each bracket.
    below: [f64; 2],
    /// The values inside each bracket, and their weights.
    inside: [Vec<(f64, f64)>; 2],
}

impl ChunkTotals {
    const EMPTY: Self = Self {
        weight: 0.0,
        count: 0,
        measures: [const {
            MeasureTotals {
                weighted: 0.0,
                max: f64::NEG_INFINITY,
                finite: true,
                below: [0.0; 2],
                inside: [Vec::new(), Vec::new()],
            }
        }; MEASURES],
        flipped: 0,
        degenerate: 0,
    };

    /// The totals of the triangles `map_of(range)`.
    fn of(
        range: std::ops::Range<usize>,
        map_of: &impl Fn(usize) -> TriangleMap,
        evaluate: &Evaluator,
        brackets: &Brackets,
    ) -> Self {
        let mut chunk = Self::EMPTY;
        let mut records = ChunkRecords {
            sigma1: Vec::with_capacity(range.len()),
            sigma2: Vec::with_capacity(range.len()),
            angle: Vec::with_capacity(range.len()),
            area: Vec::with_capacity(range.len()),
        };
        for k in range {
            let map = map_of(k);
            chunk.flipped += map.flipped as usize;
            if map.degenerate {
                chunk.degenerate += 1;
            } else {
                let t = evaluate.measured(&map);
                records.sigma1.push(t.sigma1);
                records.sigma2.push(t.sigma2);
                records.angle.push(t.angle);
                records.area.push(t.area);
            }
        }
        chunk.count = records.area.len();
        chunk.weight = records.area.iter().sum();
        let mut values = Vec::with_capacity(chunk.count);
        let mut scratch = [Vec::new(), Vec::new()];
        // Measure by measure over the chunk's records (which stay in the cache), so that each
        // measure's totals stay in registers and its formula is compiled on its own.
        let theta = evaluate.options.amips_theta;
        macro_rules! each_measure {
            ($($m:literal)*) => {
                [$(MeasureTotals::of(
                    &records,
                    |sigma1, sigma2, angle| evaluate.value_of::<$m>(sigma1, sigma2, angle, theta),
                    brackets,
                    $m,
                    &mut values,
                    &mut scratch,
                )),*]
            };
        }
        chunk.measures = each_measure!(0 1 2 3 4 5 6 7 8 9 10 11);
        chunk
    }

    fn join(mut self, other: Self) -> Self {
        self.weight += other.weight;
        self.count += other.count;
        for (mine, theirs) in self.measures.iter_mut().zip(other.measures) {
            mine.weighted += theirs.weighted;
            mine.max = mine.max.max(theirs.max);
            mine.finite &= theirs.finite;
            for q in 0..2 {
                mine.below[q] += theirs.below[q];
            }
            for (values, more) in mine.inside.iter_mut().zip(theirs.inside) {
                values.extend(more);
            }
        }
        self.flipped += other.flipped;
        self.degenerate += other.degenerate;
        self
    }

    /// Measure `m`'s summary, or `None` when it has a non-finite value or a quantile fell
    /// outside its bracket.
    fn summary(&self, m: usize) -> Option<Summary> {
        let totals = &self.measures[m];
        if !totals.finite || self.count == 0 || self.weight <= 0.0 {
            return None;
        }
        let mut quantiles = [0.0; 2];
        for (q, quantile) in quantiles.iter_mut().enumerate() {
            let target = QUANTILES[q] * self.weight;
            let inside = &totals.inside[q];
            let below = totals.below[q];
            let up_to_top = below + inside.iter().map(|s| s.1).sum::<f64>();
            if !(below < target && target <= up_to_top) {
                return None;
            }
            let (values, weights): (Vec<f64>, Vec<f64>) = inside.iter().copied().unzip();
            [*quantile] = super::weighted_quantiles_of(&values, &weights, [target - below]);
        }
        Some(Summary {
            mean: totals.weighted / self.weight,
            max: totals.max,
            median: quantiles[0],
            p95: quantiles[1],
        })
    }
}

impl MeasureTotals {
    /// The totals of measure `m`, `value(σ1, σ2, angle)`, over a chunk's records; `values`
    /// is room for the chunk's values.
    fn of(
        records: &ChunkRecords,
        value: impl Fn(f64, f64, f64) -> f64,
        brackets: &Brackets,
        m: usize,
        values: &mut Vec<f64>,
        scratch: &mut [Vec<(f64, f64)>; 2],
    ) -> Self {
        // First the values and the sums, in four lanes the compiler can keep in vector
        // registers; then the brackets over the values written. The values' order fixes the
        // sums' rounding, whatever the machine.
        let n = records.area.len();
        values.clear();
        values
            .extend((0..n).map(|i| value(records.sigma1[i], records.sigma2[i], records.angle[i])));
        let (mut weighted, mut max) = ([0.0; 4], [f64::NEG_INFINITY; 4]);
        let (quads, tail) = values.as_chunks::<4>();
        let (area_quads, area_tail) = records.area.as_chunks::<4>();
        for (v, w) in quads.iter().zip(area_quads) {
            for lane in 0..4 {
                weighted[lane] += v[lane] * w[lane];
                max[lane] = f64::max(max[lane], v[lane]);
            }
        }
        for (lane, (&v, &w)) in tail.iter().zip(area_tail).enumerate() {
            weighted[lane] += v * w;
            max[lane] = f64::max(max[lane], v);
        }
        let weighted = (weighted[0] + weighted[1]) + (weighted[2] + weighted[3]);
        let max = max.into_iter().fold(f64::NEG_INFINITY, f64::max);

        let [low0, low1] = brackets.low[m];
        let [high0, high1] = brackets.high[m];
        // Branch-free: which side of a bracket a value falls on is a coin toss, and a
        // mispredicted branch costs more than the rest of the loop. Every value is written
        // at the end of each bracket's kept values, which grow only past those inside.
        let (mut below0, mut below1) = (0.0, 0.0);
        scratch[0].resize(n + 1, (0.0, 0.0));
        scratch[1].resize(n + 1, (0.0, 0.0));
        let (mut kept0, mut kept1) = (0, 0);
        let [first, second] = scratch;
        for (&v, &w) in values.iter().zip(&records.area) {
            below0 += if v < low0 { w } else { 0.0 };
            below1 += if v < low1 { w } else { 0.0 };
            first[kept0] = (v, w);
            kept0 += ((v >= low0) & (v <= high0)) as usize;
            second[kept1] = (v, w);
            kept1 += ((v >= low1) & (v <= high1)) as usize;
        }
        let inside = [first[..kept0].to_vec(), second[..kept1].to_vec()];
        Self {
            weighted,
            max,
            // A NaN or infinite value makes the weighted sum so (weights are positive); a
            // finite sum that overflowed is sent to the full selection too, which is right.
            finite: weighted.is_finite(),
            below: [below0, below1],
            inside,
        }
    }
}

/// A chunk's measured triangles, a column per field.
struct ChunkRecords {
    sigma1: Vec<f64>,
    sigma2: Vec<f64>,
    angle: Vec<f64>,
    area: Vec<f64>,
}

/// The summaries of the measures marked in `which` by the full selection over all values.
fn summarize_by_selection(
    count: usize,
    map_of: &(impl Fn(usize) -> TriangleMap + Sync),
    evaluate: &Evaluator,
    which: &[bool; MEASURES],
) -> MeasuredLayout {
    let maps: Vec<(MeasuredTriangle, bool, bool)> = crate::parallel::map_ranges(count, |range| {
        range
            .map(|k| {
                let map = map_of(k);
                (evaluate.measured(&map), map.flipped, map.degenerate)
            })
            .collect()
    });
    let flipped = maps.iter().filter(|t| t.1).count();
    let degenerate = maps.iter().filter(|t| t.2).count();
    let measured: Vec<MeasuredTriangle> = maps.into_iter().filter(|t| !t.2).map(|t| t.0).collect();
    let chosen: Vec<usize> = (0..MEASURES).filter(|&m| which[m]).collect();
    let found = crate::parallel::map_items(&chosen, |&m| {
        super::summarize_measure(&measured, |t| evaluate.value(Measure::ALL[m], t))
    });
    let mut summaries = [Summary::default(); MEASURES];
    for (m, summary) in chosen.into_iter().zip(found) {
        summaries[m] = summary;
    }
    MeasuredLayout {
        summaries,
        flipped,
        degenerate,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A map with the given singular values (surface → UV) and area.
    fn map(s1: f64, s2: f64, area: f64) -> TriangleMap {
        TriangleMap {
            jacobian: [[s1, 0.0], [0.0, s2]],
            s1,
            s2,
            flipped: false,
            degenerate: false,
            angle_distortion_degrees: (s1 / s2).ln() * 10.0,
            area,
        }
    }

    /// Summaries by the one pass and by the full selection, compared: quantiles and maxima
    /// to the bit (both select the same value), means to rounding.
    fn assert_same_as_selection(count: usize, map_of: impl Fn(usize) -> TriangleMap + Sync) {
        let options = MeasureOptions::default();
        let one_pass = summarize_triangles(count, &map_of, options);
        let evaluate = Evaluator { options };
        let full = summarize_by_selection(count, &map_of, &evaluate, &[true; MEASURES]);
        assert_eq!(one_pass.flipped, full.flipped);
        assert_eq!(one_pass.degenerate, full.degenerate);
        for (m, (a, b)) in one_pass.summaries.iter().zip(&full.summaries).enumerate() {
            let what = Measure::ALL[m];
            assert_eq!(a.median.to_bits(), b.median.to_bits(), "{what:?} median");
            assert_eq!(a.p95.to_bits(), b.p95.to_bits(), "{what:?} p95");
            assert_eq!(a.max.to_bits(), b.max.to_bits(), "{what:?} max");
            let scale = a.mean.abs().max(b.mean.abs()).max(1e-300);
            assert!(
                (a.mean - b.mean).abs() <= 1e-12 * scale || a.mean.to_bits() == b.mean.to_bits(),
                "{what:?} mean {} against {}",
                a.mean,
                b.mean
            );
        }
    }

    /// A pseudo-random number in [0, 1) from an index.
    fn noise(k: usize) -> f64 {
        let mut x = (k as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0x2545_f491_4f6c_dd1d;
        x ^= x >> 29;
        x = x.wrapping_mul(0xbf58_476d_1ce4_e5b9);
        x ^= x >> 32;
        (x >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn a_real_layout_summarizes_as_the_full_selection_does() {
        let (mesh, topology) = crate::fixtures::armadillo_cut();
        assert!(
            mesh.face_count() >= SAMPLED_FROM,
            "the sampled path is the one tested"
        );
        let uvs = crate::param::lscm(&mesh, &topology, &[]).unwrap().uvs;
        let layout = crate::mesh::UvLayout::single_chart(&mesh, &uvs);
        let maps = super::super::triangle_maps(&mesh, &layout);
        assert_same_as_selection(maps.len(), |k| maps[k]);
    }

    #[test]
    fn random_values_with_uneven_weights_summarize_as_the_full_selection_does() {
        // Areas over six decades, stretches over three: the sample's effective size is small.
        assert_same_as_selection(100_003, |k| {
            let s2 = 0.1 + noise(k);
            map(
                s2 * (1.0 + 5.0 * noise(k + 7)),
                s2,
                10f64.powf(6.0 * noise(k + 3)),
            )
        });
    }

    #[test]
    fn a_sample_that_misses_falls_back_to_the_full_selection() {
        // Every sampled triangle (a multiple of the stride) is stretched and squashed tenfold,
        // the others are near isometric: each bracket from the sample misses its quantile.
        let count = 50_000;
        let stride = count / SAMPLE;
        let map_of = |k: usize| {
            if k.is_multiple_of(stride) {
                map(10.0 + noise(k), 0.1, 1.0)
            } else {
                map(1.0 + 0.01 * noise(k), 1.0 - 0.01 * noise(k + 1), 1.0)
            }
        };
        let evaluate = Evaluator {
            options: MeasureOptions::default(),
        };
        let brackets = sample_brackets(count, &map_of, &evaluate).unwrap();
        let chunks = ChunkTotals::of(0..count, &map_of, &evaluate, &brackets);
        let hit: Vec<Measure> = (0..MEASURES)
            .filter(|&m| chunks.summary(m).is_some())
            .map(|m| Measure::ALL[m])
            .collect();
        assert!(hit.is_empty(), "the brackets miss, but {hit:?} hit");
        assert_same_as_selection(count, map_of);
    }

    #[test]
    fn non_finite_values_and_degenerate_triangles_are_handled_as_by_the_full_selection() {
        assert_same_as_selection(60_000, |k| {
            let mut m = map(1.0 + noise(k), 0.5 + 0.5 * noise(k + 1), 1.0);
            if k.is_multiple_of(997) {
                m.s2 = 0.0; // infinite stretch the other way
            }
            if k.is_multiple_of(1009) {
                m.angle_distortion_degrees = f64::NAN;
            }
            m.degenerate = k.is_multiple_of(1013);
            m.flipped = k.is_multiple_of(3);
            m
        });
    }

    #[test]
    fn a_small_layout_is_summarized_by_the_full_selection() {
        assert_same_as_selection(1000, |k| map(1.0 + noise(k), 1.0, 1.0 + noise(k + 1)));
    }
}
