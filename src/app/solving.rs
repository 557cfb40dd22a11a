//! From edit state to pixels: requests to the solver thread when the settings change, the
//! replies taken in, and the vertices rebuilt (or only a dragged chart's UVs rewritten).

use std::time::Instant;

use super::UvlabApp;
use super::worker;
use crate::render::scene::{self, FaceMarks, HeatRange};

impl UvlabApp {
    pub(super) fn request_solve_if_changed(&mut self) {
        if self.requested.as_ref() == Some(&self.settings) {
            return;
        }
        self.requested = Some(self.settings.clone());
        self.requested_at = Instant::now();
        self.worker.request(
            self.document.mesh.clone(),
            self.document.topology.clone(),
            self.settings.clone(),
        );
    }

    pub(super) fn take_reply(&mut self, reply: worker::Reply) {
        match reply.result {
            Ok(outcome) => {
                let time = if self.show_timings {
                    format!(" in {:.0} ms", outcome.timings.total)
                } else {
                    String::new()
                };
                self.status = format!(
                    "{}: {} charts{time}",
                    self.settings.method.label(),
                    outcome.layout.chart_count,
                );
                self.outcome = Some(outcome);
                self.solve_error = None;
            }
            Err(error) => {
                self.status = "The unwrap failed; the previous layout is still shown.".into();
                self.solve_error = Some(error);
            }
        }
        self.scene_stale = true;
        self.last_latency_ms = Some(self.requested_at.elapsed().as_secs_f64() * 1e3);
    }

    /// Rebuilds the vertices from the outcome and the look.
    pub(super) fn rebuild_scene(&mut self) {
        let Some(gpu) = &mut self.gpu else { return };
        let mesh = &self.document.mesh;
        let Some(outcome) = &self.outcome else {
            // No layout yet (or the unwrap failed): the surface alone, every UV at the origin,
            // so that a newly opened mesh never shows the previous one's layout.
            let origin = vec![glam::DVec2::ZERO; mesh.vertex_count()];
            let layout = crate::mesh::UvLayout::single_chart(mesh, &origin);
            let vertices = scene::build_vertices(
                mesh,
                &self.document.topology,
                &layout,
                &[],
                &FaceMarks::default(),
            );
            let state = &gpu.render_state;
            gpu.mesh.update(&state.device, &state.queue, &vertices);
            self.vertices = vertices;
            self.legend = None;
            self.scene_generation += 1;
            self.scene_stale = false;
            return;
        };
        let range = match self.look.fixed_range {
            Some((low, high)) => HeatRange::Fixed { low, high },
            None => HeatRange::Auto,
        };
        let (colors, legend) = scene::face_colors(
            &outcome.maps,
            &outcome.layout,
            self.look.shading,
            self.look.measure,
            range,
        );
        self.legend = legend;
        let marks = FaceMarks::new(mesh.face_count(), &outcome.maps, &outcome.overlapping_pairs);
        let vertices = scene::build_vertices(
            mesh,
            &self.document.topology,
            &outcome.layout,
            &colors,
            &marks,
        );
        let state = &gpu.render_state;
        gpu.mesh.update(&state.device, &state.queue, &vertices);
        self.vertices = vertices;
        self.scene_generation += 1;
        self.scene_stale = false;
    }

    /// Rewrites the UVs of `faces` in the vertices on the GPU from the outcome's layout (a
    /// dragged chart), without rebuilding the rest.
    pub(super) fn refresh_face_uvs(&mut self, faces: &[u32]) {
        let (Some(gpu), Some(outcome)) = (&mut self.gpu, &self.outcome) else {
            return;
        };
        if self.vertices.len() != outcome.layout.corner_uvs.len() {
            self.scene_stale = true;
            return;
        }
        for &f in faces {
            for corner in crate::mesh::FaceId(f).corners() {
                self.vertices[corner.index()].uv = outcome.layout.uv(corner).as_vec2().to_array();
            }
        }
        let state = &gpu.render_state;
        gpu.mesh.update(&state.device, &state.queue, &self.vertices);
        self.scene_generation += 1;
    }
}
