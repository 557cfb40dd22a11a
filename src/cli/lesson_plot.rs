//! A small scatter plot with egui shapes, for pictures written headless: the cuts lesson's
//! mean symmetric Dirichlet against seam length, each figure a point joined in order.

use egui::{Align2, Color32, FontId, Painter, Rect, Stroke, pos2, vec2};

use crate::render::heat_scale::format_value;

/// Paints `points` (x: seam length, y: mean symmetric Dirichlet) on a `width` × `height`
/// canvas, axes from 0 (x) and 1 (y, the ideal) to a little past the largest value.
pub fn paint(painter: &Painter, width: f32, height: f32, points: &[(f64, f64)]) {
    let canvas = Rect::from_min_size(pos2(0.0, 0.0), vec2(width, height));
    painter.rect_filled(canvas, 0.0, Color32::from_rgb(28, 28, 31));
    let ink = Color32::from_gray(225);
    let font = FontId::proportional(14.0);
    let frame = Rect::from_min_max(pos2(80.0, 50.0), pos2(width - 30.0, height - 60.0));
    let finite: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    let x_max = finite.iter().map(|p| p.0).fold(1e-9, f64::max) * 1.1;
    let y_max = finite.iter().map(|p| p.1).fold(1.0 + 1e-9, f64::max);
    let y_max = 1.0 + (y_max - 1.0) * 1.1;
    let at = |(x, y): (f64, f64)| {
        pos2(
            frame.left() + frame.width() * (x / x_max) as f32,
            frame.bottom() - frame.height() * ((y - 1.0) / (y_max - 1.0)) as f32,
        )
    };
    painter.text(
        pos2(frame.left(), 16.0),
        Align2::LEFT_TOP,
        "More cuts, less distortion: mean symmetric Dirichlet against seam length",
        FontId::proportional(17.0),
        ink,
    );
    let axis = Stroke::new(1.5, ink);
    painter.line_segment([frame.left_bottom(), frame.right_bottom()], axis);
    painter.line_segment([frame.left_bottom(), frame.left_top()], axis);
    for k in 0..=4 {
        let t = k as f64 / 4.0;
        let x = at((t * x_max, 1.0)).x;
        let y = at((0.0, 1.0 + t * (y_max - 1.0))).y;
        painter.text(
            pos2(x, frame.bottom() + 6.0),
            Align2::CENTER_TOP,
            format_value(t * x_max),
            font.clone(),
            ink,
        );
        painter.text(
            pos2(frame.left() - 8.0, y),
            Align2::RIGHT_CENTER,
            format_value(1.0 + t * (y_max - 1.0)),
            font.clone(),
            ink,
        );
    }
    painter.text(
        pos2(frame.center().x, height - 24.0),
        Align2::CENTER_CENTER,
        "seam length (3D units)",
        font.clone(),
        ink,
    );
    let line = Stroke::new(2.0, Color32::from_rgb(120, 200, 255));
    for pair in finite.windows(2) {
        painter.line_segment([at(pair[0]), at(pair[1])], line);
    }
    for (k, &p) in finite.iter().enumerate() {
        painter.circle_filled(at(p), 5.0, Color32::from_rgb(255, 200, 80));
        painter.text(
            at(p) + vec2(8.0, -8.0),
            Align2::LEFT_BOTTOM,
            format!("{}", k + 1),
            font.clone(),
            ink,
        );
    }
}
