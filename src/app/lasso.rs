//! Lasso selection in the UV panel (Ctrl+right-drag, as Blender's): the faces, islands or
//! edges (by the select mode) inside the loop the pointer draws are added to the selection.

use glam::DVec2;

use super::UvlabApp;

/// Points closer than this (in points) to the last one are not added to the lasso.
const LASSO_STEP: f32 = 3.0;

impl UvlabApp {
    /// Ctrl+right-drag draws a lasso; returns whether the pointer is the lasso's.
    pub(super) fn lasso_tool(&mut self, response: &egui::Response) -> bool {
        let ctrl = response.ctx.input(|i| i.modifiers.command);
        if response.drag_started_by(egui::PointerButton::Secondary) && ctrl {
            let start = response.ctx.input(|i| i.pointer.press_origin());
            self.islands.lasso = Some(start.into_iter().collect());
        }
        let Some(points) = &mut self.islands.lasso else {
            return false;
        };
        if let Some(p) = response.ctx.input(|i| i.pointer.latest_pos())
            && points.last().is_none_or(|q| q.distance(p) >= LASSO_STEP)
        {
            points.push(p);
        }
        if response.drag_stopped() || !response.dragged() {
            let points = self.islands.lasso.take().unwrap_or_default();
            let polygon: Vec<DVec2> = points
                .iter()
                .filter_map(|&p| self.screen_to_uv(p))
                .collect();
            if polygon.len() >= 3 {
                self.select_within(&|p| inside_polygon(&polygon, p));
            }
        }
        true
    }

    /// The lasso being drawn, over the views.
    pub(super) fn draw_lasso(&self, ui: &egui::Ui) {
        if let Some(points) = &self.islands.lasso {
            let stroke = egui::Stroke::new(1.5, egui::Color32::from_rgb(255, 140, 20));
            let mut closed = points.clone();
            closed.extend(points.first());
            ui.painter().add(egui::Shape::line(closed, stroke));
        }
    }
}

/// Whether `p` lies inside `polygon` (even-odd rule: a ray to the right crosses its sides an
/// odd number of times).
pub fn inside_polygon(polygon: &[DVec2], p: DVec2) -> bool {
    let mut inside = false;
    for (k, &a) in polygon.iter().enumerate() {
        let b = polygon[(k + 1) % polygon.len()];
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_inside_an_l_shape_and_outside_its_notch() {
        let l = [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ]
        .map(|(x, y)| DVec2::new(x, y));
        assert!(inside_polygon(&l, DVec2::new(0.5, 1.5)));
        assert!(inside_polygon(&l, DVec2::new(1.5, 0.5)));
        assert!(!inside_polygon(&l, DVec2::new(1.5, 1.5)), "the notch");
        assert!(!inside_polygon(&l, DVec2::new(-0.5, 0.5)));
    }
}
