//! The desktop editor (eframe): the 3D viewport and the UV panel side by side, the method
//! panel with live statistics, menus, files, undo.
//!
//! The app owns the edit state ([`Settings`]: method, options, seams, pins, packing) and
//! derives the rest: every change sends a request to the solver thread ([`worker`]), whose
//! newest reply becomes the [`Outcome`] the views and statistics show. The views are drawn
//! offscreen by [`crate::render`] and shown as images ([`viewport`]).

mod commands;
mod panels;
mod sessions;
pub mod tools;
mod viewport;
mod worker;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use eframe::egui_wgpu;

pub use commands::Command;

use crate::distortion::Measure;
use crate::io::{self, ExportData};
use crate::mesh::{SurfaceWithAttributes, Topology, TriMesh, ValidationReport};
use crate::render::scene::{self, FaceMarks, HeatRange, HeatScale};
use crate::render::{GpuMesh, OrbitCamera, Overlays, Renderer, Shading, Style, UvCamera, View};
use crate::unwrap::pipeline::Outcome;
use crate::unwrap::{SeamChoice, Settings};

/// The mesh that opens when no file is given: a mug modelled for uvlab (see assets/README.md).
pub const DEFAULT_MESH_OBJ: &[u8] = crate::io::BUILTIN_MUG_OBJ;
pub const DEFAULT_MESH_NAME: &str = "mug.obj (built in)";

/// A mesh as the app holds it: the loaded surface and what is derived from it.
pub struct Document {
    pub name: String,
    /// Where it was loaded from (none for the built-in mesh).
    pub path: Option<PathBuf>,
    /// Shared with the solver thread.
    pub mesh: Arc<TriMesh>,
    /// Normals per corner from the file, carried through to export.
    pub corner_normals: Option<Vec<glam::DVec3>>,
    /// What the loader noticed (and duplicate faces dropped).
    pub warnings: Vec<String>,
    pub topology: Arc<Topology>,
    pub report: ValidationReport,
    /// The user agreed to save over the opened mesh (asked once per document).
    pub overwrite_confirmed: bool,
    /// The file the mesh was opened from; `path` follows "Save as".
    pub source: Option<PathBuf>,
}

impl Document {
    /// Whether `path` is the file this document was opened from.
    pub fn is_source(&self, path: &Path) -> bool {
        let canonical = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
        self.source
            .as_deref()
            .is_some_and(|source| canonical(source) == canonical(path))
    }
}

impl Document {
    pub fn new(name: String, path: Option<PathBuf>, surface: SurfaceWithAttributes) -> Self {
        let (surface, topology) = crate::unwrap::pipeline::prepare(surface);
        let report = ValidationReport::check(&surface.mesh, &topology);
        Self {
            name,
            mesh: Arc::new(surface.mesh),
            corner_normals: surface.corner_normals,
            warnings: surface.warnings,
            topology: Arc::new(topology),
            report,
            overwrite_confirmed: false,
            source: path.clone(),
            path,
        }
    }

    pub fn default_mesh() -> Self {
        let surface = crate::io::obj_from_bytes(DEFAULT_MESH_OBJ)
            .expect("the embedded default mesh is valid OBJ (checked by a test)");
        Self::new(DEFAULT_MESH_NAME.to_string(), None, surface)
    }

    pub fn load(path: &Path) -> Result<Self, io::LoadError> {
        let surface = io::load(path)?;
        Ok(Self::new(
            io::normalized_path(path).display().to_string(),
            Some(path.to_path_buf()),
            surface,
        ))
    }
}

/// How the views look: not part of the edit state (not undone, not saved).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Look {
    pub shading: Shading,
    pub measure: Measure,
    /// `None`: automatic; otherwise the fixed (low, high) shared by every method.
    pub fixed_range: Option<(f64, f64)>,
    pub overlays: Overlays,
    pub pattern_scale: f32,
    /// The pattern's two colours, sRGB.
    pub pattern_colors: [[u8; 3]; 2],
}

impl Default for Look {
    fn default() -> Self {
        Self {
            shading: Shading::Checker,
            measure: Measure::ConformalRatio,
            fixed_range: None,
            overlays: Overlays::default(),
            pattern_scale: 16.0,
            pattern_colors: Style::default().pattern_colors,
        }
    }
}

/// GPU resources, created on the first frame from eframe's wgpu state.
struct Gpu {
    render_state: egui_wgpu::RenderState,
    renderer: Renderer,
    mesh: GpuMesh,
    surface_view: viewport::OffscreenView,
    uv_view: viewport::OffscreenView,
}

/// A question waiting for the user: discard unsaved work before `then`?
struct Confirm {
    then: Command,
}

pub struct UvlabApp {
    pub document: Document,
    /// The edit state: what undo restores.
    pub settings: Settings,
    undoer: egui::util::undoer::Undoer<Settings>,
    pub look: Look,
    /// The newest solve's result, and its error if it failed.
    pub outcome: Option<Outcome>,
    pub solve_error: Option<String>,
    /// Settings of the newest request sent to the worker.
    requested: Option<Settings>,
    requested_at: Instant,
    /// From a change to its result on screen, ms.
    pub last_latency_ms: Option<f64>,
    /// Show timings in the statistics and status bar (off in snapshot tests, where they
    /// would differ between runs).
    pub show_timings: bool,
    worker: worker::Worker,
    gpu: Option<Gpu>,
    /// Bumped whenever the vertices change; the views redraw when it does.
    scene_generation: u64,
    /// The vertices on the GPU, kept to update a dragged chart's UVs in place.
    vertices: Vec<crate::render::Vertex>,
    scene_stale: bool,
    pub legend: Option<HeatScale>,
    pub camera: OrbitCamera,
    pub uv_camera: UvCamera,
    /// The UV view follows the layout until the user pans or zooms it.
    pub uv_auto_frame: bool,
    autosave: sessions::Autosave,
    pub tool: tools::Tool,
    /// Where the 3D view and the UV panel were drawn last frame, in points, and the UV panel's
    /// texture size in pixels.
    pub view_rects: Option<(egui::Rect, egui::Rect, [u32; 2])>,
    /// The angle of the "sharp edges" seam command, degrees.
    pub sharp_angle: f64,
    picking: Option<tools::Picking>,
    hover: tools::Hover,
    /// The hover, and the pin near the pointer, when the primary button last went down.
    press_hover: tools::Hover,
    press_pin: Option<u32>,
    stroke: Option<tools::Stroke>,
    pin_drag: Option<tools::PinDrag>,
    pub status: String,
    pub error: Option<String>,
    /// Settings as last saved or loaded: anything else is unsaved work.
    saved_settings: Option<Settings>,
    confirm: Option<Confirm>,
    /// Waiting for the user to confirm saving over the mesh that was opened.
    pub confirm_overwrite: bool,
    pub recent: Vec<PathBuf>,
    /// Where the recent files are kept across runs (none in tests unless asked).
    recent_file: Option<PathBuf>,
    show_help: bool,
    /// The UV panel's share of the views' width: kept while the window is resized, so a
    /// window made tiny and large again gets its split back.
    pub uv_fraction: f32,
    /// The views' width last frame, to notice a resize.
    views_width: f32,
    /// Set by "Reset the split": the UV panel goes back to half.
    reset_split: bool,
    pending: Vec<Command>,
    quitting: bool,
}

impl UvlabApp {
    pub fn new(ctx: &egui::Context, document: Document) -> Self {
        let wake = {
            let ctx = ctx.clone();
            move || ctx.request_repaint()
        };
        let mut app = Self {
            camera: camera_for(&document.mesh),
            document,
            settings: Settings::default(),
            undoer: Default::default(),
            look: Look::default(),
            outcome: None,
            solve_error: None,
            requested: None,
            requested_at: Instant::now(),
            last_latency_ms: None,
            show_timings: true,
            worker: worker::Worker::start(wake),
            gpu: None,
            scene_generation: 0,
            vertices: Vec::new(),
            scene_stale: true,
            legend: None,
            uv_camera: UvCamera::default(),
            uv_auto_frame: true,
            autosave: Default::default(),
            tool: tools::Tool::default(),
            view_rects: None,
            sharp_angle: 60.0,
            picking: None,
            hover: Default::default(),
            press_hover: Default::default(),
            press_pin: None,
            stroke: None,
            pin_drag: None,
            status: String::new(),
            error: None,
            saved_settings: None,
            confirm: None,
            confirm_overwrite: false,
            recent: Vec::new(),
            recent_file: None,
            show_help: false,
            uv_fraction: 0.5,
            views_width: 0.0,
            reset_split: false,
            pending: Vec::new(),
            quitting: false,
        };
        app.saved_settings = Some(app.settings.clone());
        app.request_solve_if_changed();
        app
    }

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

    fn request_solve_if_changed(&mut self) {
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

    fn take_reply(&mut self, reply: worker::Reply) {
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
    fn rebuild_scene(&mut self) {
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
    fn refresh_face_uvs(&mut self, faces: &[u32]) {
        let (Some(gpu), Some(outcome)) = (&mut self.gpu, &self.outcome) else {
            return;
        };
        if self.vertices.len() != outcome.layout.corner_uvs.len() {
            self.scene_stale = true;
            return;
        }
        for &f in faces {
            for k in 3 * f as usize..3 * f as usize + 3 {
                self.vertices[k].uv = outcome.layout.corner_uvs[k].as_vec2().to_array();
            }
        }
        let state = &gpu.render_state;
        gpu.mesh.update(&state.device, &state.queue, &self.vertices);
        self.scene_generation += 1;
    }

    fn style(&self) -> Style {
        Style {
            shading: self.look.shading,
            overlays: self.look.overlays,
            pattern_scale: self.look.pattern_scale,
            pattern_colors: self.look.pattern_colors,
            highlight: self.hover.face,
            ..Default::default()
        }
    }

    fn is_dirty(&self) -> bool {
        self.saved_settings.as_ref() != Some(&self.settings)
    }

    fn apply(&mut self, ctx: &egui::Context, command: Command) {
        match command {
            Command::Open => {
                if self.is_dirty() {
                    self.confirm = Some(Confirm { then: command });
                    return;
                }
                let picked = rfd::FileDialog::new()
                    .add_filter("Meshes", &["obj", "gltf", "glb"])
                    .pick_file();
                if let Some(path) = picked {
                    self.open(&path);
                }
            }
            Command::OpenPath(path) => self.open(&path),
            Command::Save => match self.document.path.clone() {
                // Saving over the mesh that was opened asks once per document.
                Some(path)
                    if self.document.is_source(&path) && !self.document.overwrite_confirmed =>
                {
                    self.confirm_overwrite = true;
                }
                Some(path) => self.save(&path),
                None => self.apply(ctx, Command::SaveAs),
            },
            Command::SaveOverSource => {
                self.confirm_overwrite = false;
                if let Some(path) = self.document.path.clone() {
                    match keep_original(&path) {
                        Ok(()) => {
                            self.document.overwrite_confirmed = true;
                            self.save(&path);
                        }
                        Err(error) => self.error = Some(error),
                    }
                }
            }
            Command::SaveAs => {
                let picked = rfd::FileDialog::new()
                    .add_filter("OBJ", &["obj"])
                    .add_filter("glTF", &["gltf", "glb"])
                    .set_file_name(suggested_name(&self.document, "obj"))
                    .save_file();
                if let Some(path) = picked {
                    self.save(&path);
                }
            }
            Command::ExportLayoutPng => {
                let picked = rfd::FileDialog::new()
                    .add_filter("PNG", &["png"])
                    .set_file_name(suggested_name(&self.document, "png"))
                    .save_file();
                if let Some(path) = picked {
                    match self.export_layout_png(&path, 2048) {
                        Ok(()) => self.status = format!("Wrote {}", path.display()),
                        Err(error) => self.error = Some(error),
                    }
                }
            }
            Command::Quit => {
                if self.is_dirty() && !self.quitting {
                    self.confirm = Some(Confirm { then: command });
                } else {
                    self.quitting = true;
                    self.remove_recovery();
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
            }
            Command::Undo => {
                if let Some(state) = self.undoer.undo(&self.settings) {
                    self.settings = state.clone();
                }
            }
            Command::Redo => {
                if let Some(state) = self.undoer.redo(&self.settings) {
                    self.settings = state.clone();
                }
            }
            Command::SetMethod(method) => self.settings.method = method,
            Command::SetShading(shading) => {
                self.look.shading = shading;
                self.scene_stale = true;
            }
            Command::SetMeasure(measure) => {
                self.look.measure = measure;
                self.look.shading = Shading::Heatmap;
                self.scene_stale = true;
            }
            Command::FrameAll => {
                // Framing moves the target and distance; the angle the user chose stays.
                let framed = camera_for(&self.document.mesh);
                self.camera.target = framed.target;
                self.camera.distance = framed.distance;
                self.uv_auto_frame = true;
            }
            Command::ResetSplit => self.reset_split = true,
            Command::ToggleWireframe => {
                self.look.overlays.wireframe = !self.look.overlays.wireframe;
            }
            Command::SetTool(tool) => self.tool = tool,
            Command::SeamsFromSharp(angle) => {
                let edges = crate::seams::sharp::sharp_edges(
                    &self.document.mesh,
                    &self.document.topology,
                    angle,
                );
                self.settings.seams = SeamChoice::Edges { edges };
            }
            Command::ClearSeams => self.settings.seams = SeamChoice::Edges { edges: Vec::new() },
            Command::CutToDisk => self.settings.seams = SeamChoice::Auto,
            Command::SegmentCharts => self.settings.seams = SeamChoice::Charts(Default::default()),
            Command::ClearPins => self.settings.pins.clear(),
            Command::OpenSession => {
                if self.is_dirty() {
                    self.confirm = Some(Confirm { then: command });
                    return;
                }
                let picked = rfd::FileDialog::new()
                    .add_filter("uvlab session", &["uvlab"])
                    .pick_file();
                if let Some(path) = picked {
                    self.open_session(&path);
                }
            }
            Command::SaveSession => {
                let picked = rfd::FileDialog::new()
                    .add_filter("uvlab session", &["uvlab"])
                    .set_file_name(suggested_name(&self.document, "uvlab"))
                    .save_file();
                if let Some(path) = picked {
                    self.save_session(&path);
                }
            }
        }
    }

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
    fn replace_document(&mut self, document: Document) {
        self.camera = camera_for(&document.mesh);
        self.uv_auto_frame = true;
        self.document = document;
        self.picking = None;
        self.pin_drag = None;
        self.stroke = None;
        self.hover = Default::default();
        self.settings = Settings::default();
        self.saved_settings = Some(self.settings.clone());
        self.undoer = Default::default();
        self.outcome = None;
        self.requested = None;
        self.scene_stale = true;
    }

    fn save(&mut self, path: &Path) {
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

    fn handle_shortcuts(&mut self, ctx: &egui::Context) {
        for command in Command::with_shortcuts() {
            if let Some(shortcut) = command.shortcut() {
                // Plain-key shortcuts only when no text field has the focus.
                let plain = shortcut.modifiers.is_none();
                if plain && ctx.text_edit_focused() {
                    continue;
                }
                if ctx.input_mut(|i| Command::consume_exact(i, &shortcut)) {
                    self.pending.push(command);
                }
            }
        }
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .collect()
        });
        if let Some(path) = dropped.into_iter().next() {
            self.pending.push(Command::OpenPath(path));
        }
        if ctx.input(|i| i.viewport().close_requested()) && self.is_dirty() && !self.quitting {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.confirm = Some(Confirm {
                then: Command::Quit,
            });
        }
    }

    fn show_views(&mut self, ui: &mut egui::Ui) {
        if self.gpu.is_none() {
            ui.centered_and_justified(|ui| ui.label("The renderer is not available."));
            return;
        }
        // Picking structures follow the document and the layout on screen.
        if self.picking.is_none() {
            self.picking = Some(tools::Picking::new(
                &self.document.mesh,
                &self.document.topology,
            ));
        }
        // (Not during a pin drag: nothing is picked then, and a rebuild per frame would cost
        // more than the solve.)
        if let (Some(picking), Some(outcome)) = (&mut self.picking, &self.outcome)
            && picking.uv_generation != self.scene_generation
            && self.pin_drag.is_none()
        {
            picking.uv = crate::mesh::bvh::TriangleBvh::from_layout(&outcome.layout);
            picking.uv_generation = self.scene_generation;
        }
        let style = Style {
            highlight_edge: match (self.tool, self.hover.edge) {
                (tools::Tool::Seams, Some(edge)) => {
                    Some(scene::edge_sides(&self.document.topology, edge))
                }
                _ => None,
            },
            ..self.style()
        };
        let views_width = ui.available_width();
        if self.reset_split {
            self.uv_fraction = 0.5;
        }
        // After a resize (or a reset), the UV panel takes its share of the new width; between
        // resizes the user's divider drags set the share.
        let resized = (views_width - self.views_width).abs() > 0.5 || self.reset_split;
        self.reset_split = false;
        let (least, most) = (
            120.0f32.min(views_width * 0.3),
            (views_width - 120.0).max(121.0),
        );
        let uv_width = (self.uv_fraction * views_width).clamp(least, most);
        // Until the user pans or zooms it, the UV view keeps the whole layout framed.
        let bounds = self.outcome.as_ref().map(|o| o.layout.uv_bounds());
        let mut uv_camera = self.uv_camera;
        // Not while a pin is dragged: the panel would move under the pointer.
        let uv_auto = self.uv_auto_frame && self.pin_drag.is_none();
        let generation = self.scene_generation;
        let camera = self.camera;
        let gpu = self.gpu.as_mut().expect("checked above");
        let scene = viewport::Scene {
            render_state: &gpu.render_state,
            renderer: &gpu.renderer,
            mesh: &gpu.mesh,
            generation,
        };
        let (uv_view, surface_view) = (&mut gpu.uv_view, &mut gpu.surface_view);
        let mut uv_panel = egui::Panel::right("uv panel")
            .resizable(true)
            .default_size(uv_width)
            .size_range(least..=most);
        if resized {
            uv_panel = uv_panel.exact_size(uv_width);
        }
        let uv_shown = uv_panel.show(ui, |ui| {
            let size = ui.available_size();
            if uv_auto && let Some((lo, hi)) = bounds {
                uv_camera = UvCamera::framing(lo, hi, size.x / size.y.max(1.0));
            }
            uv_view.show(ui, &scene, View::Uv(uv_camera), &style, "UV layout")
        });
        if !resized && views_width > 300.0 {
            self.uv_fraction = (uv_shown.response.rect.width() / views_width).clamp(0.1, 0.9);
        }
        self.views_width = views_width;
        let uv_input = uv_shown.inner;
        let surface_input = egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                surface_view.show(ui, &scene, View::Surface(camera), &style, "3D view")
            })
            .inner;
        self.uv_camera = uv_camera;
        let ppp = ui.ctx().pixels_per_point();
        let (shift, command) = ui.input(|i| (i.modifiers.shift, i.modifiers.command));
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        let tool_active = self.tool != tools::Tool::Navigate;

        // 3D navigation: with a tool, the primary button belongs to the tool and the
        // secondary one orbits.
        let response = &surface_input.response;
        let [w, h] = surface_input.size_pixels.map(|v| v as f32);
        let drag = response.drag_delta() * ppp;
        let primary = response.dragged_by(egui::PointerButton::Primary);
        let secondary = response.dragged_by(egui::PointerButton::Secondary);
        let middle = response.dragged_by(egui::PointerButton::Middle);
        if middle || (!tool_active && (secondary || (shift && primary))) {
            self.camera.pan(drag.x, drag.y, h);
        } else if (!tool_active && primary) || (tool_active && secondary) {
            self.camera.orbit(drag.x, drag.y);
        }
        if response.hovered() && scroll != 0.0 {
            self.camera.zoom((scroll * 0.004).exp());
        }
        let mut hover = tools::Hover::default();
        if let (Some(p), Some(picking)) = (surface_input.hover_pixel, &self.picking) {
            let (origin, direction) = self.camera.ray(p.x, p.y, w, h);
            let hit = picking
                .surface
                .ray_hit(origin.as_dvec3(), direction.as_dvec3());
            hover = tools::Hover::from_hit(&self.document.mesh, &self.document.topology, hit);
        }

        // UV navigation.
        let uv_response = &uv_input.response;
        let [uw, uh] = uv_input.size_pixels.map(|v| v as f32);
        let uv_drag = uv_response.drag_delta() * ppp;
        let uv_primary = uv_response.dragged_by(egui::PointerButton::Primary);
        if (uv_primary && !tool_active)
            || uv_response.dragged_by(egui::PointerButton::Secondary)
            || uv_response.dragged_by(egui::PointerButton::Middle)
        {
            self.uv_camera.pan(uv_drag.x, uv_drag.y, uh);
            self.uv_auto_frame = false;
        }
        let mut pointer_uv = None;
        if let Some(p) = uv_input.hover_pixel {
            let uv = self.uv_camera.uv_at(p.x, p.y, uw, uh);
            pointer_uv = Some(uv.as_dvec2());
            if scroll != 0.0 {
                self.uv_camera.zoom_at((scroll * 0.004).exp(), uv);
                self.uv_auto_frame = false;
            }
            if let Some(picking) = &self.picking {
                let hit = picking.uv.uv_hit(uv.as_dvec2());
                hover = tools::Hover::from_hit(&self.document.mesh, &self.document.topology, hit);
            }
        }
        // While a pin is dragged, the pointer may leave the UV panel: keep following it.
        if self.pin_drag.is_some()
            && let Some(p) = ui.input(|i| i.pointer.interact_pos())
        {
            let texel = viewport::to_texel(p, uv_response.rect, uv_input.size_pixels);
            pointer_uv = Some(self.uv_camera.uv_at(texel.x, texel.y, uw, uh).as_dvec2());
        }

        // What was under the pointer when the button went down: a drag starts there, though
        // egui reports it a few pixels later.
        let press = ui.input(|i| {
            i.pointer
                .primary_pressed()
                .then(|| i.pointer.press_origin())
                .flatten()
        });
        if let Some(origin) = press {
            self.press_hover = hover;
            // A press within a few points of a pin grabs that pin.
            self.press_pin = self
                .settings
                .pins
                .iter()
                .filter_map(|p| Some((p.vertex, self.uv_to_screen(p.uv)?.distance(origin))))
                .filter(|&(_, d)| d <= 8.0 && uv_input.response.rect.contains(origin))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(v, _)| v);
        }
        let press_hover = self.press_hover;
        let press_pin = self.press_pin;

        // The tools.
        for response in [&surface_input.response, &uv_input.response] {
            let in_uv = std::ptr::eq(response, &uv_input.response);
            match self.tool {
                tools::Tool::Navigate => {}
                tools::Tool::Seams => {
                    if response.drag_started_by(egui::PointerButton::Primary) {
                        self.stroke = Some(tools::Stroke {
                            last_vertex: press_hover.vertex.or(hover.vertex),
                            erase: command,
                        });
                    }
                    if response.dragged_by(egui::PointerButton::Primary)
                        && let (Some(stroke), Some(v)) = (&self.stroke, hover.vertex)
                    {
                        let (last, erase) = (stroke.last_vertex, stroke.erase);
                        if let Some(u) = last.filter(|&u| u != v) {
                            self.paint_seams(u, v, erase);
                        }
                        if let Some(stroke) = &mut self.stroke {
                            stroke.last_vertex = Some(v);
                        }
                    }
                    if response.drag_stopped() {
                        self.stroke = None;
                    }
                    if response.clicked()
                        && let Some(edge) = hover.edge
                    {
                        self.toggle_seam(edge);
                    }
                }
                tools::Tool::Pins => {
                    if in_uv
                        && response.drag_started_by(egui::PointerButton::Primary)
                        && let Some(v) = press_pin.or(press_hover.vertex)
                    {
                        self.start_pin_drag(v);
                    }
                    if in_uv
                        && self.pin_drag.is_some()
                        && let Some(uv) = pointer_uv
                    {
                        self.drag_pin_to(uv);
                    }
                    if in_uv && response.drag_stopped() {
                        self.end_pin_drag();
                    }
                    // A click near a pin marker in the UV panel means that pin.
                    let near_pin = if in_uv { press_pin } else { None };
                    if response.clicked()
                        && let Some(v) = near_pin.or(hover.vertex)
                    {
                        self.toggle_pin(v);
                    }
                }
            }
        }
        self.hover = hover;
        self.view_rects = Some((
            surface_input.response.rect,
            uv_input.response.rect,
            uv_input.size_pixels,
        ));
        self.draw_pins(ui, &surface_input, &uv_input);
    }

    /// Pins over both views: user pins filled, automatic ones hollow; hidden in 3D where the
    /// surface covers them.
    fn draw_pins(&self, ui: &egui::Ui, surface: &viewport::ViewInput, uv: &viewport::ViewInput) {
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
        let project = |vertex: u32| -> Option<egui::Pos2> {
            let p = self.document.mesh.positions[vertex as usize];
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

/// Before the first save over an opened mesh: a copy of it beside it, `NAME.orig.EXT`, unless
/// one is there already.
fn keep_original(path: &Path) -> Result<(), String> {
    let (Some(stem), Some(extension)) = (path.file_stem(), path.extension()) else {
        return Ok(());
    };
    let backup = path.with_file_name(format!(
        "{}.orig.{}",
        stem.to_string_lossy(),
        extension.to_string_lossy()
    ));
    if backup.exists() || !path.exists() {
        return Ok(());
    }
    std::fs::copy(path, &backup).map(|_| ()).map_err(|e| {
        format!(
            "{}: cannot keep a copy of the original ({e}); nothing was overwritten. Use Save as.",
            io::normalized_path(&backup).display()
        )
    })
}

fn camera_for(mesh: &TriMesh) -> OrbitCamera {
    let (min, max) = mesh
        .bounding_box()
        .unwrap_or((glam::DVec3::ZERO, glam::DVec3::ONE));
    OrbitCamera::framing(min.as_vec3(), max.as_vec3())
}

fn suggested_name(document: &Document, extension: &str) -> String {
    let stem = document
        .path
        .as_deref()
        .and_then(|p| p.file_stem())
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "mug".into());
    format!("{stem}_uv.{extension}")
}

impl eframe::App for UvlabApp {
    fn on_exit(&mut self) {
        // Closing the window went through the unsaved-work question: a clean exit.
        self.remove_recovery();
    }

    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        if self.gpu.is_none()
            && let Some(render_state) = frame.wgpu_render_state()
        {
            let renderer = Renderer::new(&render_state.device);
            let mesh = GpuMesh::new(&render_state.device, &[]);
            self.gpu = Some(Gpu {
                render_state: render_state.clone(),
                renderer,
                mesh,
                surface_view: Default::default(),
                uv_view: Default::default(),
            });
            self.scene_stale = true;
        }
        if let Some(reply) = self.worker.poll() {
            self.take_reply(reply);
        }
        if self.scene_stale {
            self.rebuild_scene();
        }
        self.handle_shortcuts(&ctx);

        egui::Panel::top("menu").show(ui, |ui| panels::menu_bar(ui, self));
        egui::Panel::bottom("status").show(ui, |ui| panels::status_bar(ui, self));
        // A fixed width the user may drag: the numbers inside scroll rather than widen it (a
        // panel that grew with them shifted and clipped the 3D view).
        egui::Panel::left("method panel")
            .resizable(true)
            .default_size(300.0)
            .size_range(220.0..=640.0)
            .show(ui, |ui| {
                egui::ScrollArea::both()
                    .auto_shrink([false, false])
                    .show(ui, |ui| panels::method_panel(ui, self));
            });
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| self.show_views(ui));
        panels::dialogs(&ctx, self);

        for command in std::mem::take(&mut self.pending) {
            self.apply(&ctx, command);
        }
        self.autosave(&ctx);
        // One stroke or one drag is one undo step: the state is only offered to the undoer
        // between them.
        if self.stroke.is_none() && self.pin_drag.is_none() {
            self.undoer
                .feed_state(ctx.input(|i| i.time), &self.settings);
        }
        // A pin drag shows its own live solve; the whole layout follows when it ends.
        if self.pin_drag.is_none() {
            self.request_solve_if_changed();
        }
        if self.worker.busy {
            // Keep the spinner turning; the worker also wakes the UI when it is done.
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
    }
}

/// Starts the desktop app on `file`, or on the built-in mug.
pub fn run(file: Option<PathBuf>) -> anyhow::Result<()> {
    let is_session = file.as_ref().is_some_and(|p| {
        p.extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("uvlab"))
    });
    let document = match &file {
        Some(path) if !is_session => Document::load(path)?,
        _ => Document::default_mesh(),
    };
    if is_session && let Some(path) = &file {
        // Fail early, with the session's own message, before a window opens.
        crate::unwrap::session::load(path)?;
    }
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("uvlab")
            .with_inner_size([1440.0, 860.0])
            .with_drag_and_drop(true),
        ..Default::default()
    };
    eframe::run_native(
        "uvlab",
        options,
        Box::new(move |cc| {
            let mut app = UvlabApp::new(&cc.egui_ctx, document)
                .with_recovery(sessions::default_recovery_path())
                .with_recent_file(sessions::default_recent_path());
            if let Some(path) = &file {
                if is_session {
                    app.open_session(path);
                }
                app.remember_recent(path);
            }
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| anyhow::anyhow!("cannot start the window: {e}"))
}
