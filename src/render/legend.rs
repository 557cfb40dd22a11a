//! The heatmap's legend, painted with egui shapes: the app draws it in its side panel and
//! `uvlab render` into the PNG it writes (through egui's wgpu renderer, see
//! [`super::headless`]), so both show the same legend.
//!
//! It says what a reader needs not to be misled: the measure and whether the bar is linear or
//! logarithmic; ticks at round values with readable labels; the over-range colour (and the
//! under-range colour of the diverging scale) as swatches beside the bar, with the share of the
//! area beyond each end and the true max; mean, median, 95th percentile and max; and, when
//! given, the value under the pointer, marked on the bar.

use egui::{Align2, Color32, FontId, Painter, Pos2, Rect, Stroke, pos2, vec2};

use super::colormap;
use super::heat_scale::{HeatScale, ScaleKind, format_value};

/// The legend's height in points on one line per paragraph (an exported image's panel).
const HEIGHT: f32 = 88.0;
/// Tick labels and the statistics line, in points (readable: at least 11 px at 1 point per
/// pixel).
const LABEL_SIZE: f32 = 12.0;
const TITLE_SIZE: f32 = 13.0;
const BAR_HEIGHT: f32 = 16.0;
const SWATCH_WIDTH: f32 = 18.0;

/// A linear colour as egui's (sRGB) colour.
fn color32([r, g, b]: [f32; 3]) -> Color32 {
    Color32::from(egui::Rgba::from_rgb(r, g, b))
}

/// The title line: the measure and how the bar maps values.
pub fn title(scale: &HeatScale) -> String {
    let kind = match scale.kind {
        ScaleKind::Linear => "linear scale",
        ScaleKind::Log => "log scale",
        ScaleKind::DivergingLog => "log scale, centred on 1",
    };
    format!("{} ({kind})", scale.measure.name())
}

/// The statistics line.
pub fn statistics_line(scale: &HeatScale) -> String {
    let s = &scale.summary;
    format!(
        "mean {}   median {}   95th pct {}   max {}",
        format_value(s.mean),
        format_value(s.median),
        format_value(s.p95),
        format_value(s.max),
    )
}

/// Paints `text` from `top` across `rect`'s width, wrapped; returns the height it took.
fn paragraph(painter: &Painter, rect: Rect, top: f32, text: String, color: Color32) -> f32 {
    let galley = painter.layout(text, FontId::proportional(LABEL_SIZE), color, rect.width());
    let height = galley.size().y;
    painter.galley(pos2(rect.left(), top), galley, color);
    height
}

/// What lies beyond the bar's ends, in words (empty when nothing does).
pub fn clipping_line(scale: &HeatScale) -> String {
    let percent = |share: f64| {
        if share < 0.001 {
            format!("{:.2}%", 100.0 * share)
        } else {
            format!("{:.1}%", 100.0 * share)
        }
    };
    let mut parts = Vec::new();
    if scale.below > 0.0 {
        // Only the diverging scale has an under-range colour; a sequential one starts at the
        // measure's ideal, and what lies below takes the bottom colour.
        let shown_as = if scale.kind == ScaleKind::DivergingLog {
            "cyan".to_string()
        } else {
            format!("drawn as {}", format_value(scale.low))
        };
        parts.push(format!(
            "{} of the area below {} ({shown_as})",
            percent(scale.below),
            format_value(scale.low)
        ));
    }
    if scale.above > 0.0 {
        parts.push(format!(
            "{} above {} (magenta, max {})",
            percent(scale.above),
            format_value(scale.high),
            format_value(scale.summary.max)
        ));
    }
    if parts.is_empty() {
        "nothing clipped: every value is on the bar".into()
    } else {
        format!("clipped: {}", parts.join(", "))
    }
}

/// What the legend says of the pointer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pointer {
    /// An exported image: no pointer, no line for it.
    Absent,
    /// Not over a triangle.
    Away,
    /// Over a triangle with this value (NaN: degenerate).
    Over(f64),
}

/// Paints the legend of `scale` from the top of `rect`, across its width, in `text` colour;
/// returns the height it took (the lines wrap in a narrow rect).
pub fn paint(
    painter: &Painter,
    rect: Rect,
    scale: &HeatScale,
    pointer: Pointer,
    text: Color32,
) -> f32 {
    let mut y = rect.top();
    painter.text(
        pos2(rect.left(), y),
        Align2::LEFT_TOP,
        title(scale),
        FontId::proportional(TITLE_SIZE),
        text,
    );
    y += TITLE_SIZE + 6.0;

    // The bar between its swatches: under-range on the left (diverging only), over on the right.
    let diverging = scale.kind == ScaleKind::DivergingLog;
    let swatch_room = SWATCH_WIDTH + 4.0;
    let bar_left = rect.left() + if diverging { swatch_room } else { 0.0 };
    let bar = Rect::from_min_max(
        pos2(bar_left, y),
        pos2(rect.right() - swatch_room, y + BAR_HEIGHT),
    );
    paint_bar(painter, bar, scale);
    let over = Rect::from_min_size(pos2(bar.right() + 4.0, y), vec2(SWATCH_WIDTH, BAR_HEIGHT));
    painter.rect_filled(over, 2.0, color32(colormap::over_range()));
    if diverging {
        let under = Rect::from_min_size(pos2(rect.left(), y), vec2(SWATCH_WIDTH, BAR_HEIGHT));
        painter.rect_filled(under, 2.0, color32(colormap::under_range()));
    }
    if let Pointer::Over(value) = pointer {
        paint_pointer_mark(painter, bar, over, scale, value, text);
    }
    y += BAR_HEIGHT;
    paint_ticks(painter, bar, scale, y, text);
    y += 3.0 + LABEL_SIZE + 6.0;

    y += paragraph(painter, rect, y, statistics_line(scale), text) + 3.0;
    y += paragraph(painter, rect, y, clipping_line(scale), text) + 3.0;
    let line = match pointer {
        Pointer::Absent => return y - 3.0 - rect.top(),
        Pointer::Over(value) if value.is_nan() => "under the pointer: a degenerate triangle".into(),
        Pointer::Over(value) => format!("under the pointer: {}", format_value(value)),
        Pointer::Away => "under the pointer: (point at a triangle to read its value)".to_string(),
    };
    y += paragraph(painter, rect, y, line, text);
    y - rect.top()
}

/// The colour bar itself, in thin strips.
fn paint_bar(painter: &Painter, bar: Rect, scale: &HeatScale) {
    let steps = 96;
    for i in 0..steps {
        let t = (i as f32 + 0.5) / steps as f32;
        let x0 = bar.left() + bar.width() * i as f32 / steps as f32;
        let x1 = bar.left() + bar.width() * (i + 1) as f32 / steps as f32;
        painter.rect_filled(
            Rect::from_min_max(pos2(x0, bar.top()), pos2(x1 + 0.5, bar.bottom())),
            0.0,
            color32(scale.color_at(t)),
        );
    }
}

/// Tick marks under the bar and their labels, skipping a label that would overlap the last.
fn paint_ticks(painter: &Painter, bar: Rect, scale: &HeatScale, y: f32, text: Color32) {
    let font = FontId::proportional(LABEL_SIZE);
    let mut last_right = f32::NEG_INFINITY;
    let ticks = scale.ticks();
    for (k, &value) in ticks.iter().enumerate() {
        let x = bar.left() + bar.width() * scale.position(value);
        painter.line_segment([pos2(x, y), pos2(x, y + 3.0)], Stroke::new(1.0, text));
        let galley = painter.layout_no_wrap(format_value(value), font.clone(), text);
        let width = galley.size().x;
        // The ends' labels stay inside the bar's span; the others centre on their tick.
        let left = if k == 0 {
            x
        } else if k + 1 == ticks.len() {
            x - width
        } else {
            x - 0.5 * width
        };
        if left < last_right + 6.0 {
            continue;
        }
        last_right = left + width;
        painter.galley(pos2(left, y + 3.0), galley, text);
    }
}

/// A small triangle above the bar at `value` (on the over-range swatch when beyond the top).
fn paint_pointer_mark(
    painter: &Painter,
    bar: Rect,
    over: Rect,
    scale: &HeatScale,
    value: f64,
    text: Color32,
) {
    let t = scale.unclamped_position(value);
    if t.is_nan() {
        return;
    }
    let x = if t > 1.0 {
        over.center().x
    } else {
        bar.left() + bar.width() * t.max(0.0) as f32
    };
    let tip = Pos2::new(x, bar.top() + 5.0);
    let points = vec![
        tip,
        pos2(x - 5.0, bar.top() - 3.0),
        pos2(x + 5.0, bar.top() - 3.0),
    ];
    painter.add(egui::Shape::convex_polygon(
        points,
        text,
        Stroke::new(1.0, Color32::BLACK),
    ));
}

/// The legend on a panel of its own in the bottom-left corner of `canvas` (an exported
/// image), light text on dark; nothing when the canvas is too small to hold it readably.
pub fn paint_panel(painter: &Painter, canvas: Rect, scale: &HeatScale) {
    let margin = 10.0;
    let padding = 8.0;
    let width = (canvas.width() - 2.0 * margin).min(380.0);
    let height = HEIGHT + 2.0 * padding;
    if width < 240.0 || canvas.height() < height + 2.0 * margin {
        return;
    }
    let panel = Rect::from_min_size(
        pos2(canvas.left() + margin, canvas.bottom() - margin - height),
        vec2(width, height),
    );
    painter.rect_filled(panel, 6.0, Color32::from_black_alpha(200));
    let text = Color32::from_gray(230);
    paint(painter, panel.shrink(padding), scale, Pointer::Absent, text);
}
