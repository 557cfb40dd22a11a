//! What the app can be asked from outside a frame (tests, the panels): queued commands, the
//! newest solve, the mapping between the UV panel's points and UVs, the style of the views.

use super::{Command, UvlabApp, tools, viewport};
use crate::render::Style;

impl UvlabApp {
    /// Queues a command, applied after the current frame (as a menu or key would).
    pub fn send(&mut self, command: Command) {
        self.pending.push(command);
    }

    /// Waits for the solver's newest reply and takes it in (tests, and nothing else: the UI
    /// itself never waits).
    pub fn wait_for_solve(&mut self) {
        if let Some(reply) = self.worker.wait() {
            self.take_reply(reply);
        }
    }

    /// What is under the pointer (as the tools see it).
    pub fn hovered(&self) -> tools::Hover {
        self.hover
    }

    /// The value of `measure` on the triangle under the pointer (NaN for a degenerate one).
    pub fn hovered_value(&self, measure: crate::distortion::Measure) -> Option<f64> {
        let face = self.hover.face? as usize;
        let map = self.outcome.as_ref()?.maps.get(face)?;
        Some(if map.degenerate {
            f64::NAN
        } else {
            measure.evaluate(map, Default::default())
        })
    }

    /// The point of the UV panel (in points) that shows `uv`.
    pub fn uv_to_screen(&self, uv: glam::DVec2) -> Option<egui::Pos2> {
        let (_, rect, size) = self.view_rects?;
        let [w, h] = size.map(|v| v as f32);
        let per_pixel = 2.0 * self.uv_camera.half_height / h.max(1.0);
        let d = (uv.as_vec2() - self.uv_camera.center) / per_pixel;
        let texel = egui::vec2(0.5 * w + d.x, 0.5 * h - d.y);
        Some(viewport::from_texel(texel, rect, size))
    }

    /// The UV shown at `point` (in points) of the UV panel.
    pub fn screen_to_uv(&self, point: egui::Pos2) -> Option<glam::DVec2> {
        let (_, rect, size) = self.view_rects?;
        let texel = viewport::to_texel(point, rect, size);
        let [w, h] = size.map(|v| v as f32);
        Some(self.uv_camera.uv_at(texel.x, texel.y, w, h).as_dvec2())
    }

    pub fn is_solving(&self) -> bool {
        self.worker.busy
    }

    pub(super) fn style(&self) -> Style {
        Style {
            shading: self.look.shading,
            overlays: self.look.overlays,
            pattern_scale: self.look.pattern_scale,
            pattern_colors: self.look.pattern_colors,
            ..Default::default()
        }
    }

    pub(super) fn is_dirty(&self) -> bool {
        self.saved_settings.as_ref() != Some(&self.settings)
    }
}

impl super::Look {
    /// The heatmap's colour range: the fixed one the user set, or automatic.
    pub(super) fn heat_range(&self) -> crate::render::heat_scale::HeatRange {
        use crate::render::heat_scale::HeatRange;
        match self.fixed_range {
            Some((low, high)) => HeatRange::Fixed { low, high },
            None => HeatRange::Auto,
        }
    }
}
