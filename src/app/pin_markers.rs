//! Pins drawn over both views: user pins filled, automatic ones hollow, the hovered vertex
//! ringed; hidden in 3D where the surface covers them.

use super::{UvlabApp, tools, viewport};

impl UvlabApp {
    /// Pins over both views: user pins filled, automatic ones hollow; hidden in 3D where the
    /// surface covers them.
    pub(super) fn draw_pins(
        &self,
        ui: &egui::Ui,
        surface: &viewport::ViewInput,
        uv: &viewport::ViewInput,
    ) {
        let markers = self.pin_markers();
        let hovered_vertex = match self.tool {
            tools::Tool::Pins => self.hover.vertex,
            _ => None,
        };
        if markers.is_empty() && hovered_vertex.is_none() {
            return;
        }
        let fill = egui::Color32::from_rgb(230, 40, 60);
        let ring = egui::Stroke::new(1.5, egui::Color32::WHITE);
        // 3D: project, and test visibility with a ray back to the eye.
        let rect = surface.response.rect;
        let [w, h] = surface.size_pixels.map(|v| v as f32);
        let view_proj = self.camera.view_proj(w / h.max(1.0));
        let eye = self.camera.eye().as_dvec3();
        let painter = ui.painter().with_clip_rect(rect);
        let project = |vertex: crate::mesh::VertexId| -> Option<egui::Pos2> {
            let p = self.document.mesh.positions[vertex.index()];
            let clip = view_proj * p.as_vec3().extend(1.0);
            if clip.w <= 0.0 {
                return None;
            }
            let ndc = clip.truncate() / clip.w;
            let visible = self.picking.as_ref().is_none_or(|picking| {
                let direction = p - eye;
                let distance = direction.length();
                picking
                    .surface
                    .ray_hit(eye, direction / distance)
                    .is_none_or(|hit| hit.t > distance * (1.0 - 1e-4))
            });
            visible.then(|| {
                let texel = egui::vec2((ndc.x + 1.0) * 0.5 * w, (1.0 - ndc.y) * 0.5 * h);
                viewport::from_texel(texel, rect, surface.size_pixels)
            })
        };
        for &(vertex, _, automatic) in &markers {
            if let Some(at) = project(vertex) {
                if automatic {
                    painter.circle_stroke(at, 4.5, egui::Stroke::new(2.0, fill));
                } else {
                    painter.circle(at, 4.5, fill, ring);
                }
            }
        }
        if let Some(at) = hovered_vertex.and_then(project) {
            painter.circle_stroke(at, 6.0, egui::Stroke::new(1.5, egui::Color32::YELLOW));
        }
        // UV.
        let painter = ui.painter().with_clip_rect(uv.response.rect);
        let to_screen = |p: glam::DVec2| self.uv_to_screen(p).unwrap_or_default();
        for &(_, at, automatic) in &markers {
            let at = to_screen(at);
            if automatic {
                painter.circle_stroke(at, 4.5, egui::Stroke::new(2.0, fill));
            } else {
                painter.circle(at, 4.5, fill, ring);
            }
        }
        if let Some(uv) = hovered_vertex.and_then(|v| self.current_uv(v)) {
            painter.circle_stroke(
                to_screen(uv),
                6.0,
                egui::Stroke::new(1.5, egui::Color32::YELLOW),
            );
        }
    }
}
