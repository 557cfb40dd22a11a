//! The heatmap's measure as an area-weighted histogram, linked to both views.
//!
//! The histogram lies on the legend's axis ([`crate::distortion::histogram`]): equal bins
//! along the colour bar, each bar in its colour, one bar each for what lies below and above
//! the bar in the out-of-range colours, its cumulative curve (right axis), and mean, median and
//! 95th percentile marked. Dragging across it brushes a range of bins: the triangles in them
//! stay lit in both views and the rest are dimmed; a click brushes one bin, a double click or
//! "Clear" ends the brush. The triangle under the pointer in either view outlines its bin.

use egui_plot::{Bar, BarChart, GridMark, Line, Plot, PlotPoints, Span, VLine};

use super::{Command, UvlabApp};
use crate::distortion::histogram::Histogram;
use crate::render::colormap;
use crate::render::heat_scale::{HeatScale, format_value};
use crate::render::marks::FaceBits;

/// Equal bins along the colour bar.
pub const INNER_BINS: usize = 40;

/// The histogram of what the heatmap shows, and the brushed range of its bins.
#[derive(Clone, Debug)]
pub struct Brushing {
    pub histogram: Histogram,
    /// Each face's value of the measure (NaN for degenerate faces).
    pub values: Vec<f64>,
    /// Brushed bins, first and last (inclusive).
    pub brush: Option<(usize, usize)>,
    /// Where the current drag started, as a bin.
    anchor: Option<usize>,
}

impl Brushing {
    /// The histogram of `values` (one per face, weighted by `areas`) on `scale`'s axis; the
    /// brush of `previous` carries over when the bins are the same count.
    pub fn new(
        values: Vec<f64>,
        areas: &[f64],
        scale: &HeatScale,
        previous: Option<&Self>,
    ) -> Self {
        let histogram = Histogram::new(
            &values,
            areas,
            scale.low,
            scale.high,
            INNER_BINS,
            scale.is_log(),
        );
        Self {
            histogram,
            values,
            brush: previous.and_then(|p| p.brush),
            anchor: None,
        }
    }

    /// Per face, whether the brush takes it (none when there is no brush).
    pub fn brushed_faces(&self) -> Vec<bool> {
        let mut brushed = vec![false; self.values.len()];
        if let Some((first, last)) = self.brush {
            for f in self.histogram.faces_in(&self.values, first, last) {
                brushed[f as usize] = true;
            }
        }
        brushed
    }
}

/// The histogram section of the side panel (when the heatmap is shown).
pub fn histogram_section(ui: &mut egui::Ui, app: &mut UvlabApp) {
    let (Some(scale), Some(brushing)) = (app.legend, app.brushing.as_ref()) else {
        return;
    };
    let hovered_bin = app
        .hovered_value(scale.measure)
        .and_then(|v| brushing.histogram.bin_of(v));
    let response = plot(ui, &scale, brushing, hovered_bin);
    let inner = brushing.histogram.inner_bins();
    brush_by_pointer(app, &response, inner);
    ui.small(
        "Bars: share of the area per bin (cyan below the bar, magenta above). Blue: cumulative \
         share. Lines: mean, median (grey), 95th percentile (dark grey).",
    );
    brush_summary(ui, app, &scale);
}

/// One bar per bin in its colour on the bar (the ends in the out-of-range colours), heights
/// in percent of the area; the bin under the pointer outlined.
fn bars(scale: &HeatScale, histogram: &Histogram, hovered_bin: Option<usize>) -> Vec<Bar> {
    let inner = histogram.inner_bins();
    let total = histogram.total().max(1e-300);
    (0..inner + 2)
        .map(|bin| {
            let [r, g, b] = match bin {
                0 => colormap::under_range(),
                b if b == inner + 1 => colormap::over_range(),
                b => scale.color_at((b as f32 - 0.5) / inner as f32),
            };
            let bar = Bar::new(bin as f64, 100.0 * histogram.area[bin] / total)
                .width(1.0)
                .fill(egui::Color32::from(egui::Rgba::from_rgb(r, g, b)));
            if hovered_bin == Some(bin) {
                bar.stroke(egui::Stroke::new(2.0, egui::Color32::WHITE))
            } else {
                bar
            }
        })
        .collect()
}

/// The cumulative share after each bin, drawn to the height of the tallest bar.
fn cumulative_curve(histogram: &Histogram, tallest: f64) -> PlotPoints<'static> {
    std::iter::once([-0.5, 0.0])
        .chain(
            histogram
                .cumulative()
                .iter()
                .enumerate()
                .map(|(b, c)| [b as f64 + 0.5, c * tallest]),
        )
        .collect()
}

/// Draws the histogram; the response's `inner` is the pointer's x (in bins) over it.
fn plot(
    ui: &mut egui::Ui,
    scale: &HeatScale,
    brushing: &Brushing,
    hovered_bin: Option<usize>,
) -> egui_plot::PlotResponse<Option<f64>> {
    let histogram = &brushing.histogram;
    let inner = histogram.inner_bins();
    let bars = bars(scale, histogram, hovered_bin);
    let tallest = bars.iter().map(|b| b.value).fold(1e-9, f64::max);
    let cumulative = cumulative_curve(histogram, tallest);
    // x is in bins: inner bin b covers b − ½ to b + ½, so a value at bar position t is at
    // ½ + t · inner.
    let scale = *scale;
    let x_of = move |value: f64| {
        let t = scale.unclamped_position(value);
        if t > 1.0 {
            inner as f64 + 1.0
        } else {
            0.5 + t.max(-0.5 / inner as f64) * inner as f64
        }
    };
    let ticks = scale.ticks();
    let value_of = move |x: f64| scale.value_at(((x - 0.5) / inner as f64).clamp(0.0, 1.0));
    let brush = brushing.brush;
    let marks = [
        ("mean", scale.summary.mean, egui::Color32::WHITE),
        ("median", scale.summary.median, egui::Color32::LIGHT_GRAY),
        ("95th pct", scale.summary.p95, egui::Color32::GRAY),
    ];
    Plot::new("histogram")
        .height(150.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .show_x(false)
        .show_y(false)
        .include_x(-0.5)
        .include_x(inner as f64 + 1.5)
        .include_y(0.0)
        // The legend's ticks, all labelled (a large step keeps egui_plot from fading them).
        .x_grid_spacer(move |_| {
            let mark = |value| GridMark {
                value: x_of(value),
                step_size: inner as f64,
            };
            ticks.iter().copied().map(mark).collect()
        })
        .x_axis_formatter(move |mark, _| {
            let inside = (0.5..=inner as f64 + 0.5).contains(&mark.value);
            if inside {
                format_value(value_of(mark.value))
            } else {
                String::new()
            }
        })
        .y_axis_formatter(|mark, _| format!("{:.0}%", mark.value))
        .show(ui, |plot| {
            if let Some((first, last)) = brush {
                let span = Span::new("", first as f64 - 0.5..=last as f64 + 0.5);
                plot.span(span.fill(egui::Color32::from_white_alpha(40)));
            }
            plot.bar_chart(BarChart::new("share of the area", bars));
            let curve = Line::new("cumulative", cumulative);
            plot.line(curve.color(egui::Color32::from_rgb(120, 200, 255)));
            for (name, value, color) in marks {
                if value.is_finite() {
                    plot.vline(VLine::new(name, x_of(value)).color(color).width(1.5));
                }
            }
            plot.pointer_coordinate().map(|p| p.x)
        })
}

/// A drag across the plot brushes the bins it spans, a click one bin, a double click none.
fn brush_by_pointer(
    app: &mut UvlabApp,
    response: &egui_plot::PlotResponse<Option<f64>>,
    inner: usize,
) {
    let plot = &response.response;
    let brush = app.brushing.as_ref().and_then(|b| b.brush);
    if plot.double_clicked() {
        app.send(Command::Brush(None));
        return;
    }
    let Some(x) = response.inner else { return };
    let bin = (x.round().max(0.0) as usize).min(inner + 1);
    if (plot.drag_started() || plot.clicked())
        && let Some(b) = app.brushing.as_mut()
    {
        b.anchor = Some(bin);
    }
    let anchor = app.brushing.as_ref().and_then(|b| b.anchor);
    if let (Some(anchor), true) = (anchor, plot.dragged() || plot.clicked()) {
        let range = (anchor.min(bin), anchor.max(bin));
        if brush != Some(range) {
            app.send(Command::Brush(Some(range)));
        }
    }
}

/// What the brush holds, in words, and the button that clears it.
fn brush_summary(ui: &mut egui::Ui, app: &mut UvlabApp, scale: &HeatScale) {
    let Some(brushing) = &app.brushing else {
        return;
    };
    let Some((first, last)) = brushing.brush else {
        ui.small("Drag across the histogram to light up the triangles in a range of bins.");
        return;
    };
    let histogram = &brushing.histogram;
    let inner = histogram.inner_bins();
    let end = |bin: usize, low_end: bool| match bin {
        0 => format!("below {}", format_value(scale.low)),
        b if b == inner + 1 => format!("above {}", format_value(scale.high)),
        b => {
            let (a, z) = histogram.bin_range(b);
            format_value(if low_end { a } else { z })
        }
    };
    let share: f64 = histogram.area[first..=last].iter().sum::<f64>() / histogram.total();
    let faces = histogram.faces_in(&brushing.values, first, last).len();
    let mut clear = false;
    ui.horizontal_wrapped(|ui| {
        ui.label(format!(
            "Brushed {} to {}: {faces} triangles, {:.1}% of the area.",
            end(first, true),
            end(last, false),
            100.0 * share
        ));
        clear = ui.button("Clear").clicked();
    });
    if clear {
        app.send(Command::Brush(None));
    }
}

impl UvlabApp {
    /// Brushes the bins `range` (`None`: no brush) and marks their faces in both views.
    pub(super) fn set_brush(&mut self, range: Option<(usize, usize)>) {
        let Some(brushing) = &mut self.brushing else {
            return;
        };
        brushing.brush = range;
        if range.is_none() {
            brushing.anchor = None;
        }
        self.upload_brush();
    }

    /// Puts the brushed faces' bits on the GPU: the views dim the others over the finished
    /// mesh (`render::marks`), without drawing it again.
    pub(super) fn upload_brush(&mut self) {
        let Some(gpu) = &mut self.gpu else { return };
        let brushed = self.brushing.as_ref().map(|b| b.brushed_faces());
        let state = &gpu.render_state;
        match (&mut gpu.brushed, brushed) {
            (Some(bits), Some(on)) => bits.update(&state.device, &state.queue, &on),
            (bits, on) => *bits = on.map(|on| FaceBits::new(&state.device, &on)),
        }
        gpu.marks_generation += 1;
    }

    /// Whether the views show a brush: one is on, and the heatmap shows.
    pub(super) fn brush_shown(&self) -> bool {
        self.brushing.as_ref().is_some_and(|b| b.brush.is_some())
            && self.look.shading == crate::render::Shading::Heatmap
    }
}
