//! Files: opening a mesh or session, saving the mesh with its UVs, exporting the UV layout as
//! a PNG. On any failure the open document stays and the error is shown.

use std::path::Path;

use super::{Document, UvlabApp, camera_for};
use crate::io::{self, ExportData};
use crate::render::{UvCamera, View};
use crate::unwrap::Settings;

impl UvlabApp {
    /// Opens `path` (a mesh or a `.uvlab` session); on failure the open document stays and
    /// the error is shown.
    pub fn open(&mut self, path: &Path) {
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("uvlab"))
        {
            self.open_session(path);
        } else {
            match Document::load(path) {
                Ok(document) => {
                    self.replace_document(document);
                    self.status = format!("Opened {}", path.display());
                    self.request_solve_if_changed();
                }
                Err(error) => {
                    self.error = Some(format!("{error}\n\nThe open document is unchanged."));
                    return;
                }
            }
        }
        self.remember_recent(path);
    }

    /// Makes `document` the open one, with default settings and fresh views.
    pub(super) fn replace_document(&mut self, document: Document) {
        self.camera = camera_for(&document.mesh);
        self.uv_auto_frame = true;
        self.document = document;
        self.drop_comparison_of_other_mesh();
        self.picking = None;
        self.pin_drag = None;
        self.stroke = None;
        self.islands = Default::default();
        self.hover = Default::default();
        self.brushing = None;
        self.scrub = None;
        self.settings = Settings::default();
        self.saved_settings = Some(self.settings.clone());
        self.undoer = Default::default();
        self.outcome = None;
        self.shown_settings = None;
        self.requested = None;
        self.scene_stale = true;
    }

    pub(super) fn save(&mut self, path: &Path) {
        let Some(outcome) = &self.outcome else {
            self.error = Some("Nothing to save yet: the unwrap has not finished.".into());
            return;
        };
        let data = ExportData {
            mesh: &self.document.mesh,
            corner_uvs: Some(&outcome.layout.corner_uvs),
            face_charts: Some(&outcome.layout.face_chart),
            corner_normals: self.document.corner_normals.as_deref(),
        };
        match io::save(path, &data) {
            Ok(()) => {
                self.saved_settings = Some(self.settings.clone());
                self.document.path = Some(path.to_path_buf());
                self.status = format!("Saved {}", path.display());
            }
            Err(error) => self.error = Some(format!("{error}\n\nNothing was overwritten.")),
        }
    }

    /// Renders the UV layout alone into a square PNG of `size` pixels.
    pub fn export_layout_png(&self, path: &Path, size: u32) -> Result<(), String> {
        let gpu = self.gpu.as_ref().ok_or("the renderer is not ready yet")?;
        let state = &gpu.render_state;
        let target = crate::render::Target::new(&state.device, size, size);
        let mut encoder = state.device.create_command_encoder(&Default::default());
        let view = View::Uv(UvCamera::framing(glam::Vec2::ZERO, glam::Vec2::ONE, 1.0));
        gpu.renderer.draw(
            &state.device,
            &mut encoder,
            &target,
            crate::render::Viewport::whole(&target),
            true,
            &gpu.mesh,
            &view,
            &self.style(),
        );
        state.queue.submit([encoder.finish()]);
        let image = crate::render::headless::read_back(&state.device, &state.queue, &target.color)
            .map_err(|e| e.to_string())?;
        image
            .save(path)
            .map_err(|e| format!("{}: cannot write the image: {e}", path.display()))
    }
}
