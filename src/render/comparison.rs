//! Two layouts of one mesh compared on one measure: the colours of both on one shared range,
//! the per-triangle difference `ln(B / A)` on a diverging scale centred on 0 (purple where B
//! is lower, orange where it is higher), and the rows of their summary table. The editor's
//! compare view and `uvlab render --compare` both take them from here, so the two pictures
//! agree value for value.

use super::colormap;
use super::heat_scale::{HeatRange, HeatScale, format_value};
use super::scene;
use crate::distortion::{Measure, TriangleMap};
use crate::unwrap::pipeline::Outcome;

/// Added to both values of a measure whose ideal is 0 before their ratio is taken.
const RATIO_FLOOR: f64 = 1e-6;

/// The narrowest difference range drawn: below it, rounding noise would fill the scale.
const LEAST_SPREAD: f64 = 1e-3;

/// The colours and scales of a comparison of A and B (two layouts of one mesh).
#[derive(Clone, Debug)]
pub struct Compared {
    /// A's and B's scales: one range, each with its own summary and clipped shares.
    pub scales: [HeatScale; 2],
    /// Per face, A's and B's colour on the shared range.
    pub colors: [Vec<[f32; 3]>; 2],
    /// Per face, `ln(B / A)` (NaN where either value is missing).
    pub ratios: Vec<f64>,
    /// The difference scale's half-width: the area-weighted 95th percentile of `|ln(B / A)|`.
    pub spread: f64,
    /// Per face, the colour of its difference on ±`spread`.
    pub difference_colors: Vec<[f32; 3]>,
}

impl Compared {
    /// Compares the triangle maps of A and B (of one mesh, face for face) on `measure`. With
    /// `HeatRange::Auto` the shared range is the automatic range of both layouts' values
    /// together; a fixed range is used for both as it is.
    pub fn new(maps: [&[TriangleMap]; 2], measure: Measure, range: HeatRange) -> Self {
        let values = maps.map(|m| scene::face_values(m, measure));
        let areas: Vec<f64> = maps[0].iter().map(|m| m.area).collect();
        let scales = match range {
            HeatRange::Auto => {
                let shared =
                    HeatScale::shared(measure, &[(&values[0], &areas), (&values[1], &areas)]);
                [shared[0], shared[1]]
            }
            fixed => [0, 1].map(|k| HeatScale::new(measure, &values[k], &areas, fixed)),
        };
        let colors = [0, 1].map(|k| values[k].iter().map(|&v| scales[k].color(v)).collect());
        let ratios = log_ratios(&values[0], &values[1], measure);
        let magnitudes: Vec<f64> = ratios.iter().map(|d| d.abs()).collect();
        let spread = crate::distortion::summarize_values(&magnitudes, &areas)
            .p95
            .max(LEAST_SPREAD);
        let difference_colors = ratios
            .iter()
            .map(|&d| difference_color(d, spread))
            .collect();
        Self {
            scales,
            colors,
            ratios,
            spread,
            difference_colors,
        }
    }

    /// The difference view's caption: what it shows and its range.
    pub fn difference_caption(&self, measure: Measure) -> String {
        format!(
            "difference ln(B / A) of {}\npurple: B lower, orange: B higher, range ±{}",
            measure.name(),
            format_value(self.spread)
        )
    }
}

/// Per face, `ln(b / a)` of the two values (NaN where either is missing).
pub fn log_ratios(a: &[f64], b: &[f64], measure: Measure) -> Vec<f64> {
    let floor = if measure.ideal(1.0) > 0.0 {
        0.0
    } else {
        RATIO_FLOOR
    };
    a.iter()
        .zip(b)
        .map(|(&a, &b)| ((b + floor) / (a + floor)).ln())
        .collect()
}

/// The colour of log ratio `d` on a symmetric range ±`spread`, white at 0; beyond, the
/// out-of-range colours.
pub fn difference_color(d: f64, spread: f64) -> [f32; 3] {
    if d.is_nan() {
        return [0.2; 3];
    }
    let t = 0.5 + 0.5 * d / spread;
    if t > 1.0 {
        colormap::over_range()
    } else if t < 0.0 {
        colormap::under_range()
    } else {
        colormap::diverging(t as f32)
    }
}

/// The rows of the summary table: a label, then A's and B's value. `times` (milliseconds of
/// the whole unwrap) adds a row; pictures meant to be the same bytes every run leave it out.
pub fn summary_rows(
    outcomes: [&Outcome; 2],
    names: &[String; 2],
    scales: &[HeatScale; 2],
    measure: Measure,
    times: Option<[f64; 2]>,
) -> Vec<[String; 3]> {
    let mut rows = vec![[
        String::new(),
        format!("A: {}", names[0]),
        format!("B: {}", names[1]),
    ]];
    let mut row = |label: &str, value: &dyn Fn(usize) -> String| {
        rows.push([label.to_string(), value(0), value(1)]);
    };
    row(&format!("{} mean", measure.name()), &|k| {
        format_value(scales[k].summary.mean)
    });
    row("median", &|k| format_value(scales[k].summary.median));
    row("95th percentile", &|k| format_value(scales[k].summary.p95));
    row("max", &|k| format_value(scales[k].summary.max));
    row("flipped triangles", &|k| {
        outcomes[k].report.flipped_triangles.to_string()
    });
    row("overlapping pairs", &|k| {
        outcomes[k].overlapping_pairs.len().to_string()
    });
    row("charts", &|k| outcomes[k].layout.chart_count.to_string());
    row("seam length", &|k| format_value(outcomes[k].seam_length));
    if let Some(times) = times {
        row("time", &|k| format!("{:.1} ms", times[k]));
    }
    rows
}
