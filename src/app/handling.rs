//! Commands applied: every menu entry, shortcut, panel button and tool edit arrives here as a
//! [`Command`] after the frame that sent it.

use std::path::PathBuf;

use super::document::{keep_original, suggested_name};
use super::live_holds::EditReach;
use super::{Command, Confirm, PathPrompt, PathPurpose, UvlabApp, camera_for};
use crate::render::Shading;
use crate::unwrap::{SeamChoice, Segmentation};

/// A file dialog that returns in less time than this never showed: nobody picks or cancels
/// that fast.
const NO_DIALOG_SHOWN: std::time::Duration = std::time::Duration::from_millis(150);

impl UvlabApp {
    pub(super) fn apply(&mut self, ctx: &egui::Context, command: Command) {
        match command {
            Command::Open
            | Command::OpenPath(_)
            | Command::Save
            | Command::SaveOverSource
            | Command::SaveAs
            | Command::SaveTo(_)
            | Command::ExportLayoutPng
            | Command::ExportPngTo(_)
            | Command::OpenSession
            | Command::SaveSession
            | Command::SaveSessionTo(_)
            | Command::OpenLesson(_)
            | Command::Quit => self.apply_file_command(ctx, command),
            Command::ShowFigure(index) => self.show_figure(index),
            Command::UnwrapMenu => {
                self.open_pointer_menu(ctx, super::unwrap_menu::PointerMenu::Unwrap)
            }
            Command::SeamMenu => {
                self.open_pointer_menu(ctx, super::unwrap_menu::PointerMenu::Seams)
            }
            Command::AlignMenu => {
                self.open_pointer_menu(ctx, super::unwrap_menu::PointerMenu::Align)
            }
            Command::Undo
            | Command::Redo
            | Command::SetMethod(_)
            | Command::SetIterative(_)
            | Command::SetBoundary(_)
            | Command::SetSpacing(_)
            | Command::SetPacking(_)
            | Command::SeamsFromSharp(_)
            | Command::ClearSeams
            | Command::CutToDisk
            | Command::SegmentCharts
            | Command::ClearPins
            | Command::ToggleSeam(_)
            | Command::PaintSeams { .. }
            | Command::TogglePin(_)
            | Command::TransformIslands(_)
            | Command::PackIslands
            | Command::UseFileUvs
            | Command::StitchIslands
            | Command::AverageIslandScale
            | Command::SplitSelection
            | Command::Unwrap(_)
            | Command::EditSeams(_)
            | Command::PinSelected(_)
            | Command::Align(_) => self.apply_edit(command),
            Command::SelectAll
            | Command::SelectNone
            | Command::SelectInvert
            | Command::SelectLinked
            | Command::BoxSelect
            | Command::SetSelectMode(_)
            | Command::GrowSelection
            | Command::ShrinkSelection
            | Command::StartTransform(_) => self.apply_selection_command(command),
            other => self.apply_view_command(other),
        }
    }

    /// Opening, saving, exporting and quitting.
    fn apply_file_command(&mut self, ctx: &egui::Context, command: Command) {
        let asks_first = matches!(
            command,
            Command::Open | Command::OpenSession | Command::OpenLesson(_) | Command::Quit
        );
        if asks_first && self.is_dirty() && !self.quitting {
            self.confirm = Some(Confirm { then: command });
            return;
        }
        match command {
            Command::Open => {
                let dialog = rfd::FileDialog::new().add_filter("Meshes", &["obj", "gltf", "glb"]);
                self.pick(PathPurpose::Open, || dialog.pick_file());
            }
            Command::OpenSession => {
                let dialog = rfd::FileDialog::new().add_filter("uvlab session", &["uvlab"]);
                self.pick(PathPurpose::Open, || dialog.pick_file());
            }
            Command::OpenPath(path) => self.open(&path),
            Command::OpenLesson(name) => self.open_lesson(name),
            Command::Save => match self.document.path.clone() {
                // Saving over the mesh that was opened asks once per document.
                Some(path)
                    if self.document.is_source(&path) && !self.document.overwrite_confirmed =>
                {
                    self.confirm_overwrite = true;
                }
                Some(path) => self.save(&path),
                None => self.apply_file_command(ctx, Command::SaveAs),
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
                let dialog = rfd::FileDialog::new()
                    .add_filter("OBJ", &["obj"])
                    .add_filter("glTF", &["gltf", "glb"])
                    .set_file_name(suggested_name(&self.document, "obj"));
                self.pick(PathPurpose::SaveMesh, || dialog.save_file());
            }
            Command::SaveTo(path) => self.save(&path),
            Command::ExportLayoutPng => {
                let dialog = rfd::FileDialog::new()
                    .add_filter("PNG", &["png"])
                    .set_file_name(suggested_name(&self.document, "png"));
                self.pick(PathPurpose::ExportPng, || dialog.save_file());
            }
            Command::ExportPngTo(path) => match self.export_layout_png(&path, 2048) {
                Ok(()) => self.status = format!("Wrote {}", path.display()),
                Err(error) => self.error = Some(error),
            },
            Command::SaveSession => {
                let dialog = rfd::FileDialog::new()
                    .add_filter("uvlab session", &["uvlab"])
                    .set_file_name(suggested_name(&self.document, "uvlab"));
                self.pick(PathPurpose::SaveSession, || dialog.save_file());
            }
            Command::SaveSessionTo(path) => self.save_session(&path),
            Command::Quit => {
                self.quitting = true;
                self.remove_recovery();
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
            _ => unreachable!("only file commands are sent here"),
        }
    }

    /// Runs a file dialog and sends its path on. A dialog that returns nothing at once never
    /// showed (no desktop portal, no GTK): then the app asks for the path itself.
    fn pick(&mut self, purpose: PathPurpose, dialog: impl FnOnce() -> Option<PathBuf>) {
        let start = std::time::Instant::now();
        match dialog() {
            Some(path) => self.send(purpose.command(path)),
            None if start.elapsed() < NO_DIALOG_SHOWN => {
                self.path_prompt = Some(PathPrompt {
                    purpose,
                    text: String::new(),
                });
            }
            None => {}
        }
    }

    /// Edits of the state undo restores: method, options, seams, pins.
    fn apply_edit(&mut self, command: Command) {
        let reach = EditReach::of(&command);
        match command {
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
            Command::SetIterative(iterative) => self.settings.iterative = iterative,
            Command::SetBoundary(shape) => self.settings.boundary = shape,
            Command::SetSpacing(spacing) => self.settings.spacing = spacing,
            Command::SetPacking(pack) => self.settings.pack = pack.then(Default::default),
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
            Command::SegmentCharts => {
                // A segmentation cuts the whole mesh anew: no face keeps its UVs, and no island
                // its place (a move names a face, whose new chart it would drag along, over
                // the others and out of the square).
                self.settings.seams = SeamChoice::Charts(Segmentation {
                    min_hull_fill: self.hull_fill,
                    ..Segmentation::with_budget(self.distortion_budget)
                });
                self.settings.kept = Default::default();
                self.settings.moves.clear();
            }
            Command::ClearPins => self.settings.pins.clear(),
            Command::ToggleSeam(edge) => self.toggle_seam(edge),
            Command::PaintSeams { from, to, erase } => self.paint_seams(from, to, erase),
            Command::TogglePin(vertex) => self.toggle_pin(vertex),
            Command::TransformIslands(t) => self.transform_islands(t),
            Command::PackIslands => self.pack_islands(),
            Command::UseFileUvs => self.use_file_uvs(),
            Command::StitchIslands => self.stitch_islands(),
            Command::AverageIslandScale => self.average_island_scale(),
            Command::SplitSelection => self.split_selection(),
            Command::Unwrap(method) => self.unwrap_with(method),
            Command::EditSeams(edit) => self.edit_seams(edit),
            Command::PinSelected(pin) => self.pin_selected_vertices(pin),
            Command::Align(kind) => self.align(kind),
            _ => unreachable!("only edits are sent here"),
        }
        match reach {
            EditReach::SomeIslands => self.hold_untouched_islands(),
            EditReach::EveryIsland => self.drop_held_islands(),
            EditReach::Placement => {}
        }
    }

    /// How the views look and which tool is active: not undone.
    fn apply_view_command(&mut self, command: Command) {
        // Colours come from the look: a look change rebuilds them (cheap next to a solve); the
        // camera, the split and the tool need no rebuild.
        let look_changed = !matches!(
            command,
            Command::FrameAll
                | Command::ResetSplit
                | Command::SetTool(_)
                | Command::SetSharpAngle(_)
                | Command::SetDistortionBudget(_)
                | Command::SetHullFill(_)
                | Command::StopIterating
                | Command::Brush(_)
                | Command::ScrubTo(..)
                | Command::SetTissot(_)
        );
        match command {
            Command::StopIterating => self.worker.stop_iterating(),
            Command::CancelSolve => self.cancel_solve(),
            Command::SetShading(shading) => self.look.shading = shading,
            Command::SetMeasure(measure) => {
                self.look.measure = measure;
                self.look.shading = Shading::Heatmap;
            }
            Command::SetPatternScale(scale) => self.look.pattern_scale = scale,
            Command::SetPatternColors(colors) => self.look.pattern_colors = colors,
            Command::SetOverlays(overlays) => self.look.overlays = overlays,
            Command::SetFixedRange(range) => self.look.fixed_range = range,
            Command::ToggleWireframe => {
                self.look.overlays.wireframe = !self.look.overlays.wireframe;
            }
            Command::FrameAll => {
                // Framing moves the target and distance; the angle the user chose stays.
                let framed = camera_for(&self.document.mesh);
                self.camera.target = framed.target;
                self.camera.distance = framed.distance;
                self.uv_auto_frame = true;
            }
            Command::ResetSplit => self.reset_split = true,
            Command::SetTool(tool) => self.tool = tool,
            Command::SetLiveUnwrap(live) => self.unwrapping.live = live,
            Command::SetSharpAngle(angle) => self.sharp_angle = angle,
            Command::SetDistortionBudget(budget) => self.distortion_budget = budget,
            Command::SetHullFill(fill) => self.hull_fill = fill,
            Command::Brush(range) => self.set_brush(range),
            Command::SetTissot(options) => {
                self.look.tissot = options;
                self.rebuild_tissot();
            }
            Command::KeepAsA => self.keep_as_a(),
            Command::StopComparing => self.comparison = None,
            Command::ScrubTo(index, playing) => self.show_iterate(index, playing),
            _ => unreachable!("only view commands are sent here"),
        }
        if look_changed {
            self.scene_stale = true;
        }
    }

    pub(super) fn handle_shortcuts(&mut self, ctx: &egui::Context) {
        // A transform in progress takes every key.
        if self.islands.transform.is_some() {
            self.update_transform(ctx);
            return;
        }
        // G, R, S and Ctrl+M act on the selected islands with the pointer over the UV panel;
        // elsewhere S stays the seam brush.
        let over_uv = ctx
            .input(|i| i.pointer.hover_pos())
            .is_some_and(|p| self.view_rects.is_some_and(|(_, uv, _)| uv.contains(p)));
        let island_keys = over_uv && self.islands.any_selected() && !ctx.text_edit_focused();
        for command in Command::with_shortcuts() {
            if let (Command::StartTransform(_), Some(shortcut)) =
                (&command, self.keymap.shortcut(&command))
                && island_keys
                && ctx.input_mut(|i| Command::consume_exact(i, &shortcut))
            {
                self.pending.push(command);
            }
        }
        for command in Command::with_shortcuts() {
            if matches!(command, Command::StartTransform(_)) {
                continue;
            }
            if let Some(shortcut) = self.keymap.shortcut(&command) {
                // No shortcut while a text field has the focus: its keys are the field's
                // (typing a budget's "1.2" switched the selection mode, Ctrl+A selected every
                // island instead of the text).
                if ctx.text_edit_focused() {
                    continue;
                }
                // Esc stops a running method, and is left to menus and popups otherwise.
                if command == Command::StopIterating && !self.worker.busy {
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
}
