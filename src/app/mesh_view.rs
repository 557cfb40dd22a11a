//! An orbitable, flat-shaded preview of a mesh drawn with egui's painter (back-to-front sorted
//! triangles). Interim: the editor issue replaces it with the offscreen wgpu viewport.

use glam::{DMat4, DVec3, Vec2};

use crate::mesh::TriMesh;

pub struct MeshView {
    target: DVec3,
    distance: f64,
    yaw: f64,
    pitch: f64,
}

impl MeshView {
    /// A camera that shows the whole mesh, looking slightly down on it.
    pub fn framing(mesh: &TriMesh) -> Self {
        let (lo, hi) = mesh.bounding_box().unwrap_or((DVec3::ZERO, DVec3::ONE));
        Self {
            target: (lo + hi) * 0.5,
            distance: (hi - lo).length().max(1e-9) * 1.4,
            yaw: 0.6,
            pitch: 0.35,
        }
    }

    pub fn show(&mut self, ui: &mut egui::Ui, mesh: &TriMesh) {
        let (response, painter) =
            ui.allocate_painter(ui.available_size(), egui::Sense::click_and_drag());
        if response.dragged() {
            let delta = response.drag_delta();
            self.yaw -= delta.x as f64 * 0.01;
            self.pitch = (self.pitch + delta.y as f64 * 0.01).clamp(-1.5, 1.5);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y) as f64;
            self.distance *= (-scroll * 0.002).exp();
        }
        let rect = response.rect;
        painter.rect_filled(rect, 0.0, egui::Color32::from_gray(38));

        let eye = self.target
            + self.distance
                * DVec3::new(
                    self.pitch.cos() * self.yaw.sin(),
                    self.pitch.sin(),
                    self.pitch.cos() * self.yaw.cos(),
                );
        let view = DMat4::look_at_rh(eye, self.target, DVec3::Y);
        let aspect = (rect.width() / rect.height().max(1.0)) as f64;
        let projection =
            DMat4::perspective_rh(0.8, aspect, self.distance * 0.01, self.distance * 10.0);
        let clip_from_world = projection * view;
        let light = (eye - self.target).normalize() + DVec3::new(0.3, 0.6, 0.0);
        let light = light.normalize();

        // Front faces only, far to near.
        let mut visible: Vec<(f64, usize)> = Vec::with_capacity(mesh.face_count());
        for face in 0..mesh.face_count() {
            let [p0, p1, p2] = mesh.triangle_positions(face);
            let normal = (p1 - p0).cross(p2 - p0);
            if normal.dot(eye - p0) <= 0.0 {
                continue;
            }
            let centre = (p0 + p1 + p2) / 3.0;
            visible.push(((centre - eye).length_squared(), face));
        }
        visible.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));

        let to_screen = |p: DVec3| -> Option<egui::Pos2> {
            let clip = clip_from_world * p.extend(1.0);
            if clip.w <= 0.0 {
                return None;
            }
            let ndc = Vec2::new((clip.x / clip.w) as f32, (clip.y / clip.w) as f32);
            Some(egui::pos2(
                rect.center().x + ndc.x * rect.width() * 0.5,
                rect.center().y - ndc.y * rect.height() * 0.5,
            ))
        };
        let mut shape = egui::Mesh::default();
        for &(_, face) in &visible {
            let corners = mesh.triangle_positions(face);
            let Some(points) = corners
                .iter()
                .map(|&p| to_screen(p))
                .collect::<Option<Vec<_>>>()
            else {
                continue;
            };
            let normal = mesh.triangle_area_vector(face).normalize_or_zero();
            let shade = 0.25 + 0.75 * normal.dot(light).max(0.0);
            let colour = egui::Color32::from_rgb(
                (225.0 * shade) as u8,
                (200.0 * shade) as u8,
                (170.0 * shade) as u8,
            );
            let base = shape.vertices.len() as u32;
            for p in points {
                shape.colored_vertex(p, colour);
            }
            shape.add_triangle(base, base + 1, base + 2);
        }
        painter.add(egui::Shape::mesh(shape));
    }
}
