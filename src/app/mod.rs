//! The desktop editor (eframe): the 3D viewport and the UV panel side by side, the method
//! panel with live statistics, menus, files, undo.
//!
//! The app owns the edit state ([`Settings`]: method, options, seams, pins, packing) and
//! derives the rest: every change sends a request to the solver thread ([`worker`]), whose
//! newest reply becomes the [`Outcome`] the views and statistics show. The views are drawn
//! offscreen by [`crate::render`] and shown as images ([`viewport`]).

mod align;
mod commands;
mod compare_view;
mod dialogs;
mod document;
mod edge_selection;
mod face_selection;
mod files;
mod handling;
pub mod histogram_panel;
mod island_transform;
mod islands;
pub mod keymap;
mod lasso;
mod lessons_window;
mod live_holds;
mod menus;
mod method_panel;
mod pin_markers;
mod scrub_panel;
mod sessions;
mod solving;
mod state;
mod stitching;
mod teaching_panel;
pub mod tools;
mod unwrap_menu;
mod vertex_selection;
mod viewport;
mod views;
mod worker;
#[cfg(test)]
mod worker_tests;

use std::path::PathBuf;
use std::time::Instant;

pub use align::AlignKind;
pub use commands::Command;
pub use dialogs::{PathPrompt, PathPurpose};
pub use document::Document;
pub use edge_selection::SeamEdit;

use crate::distortion::Measure;
use crate::mesh::TriMesh;
use crate::render::scene::HeatScale;
use crate::render::{OrbitCamera, Overlays, Shading, Style, UvCamera};
use crate::unwrap::Settings;
use crate::unwrap::pipeline::Outcome;

/// The mesh that opens when no file is given: a mug modelled for uvlab (see assets/README.md).
pub const DEFAULT_MESH_OBJ: &[u8] = crate::io::BUILTIN_MUG_OBJ;
pub const DEFAULT_MESH_NAME: &str = "mug.obj (built in)";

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
    /// Tissot's indicatrices over both views, coloured by `measure`.
    pub tissot: Option<crate::distortion::tissot::TissotOptions>,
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
            tissot: None,
        }
    }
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
    /// The settings `outcome` was solved under.
    shown_settings: Option<Settings>,
    pub solve_error: Option<String>,
    /// Where the running iterative method is, while it runs.
    pub iterating: Option<worker::IterationProgress>,
    /// The iterates of the last finished run of an iterative method.
    pub history: std::sync::Arc<crate::unwrap::iterates::IterateHistory>,
    /// The layout as it was before the first preview of the running request, put back if
    /// the request fails.
    layout_before_preview: Option<crate::mesh::UvLayout>,
    /// Settings of the newest request sent to the worker.
    requested: Option<Settings>,
    requested_at: Instant,
    /// From a change to its result on screen, ms.
    pub last_latency_ms: Option<f64>,
    /// Show timings in the statistics and status bar (off in snapshot tests, where they
    /// would differ between runs).
    pub show_timings: bool,
    worker: worker::Worker,
    gpu: Option<viewport::Gpu>,
    /// Bumped whenever the vertices change; the views redraw when it does.
    scene_generation: u64,
    /// The vertices on the GPU, kept to update a dragged chart's UVs in place.
    vertices: Vec<crate::render::Vertex>,
    scene_stale: bool,
    pub legend: Option<HeatScale>,
    /// The heatmap's histogram and its brush (with the heatmap only).
    pub brushing: Option<histogram_panel::Brushing>,
    /// A kept iterate shown instead of the result.
    pub scrub: Option<scrub_panel::Scrub>,
    /// The open lesson, if any.
    pub lesson: Option<lessons_window::LessonState>,
    pub comparison: Option<compare_view::Comparison>,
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
    /// The distortion budget of the segmentation command.
    pub distortion_budget: f64,
    /// The hull fill below which the segmentation command cuts charts for packing.
    pub hull_fill: f64,
    picking: Option<tools::Picking>,
    hover: tools::Hover,
    /// The hover, and the pin near the pointer, when the primary button last went down.
    press_hover: tools::Hover,
    press_pin: Option<crate::mesh::VertexId>,
    stroke: Option<tools::Stroke>,
    pin_drag: Option<tools::PinDrag>,
    /// The selected islands and the island transform in progress.
    pub islands: islands::IslandEditing,
    /// Live unwrap, and the menus U and Ctrl+E open at the pointer.
    pub unwrapping: unwrap_menu::Unwrapping,
    /// The shortcut of every command (Blender's defaults, rebindable in a file).
    pub keymap: keymap::Keymap,
    pub status: String,
    pub error: Option<String>,
    /// Settings as last saved or loaded: anything else is unsaved work.
    saved_settings: Option<Settings>,
    confirm: Option<Confirm>,
    /// Waiting for the user to confirm saving over the mesh that was opened.
    pub confirm_overwrite: bool,
    /// A path asked for in the app, where no file dialog could be shown.
    pub path_prompt: Option<PathPrompt>,
    pub recent: Vec<PathBuf>,
    /// Where the recent files are kept across runs (none in tests unless asked).
    recent_file: Option<PathBuf>,
    show_help: bool,
    /// The UV panel's share of the views' width: kept while the window is resized, so a
    /// window made tiny and large again gets its split back.
    pub uv_fraction: f32,
    /// The views' width last frame, to notice a resize.
    views_width: f32,
    /// The side panel's preferred width, and the window's width last frame.
    side_width: f32,
    window_width: f32,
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
            shown_settings: None,
            solve_error: None,
            iterating: None,
            history: Default::default(),
            layout_before_preview: None,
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
            brushing: None,
            scrub: None,
            lesson: None,
            comparison: None,
            uv_camera: UvCamera::default(),
            uv_auto_frame: true,
            autosave: Default::default(),
            tool: tools::Tool::default(),
            view_rects: None,
            sharp_angle: 60.0,
            distortion_budget: crate::unwrap::Segmentation::default().layout_symmetric_dirichlet,
            hull_fill: crate::unwrap::Segmentation::default().min_hull_fill,
            picking: None,
            hover: Default::default(),
            press_hover: Default::default(),
            press_pin: None,
            stroke: None,
            pin_drag: None,
            islands: Default::default(),
            unwrapping: Default::default(),
            keymap: Default::default(),
            status: String::new(),
            error: None,
            saved_settings: None,
            confirm: None,
            confirm_overwrite: false,
            path_prompt: None,
            recent: Vec::new(),
            recent_file: None,
            show_help: false,
            uv_fraction: 0.5,
            views_width: 0.0,
            reset_split: false,
            side_width: 330.0,
            window_width: 0.0,
            pending: Vec::new(),
            quitting: false,
        };
        app.saved_settings = Some(app.settings.clone());
        app.request_solve_if_changed();
        app
    }
}

fn camera_for(mesh: &TriMesh) -> OrbitCamera {
    let (min, max) = mesh
        .bounding_box()
        .unwrap_or((glam::DVec3::ZERO, glam::DVec3::ONE));
    OrbitCamera::framing(min.as_vec3(), max.as_vec3())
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
            self.gpu = Some(viewport::Gpu::new(render_state.clone()));
            self.scene_stale = true;
        }
        if let Some(reply) = self.worker.poll() {
            self.take_reply(reply);
        }
        if let Some(preview) = self.worker.take_preview() {
            self.show_preview(preview);
        }
        self.advance_scrub(&ctx);
        if self.scene_stale {
            self.rebuild_scene();
        }
        self.handle_shortcuts(&ctx);

        egui::Panel::top("menu").show(ui, |ui| menus::menu_bar(ui, self));
        egui::Panel::bottom("status").show(ui, |ui| menus::status_bar(ui, self));
        self.side_panel(ui);
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| self.show_views(ui));
        dialogs::dialogs(&ctx, self);
        self.pointer_menu(&ctx);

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

impl UvlabApp {
    /// The side panel: a fixed width the user may drag; the numbers inside scroll rather than
    /// widen it (a panel that grew with them shifted and clipped the 3D view). A window made
    /// small squeezes it; made large again, the panel gets its width back.
    fn side_panel(&mut self, ui: &mut egui::Ui) {
        let window_width = ui.available_width();
        let resized = (window_width - self.window_width).abs() > 0.5;
        let width = self.side_width.min((0.4 * window_width).max(120.0));
        let mut panel = egui::Panel::left("method panel")
            .resizable(true)
            .default_size(width)
            .size_range(120.0..=640.0);
        if resized {
            panel = panel.exact_size(width);
        }
        let shown = panel.show(ui, |ui| {
            egui::ScrollArea::both()
                .auto_shrink([false, false])
                .show(ui, |ui| method_panel::method_panel(ui, self));
        });
        // Only a drag of the divider in a window wide enough sets the preferred width.
        if !resized && window_width > 600.0 {
            self.side_width = shown.response.rect.width().clamp(220.0, 640.0);
        }
        self.window_width = window_width;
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
                .with_recent_file(sessions::default_recent_path())
                .with_keymap_file(keymap::default_keymap_path());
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
