//! From edit state to pixels: requests to the solver thread when the settings change, the
//! replies taken in, and the vertices rebuilt (or only a dragged chart's UVs rewritten).

use std::time::Instant;

use glam::DVec2;

use super::UvlabApp;
use super::histogram_panel::Brushing;
use super::worker;
use crate::mesh::{FaceId, TriMesh};
use crate::render::scene::{self, FaceMarks};
use crate::render::{GpuMesh, coarse};

impl UvlabApp {
    pub(super) fn request_solve_if_changed(&mut self) {
        if self.requested.as_ref() == Some(&self.settings) || self.held_back() {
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

    /// Abandons the running solve: the layout from before it (and before its previews) stays,
    /// and so do the settings, so a setting changed next solves again.
    pub(super) fn cancel_solve(&mut self) {
        if !self.worker.busy {
            return;
        }
        self.worker.cancel();
        self.iterating = None;
        if let (Some(outcome), Some(layout)) =
            (&mut self.outcome, self.layout_before_preview.take())
        {
            outcome.layout = layout;
        }
        self.status = "Cancelled; the previous layout is still shown.".into();
    }

    pub(super) fn take_reply(&mut self, reply: worker::Reply) {
        self.iterating = None;
        // A new layout replaces the one a transform in progress was showing.
        self.islands.transform = None;
        let before_preview = self.layout_before_preview.take();
        // A recalled result comes without its iterates (they are not cached): the history is
        // always the shown result's own, or empty.
        self.show_iterate(None, false);
        self.history = reply.history;
        if let Some(lesson) = &mut self.lesson {
            lesson.projection_shown = None;
        }
        match reply.result {
            Ok(outcome) => {
                let time = if self.show_timings {
                    format!(" in {:.0} ms", outcome.timings.total)
                } else {
                    String::new()
                };
                let cached = if reply.cached { " (recalled)" } else { "" };
                self.status = format!(
                    "{}: {} charts{time}{cached}",
                    self.settings.method.label(),
                    outcome.layout.chart_count,
                );
                self.outcome = Some(outcome);
                self.shown_settings = Some(reply.settings);
                self.solve_error = None;
            }
            Err(error) => {
                if let (Some(outcome), Some(layout)) = (&mut self.outcome, before_preview) {
                    outcome.layout = layout;
                }
                self.status = "The unwrap failed; the previous layout is still shown.".into();
                self.solve_error = Some(error);
            }
        }
        self.scene_stale = true;
        self.last_latency_ms = Some(self.requested_at.elapsed().as_secs_f64() * 1e3);
    }

    /// Shows an iterate of the running method: the chart's faces take its UVs, fitted into the
    /// box those faces had in the layout on screen (so the chart stays where it was while it
    /// relaxes), and the 3D checkerboard and the UV panel follow.
    pub(super) fn show_preview(&mut self, preview: worker::Preview) {
        self.iterating = Some(preview.progress);
        let Some(outcome) = &mut self.outcome else {
            return;
        };
        let layout = &mut outcome.layout;
        if preview
            .faces
            .iter()
            .any(|&f| f as usize >= layout.face_chart.len())
        {
            return;
        }
        if self.layout_before_preview.is_none() {
            self.layout_before_preview = Some(layout.clone());
        }
        place_in_box(layout, &preview.faces, &preview.corner_uvs);
        self.refresh_face_uvs(&preview.faces);
    }

    /// Rebuilds the vertices from the outcome and the look.
    pub(super) fn rebuild_scene(&mut self) {
        let name = self.layout_name();
        let marked_seams = self.marked_seams();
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
            gpu.show_vertices(&vertices, mesh, &layout.face_chart);
            gpu.tissot = None;
            self.vertices = vertices;
            self.legend = None;
            self.brushing = None;
            self.scene_generation += 1;
            self.scene_stale = false;
            return;
        };
        let range = self.look.heat_range();
        // When comparing, B's heatmap takes the range it shares with A.
        let compared = self.comparison.as_mut().and_then(|comparison| {
            let state = &gpu.render_state;
            let (device, queue) = (&state.device, &state.queue);
            let mesh = (&**mesh, &*self.document.topology);
            comparison.refresh(device, queue, mesh, outcome, &name, &self.look, range)
        });
        let (colors, legend) = match compared {
            Some((colors, scale)) => (colors, Some(scale)),
            None => scene::face_colors(
                &outcome.maps,
                &outcome.layout,
                self.look.shading,
                self.look.measure,
                range,
            ),
        };
        self.legend = legend;
        self.brushing = legend.map(|scale| {
            let values = scene::face_values(&outcome.maps, scale.measure);
            let areas: Vec<f64> = outcome.maps.iter().map(|m| m.area).collect();
            Brushing::new(values, &areas, &scale, self.brushing.as_ref())
        });
        let marks = FaceMarks::new(mesh.face_count(), &outcome.maps, &outcome.overlapping_pairs);
        let mut vertices = scene::build_vertices(
            mesh,
            &self.document.topology,
            &outcome.layout,
            &colors,
            &marks,
        );
        super::islands::mark_selected(&mut vertices, &self.islands.selected);
        let topology = &self.document.topology;
        scene::mark_edges(&mut vertices, topology, &self.islands.edges, &marked_seams);
        scene::mark_vertices(&mut vertices, mesh, &self.islands.vertices);
        gpu.show_vertices(&vertices, mesh, &outcome.layout.face_chart);
        self.vertices = vertices;
        self.scene_generation += 1;
        self.scene_stale = false;
        self.upload_brush();
        self.rebuild_tissot();
    }

    /// Remakes Tissot's indicatrices for the layout and the look (none when they are off):
    /// drawn over the finished views, so the mesh is not drawn again.
    pub(super) fn rebuild_tissot(&mut self) {
        let (Some(gpu), Some(outcome)) = (&mut self.gpu, &self.outcome) else {
            return;
        };
        let range = self.look.heat_range();
        let mesh = &self.document.mesh;
        gpu.tissot = self.look.tissot.map(|options| {
            let measure = self.look.measure;
            let sets =
                crate::render::tissot_geometry::for_outcome(mesh, outcome, measure, range, options);
            let device = &gpu.render_state.device;
            sets.map(|vertices| GpuMesh::new(device, &vertices))
        });
        gpu.overlay_generation += 1;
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
        // The coarse mesh would show the chart where it was: the full mesh is drawn instead
        // until the scene is rebuilt (a drag ends in a new outcome).
        gpu.coarse = None;
        self.scene_generation += 1;
    }
}

/// Writes `corner_uvs` (per face of `faces`) into `layout`, scaled and moved into the box
/// those faces have in it now: a chart's iterate shown where the chart is on screen.
pub(super) fn place_in_box(
    layout: &mut crate::mesh::UvLayout,
    faces: &[u32],
    corner_uvs: &[[DVec2; 3]],
) {
    let bounds = |uvs: &mut dyn Iterator<Item = DVec2>| {
        uvs.fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p), hi.max(p))
        })
    };
    let (old_lo, old_hi) = bounds(&mut faces.iter().flat_map(|&f| layout.face_uvs(FaceId(f))));
    let (new_lo, new_hi) = bounds(&mut corner_uvs.iter().flatten().copied());
    let scale = ((old_hi - old_lo) / (new_hi - new_lo).max(DVec2::splat(1e-300))).min_element();
    let scale = if scale.is_finite() && scale > 0.0 {
        scale
    } else {
        1.0
    };
    let offset = 0.5 * (old_lo + old_hi) - 0.5 * (new_lo + new_hi) * scale;
    for (&f, corners) in faces.iter().zip(corner_uvs) {
        layout
            .face_uvs_mut(FaceId(f))
            .copy_from_slice(&corners.map(|uv| uv * scale + offset));
    }
}

impl super::viewport::Gpu {
    /// Puts `vertices` on the GPU, and their coarse stand-in when the mesh is large.
    fn show_vertices(&mut self, vertices: &[scene::Vertex], mesh: &TriMesh, face_chart: &[u32]) {
        let state = &self.render_state;
        self.mesh.update(&state.device, &state.queue, vertices);
        self.coarse = (mesh.face_count() > coarse::COARSE_ABOVE_FACES).then(|| {
            let coarse = coarse::coarse_vertices(vertices, &mesh.triangles, face_chart);
            GpuMesh::new(&state.device, &coarse)
        });
    }
}
