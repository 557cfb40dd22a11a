//! The scale a heatmap is drawn on: its range (fixed, or chosen from the values), whether it is
//! linear or logarithmic, what falls outside it, and the ticks its legend shows.
//!
//! A legend must not mislead. Values beyond the range get colours of their own
//! ([`colormap::OVER_RANGE`], and [`colormap::UNDER_RANGE`] on the diverging scale) rather than
//! the end colour, and the share of the area beyond each end is kept so that the legend can
//! state the clipping. A measure whose range spans a decade or more is drawn on a log scale, so
//! that a layout whose values run from 1 to 1,000 is not one colour with a few bright specks.

use super::colormap;
use crate::distortion::{Measure, MeasureOptions, Summary};

/// The colour range of a heatmap: fixed, or chosen from the values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HeatRange {
    /// From the measure's ideal to the area-weighted 95th percentile (for the area ratio: a
    /// symmetric log range covering the 5th to 95th percentiles).
    Auto,
    Fixed {
        low: f64,
        high: f64,
    },
}

/// How values are placed along the colour bar.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScaleKind {
    /// Sequential, linear in the value.
    Linear,
    /// Sequential, linear in the value's logarithm (the range spans a decade or more).
    Log,
    /// Diverging on a log scale centred on 1 (the area ratio: halved and doubled are as far).
    DivergingLog,
}

/// A range this many times its low end or more is drawn on a log scale.
const LOG_SCALE_SPAN: f64 = 10.0;

/// Positions this far past an end count as beyond it (rounding of a value equal to the end).
const END_TOLERANCE: f64 = 1e-9;

/// The scale a heatmap is drawn on, with what its legend shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeatScale {
    pub measure: Measure,
    pub low: f64,
    pub high: f64,
    pub kind: ScaleKind,
    /// Area-weighted mean, median, 95th percentile and max of the values (NaN left out).
    pub summary: Summary,
    /// Share of the measured area whose value lies below `low` and above `high`.
    pub below: f64,
    pub above: f64,
}

impl HeatScale {
    /// The scale for `values` (one per face, weighted by `weights`) under `range`.
    pub fn new(measure: Measure, values: &[f64], weights: &[f64], range: HeatRange) -> Self {
        let summary = crate::distortion::summarize_values(values, weights);
        let diverging = measure == Measure::AreaRatio;
        let (low, high) = match range {
            HeatRange::Fixed { low, high } => (low, high),
            HeatRange::Auto if diverging => {
                let logs: Vec<f64> = values
                    .iter()
                    .map(|v| if *v > 0.0 { v.ln().abs() } else { f64::NAN })
                    .collect();
                let spread = crate::distortion::summarize_values(&logs, weights)
                    .p95
                    .max(0.05);
                ((-spread).exp(), spread.exp())
            }
            HeatRange::Auto => {
                let ideal = measure.ideal(MeasureOptions::default().amips_theta);
                // A perfect map still gets a readable (if flat) scale.
                (ideal, summary.p95.max(ideal + 1e-3 * ideal.abs().max(1.0)))
            }
        };
        let kind = if diverging {
            ScaleKind::DivergingLog
        } else if low > 0.0 && high >= LOG_SCALE_SPAN * low {
            ScaleKind::Log
        } else {
            ScaleKind::Linear
        };
        let mut scale = Self {
            measure,
            low,
            high,
            kind,
            summary,
            below: 0.0,
            above: 0.0,
        };
        let (mut below, mut above, mut total) = (0.0, 0.0, 0.0);
        for (&value, &weight) in values.iter().zip(weights) {
            let t = scale.unclamped_position(value);
            if t.is_nan() || !weight.is_finite() {
                continue;
            }
            total += weight;
            if t < -END_TOLERANCE {
                below += weight;
            } else if t > 1.0 + END_TOLERANCE {
                above += weight;
            }
        }
        if total > 0.0 {
            scale.below = below / total;
            scale.above = above / total;
        }
        scale
    }

    /// One scale for several layouts of a mesh (a comparison), so that a value has one colour
    /// in all of them: the automatic range of all their values together, each layout's
    /// values then counted against it. `sets` holds (values, weights) per layout.
    pub fn shared(measure: Measure, sets: &[(&[f64], &[f64])]) -> Vec<Self> {
        let values: Vec<f64> = sets.iter().flat_map(|(v, _)| v.iter().copied()).collect();
        let weights: Vec<f64> = sets.iter().flat_map(|(_, w)| w.iter().copied()).collect();
        let joint = Self::new(measure, &values, &weights, HeatRange::Auto);
        let range = HeatRange::Fixed {
            low: joint.low,
            high: joint.high,
        };
        sets.iter()
            .map(|(v, w)| Self::new(measure, v, w, range))
            .collect()
    }

    /// True when the scale is logarithmic (sequential or diverging).
    pub fn is_log(&self) -> bool {
        self.kind != ScaleKind::Linear
    }

    /// Position of `value` along the scale, 0 at `low` and 1 at `high`, not clamped (NaN for
    /// NaN, and for values a log scale cannot place).
    pub fn unclamped_position(&self, value: f64) -> f64 {
        if self.is_log() {
            let (a, b) = (self.low.max(1e-300).ln(), self.high.max(1e-300).ln());
            if value <= 0.0 {
                return if value.is_nan() { f64::NAN } else { -1.0 };
            }
            (value.ln() - a) / (b - a)
        } else {
            (value - self.low) / (self.high - self.low)
        }
    }

    /// Position of `value` on the scale, 0 to 1 (clamped).
    pub fn position(&self, value: f64) -> f32 {
        let t = self.unclamped_position(value);
        if t.is_nan() {
            f32::NAN
        } else {
            t.clamp(0.0, 1.0) as f32
        }
    }

    /// The colour at position `t` (0 to 1) of the bar.
    pub fn color_at(&self, t: f32) -> [f32; 3] {
        match self.kind {
            ScaleKind::DivergingLog => colormap::diverging(t),
            _ => colormap::sequential(t),
        }
    }

    /// The colour of `value`: its place on the bar, or the over-range (and, diverging, the
    /// under-range) colour beyond the ends. A sequential scale starts at the ideal, so what
    /// lies below it takes the low end's colour.
    pub fn color(&self, value: f64) -> [f32; 3] {
        let t = self.unclamped_position(value);
        if t > 1.0 + END_TOLERANCE {
            colormap::over_range()
        } else if t < -END_TOLERANCE && self.kind == ScaleKind::DivergingLog {
            colormap::under_range()
        } else {
            self.color_at(self.position(value))
        }
    }

    /// The value at position `t` of the bar.
    pub fn value_at(&self, t: f64) -> f64 {
        if self.is_log() {
            (self.low.ln() + t * (self.high.ln() - self.low.ln())).exp()
        } else {
            self.low + t * (self.high - self.low)
        }
    }

    /// The values the legend labels: both ends, and round values between them (multiples of
    /// 1, 2 or 5 times a power of ten; on a log scale the powers of ten, with their 2× and 5×
    /// when the range spans less than three decades), none crowding an end.
    pub fn ticks(&self) -> Vec<f64> {
        let (low, high) = (self.low, self.high);
        if !(low.is_finite() && high.is_finite() && high > low) {
            return vec![low];
        }
        let mut inner = Vec::new();
        if self.is_log() && low > 0.0 {
            let decades = (high / low).log10();
            let steps: &[f64] = if decades < 3.0 {
                &[1.0, 2.0, 5.0]
            } else {
                &[1.0]
            };
            let mut power = 10f64.powi(low.log10().floor() as i32);
            while power <= high && inner.len() < 64 {
                for step in steps {
                    inner.push(power * step);
                }
                power *= 10.0;
            }
        } else {
            let step = round_step((high - low) / 4.0);
            let mut k = (low / step).ceil();
            while k * step <= high && inner.len() < 64 {
                inner.push(k * step);
                k += 1.0;
            }
        }
        // Interior ticks keep clear of the ends, measured along the bar.
        let mut ticks = vec![low];
        for value in inner {
            let t = self.unclamped_position(value);
            if t > 0.08 && t < 0.92 {
                ticks.push(value);
            }
        }
        ticks.push(high);
        ticks
    }
}

/// The round step (1, 2 or 5 times a power of ten) nearest above `rough`.
fn round_step(rough: f64) -> f64 {
    let power = 10f64.powf(rough.log10().floor());
    let mantissa = rough / power;
    let factor = if mantissa <= 1.0 {
        1.0
    } else if mantissa <= 2.0 {
        2.0
    } else if mantissa <= 5.0 {
        5.0
    } else {
        10.0
    };
    factor * power
}

/// A value as a legend writes it: three or four significant figures, plain up to 99,999 and
/// down to 0.001, in exponent form beyond.
pub fn format_value(value: f64) -> String {
    let size = value.abs();
    if !value.is_finite() {
        return format!("{value}");
    }
    if size == 0.0 {
        return "0".into();
    }
    let text = if !(1e-3..1e5).contains(&size) {
        format!("{value:.2e}")
    } else if size >= 100.0 {
        format!("{value:.0}")
    } else if size >= 10.0 {
        format!("{value:.1}")
    } else if size >= 1.0 {
        format!("{value:.3}")
    } else {
        format!("{value:.4}")
    };
    if text.contains('.') && !text.contains('e') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn area_ratio_scale_is_centred_on_one() {
        let values = [0.5, 1.0, 2.0, 1.0];
        let scale = HeatScale::new(Measure::AreaRatio, &values, &[1.0; 4], HeatRange::Auto);
        assert_eq!(scale.kind, ScaleKind::DivergingLog);
        assert!((scale.position(1.0) - 0.5).abs() < 1e-6);
        assert!(scale.position(0.5) < 0.1 && scale.position(2.0) > 0.9);
    }

    #[test]
    fn sequential_scale_starts_at_the_ideal() {
        let values = [1.0, 1.2, 1.5];
        let scale = HeatScale::new(Measure::ConformalRatio, &values, &[1.0; 3], HeatRange::Auto);
        assert_eq!(scale.low, 1.0);
        assert_eq!(scale.kind, ScaleKind::Linear);
        assert_eq!(scale.position(1.0), 0.0);
        assert_eq!(scale.position(10.0), 1.0);
    }

    /// Nineteen faces near 1 and one at 5.96 (camelhead's conformal-ratio max): the range ends
    /// at the 95th percentile, the last face is over it, gets the over-range colour, and the
    /// share of the area it covers is what the legend states.
    #[test]
    fn values_beyond_the_range_are_counted_and_coloured_apart() {
        let mut values = vec![1.05; 19];
        values.push(5.96);
        let weights = vec![1.0; 20];
        let scale = HeatScale::new(Measure::ConformalRatio, &values, &weights, HeatRange::Auto);
        assert!(scale.high < 5.96, "the range is clipped at {}", scale.high);
        assert!((scale.above - 0.05).abs() < 1e-12, "above {}", scale.above);
        assert_eq!(scale.below, 0.0);
        assert_eq!(scale.summary.max, 5.96);
        assert_eq!(scale.color(5.96), colormap::over_range());
        assert_ne!(scale.color(scale.high), colormap::over_range());
        assert_eq!(scale.color(scale.high), scale.color_at(1.0));
    }

    /// Dirichlet energy from 1 to 1,350 (camelhead under LSCM): a log scale, so the value 37
    /// (the geometric middle) sits mid-bar instead of at 3 % of it.
    #[test]
    fn a_range_of_decades_is_drawn_on_a_log_scale() {
        let scale = HeatScale::new(
            Measure::Dirichlet,
            &[],
            &[],
            HeatRange::Fixed {
                low: 1.0,
                high: 1350.0,
            },
        );
        assert_eq!(scale.kind, ScaleKind::Log);
        assert!((scale.position(1350f64.sqrt()) - 0.5).abs() < 1e-6);
        let ticks = scale.ticks();
        assert_eq!(ticks.first(), Some(&1.0));
        assert_eq!(ticks.last(), Some(&1350.0));
        assert!(ticks.contains(&10.0) && ticks.contains(&100.0), "{ticks:?}");
        let narrow = HeatScale::new(
            Measure::ConformalRatio,
            &[],
            &[],
            HeatRange::Fixed {
                low: 1.0,
                high: 1.2,
            },
        );
        assert_eq!(narrow.kind, ScaleKind::Linear);
        let ticks = narrow.ticks();
        assert_eq!(ticks.len(), 5, "{ticks:?}");
        assert!((ticks[2] - 1.1).abs() < 1e-12);
    }

    /// A shared scale has one range for every layout, so one value has one colour in all of
    /// them (apart, the two automatic ranges colour 1.05 differently); each layout keeps its
    /// own statistics.
    #[test]
    fn a_shared_scale_colours_a_value_alike_in_every_layout() {
        let a: Vec<f64> = (0..100).map(|k| 1.0 + 0.001 * k as f64).collect();
        let b: Vec<f64> = (0..100).map(|k| 1.0 + 0.01 * k as f64).collect();
        let w = vec![1.0; 100];
        let alone =
            [&a, &b].map(|v| HeatScale::new(Measure::ConformalRatio, v, &w, HeatRange::Auto));
        assert_ne!(
            alone[0].color(1.05),
            alone[1].color(1.05),
            "apart, 1.05 differs"
        );
        let shared = HeatScale::shared(Measure::ConformalRatio, &[(&a, &w), (&b, &w)]);
        assert_eq!(
            (shared[0].low, shared[0].high),
            (shared[1].low, shared[1].high)
        );
        for value in [1.0, 1.02, 1.05, 1.5, 3.0] {
            assert_eq!(shared[0].color(value), shared[1].color(value), "{value}");
        }
        assert_eq!(shared[0].summary.max, a[99]);
        assert_eq!(shared[1].summary.max, b[99]);
    }

    #[test]
    fn values_are_written_short() {
        assert_eq!(format_value(1.0), "1");
        assert_eq!(format_value(1.2), "1.2");
        assert_eq!(format_value(1.0736), "1.074");
        assert_eq!(format_value(1350.0), "1350");
        assert_eq!(format_value(71139.0), "71139");
        assert_eq!(format_value(250000.0), "2.50e5");
        assert_eq!(format_value(0.05), "0.05");
        assert_eq!(format_value(0.0), "0");
    }
}
