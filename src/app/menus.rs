//! The menu bar and the status bar. Every entry is a [`Command`], with its shortcut shown.

use super::face_selection::SelectMode;
use super::island_transform::TransformKind;
use super::{Command, UvlabApp};
use crate::render::Shading;
use crate::unwrap::pipeline::Stage;

/// A menu entry that sends `command`, with its shortcut shown.
pub(super) fn command_button(ui: &mut egui::Ui, app: &mut UvlabApp, command: Command) {
    let mut button = egui::Button::new(command.label());
    if let Some(shortcut) = app.keymap.shortcut(&command) {
        button = button.shortcut_text(ui.ctx().format_shortcut(&shortcut));
    }
    if ui.add(button).clicked() {
        app.send(command);
    }
}

/// A row with a slider of `value` over `range`, with its tooltip: the new value, if the user
/// moved it.
pub(super) fn slider_row(
    ui: &mut egui::Ui,
    value: f64,
    range: std::ops::RangeInclusive<f64>,
    decimals: usize,
    text: &str,
    tip: &str,
) -> Option<f64> {
    let mut value = value;
    let slider = egui::Slider::new(&mut value, range)
        .max_decimals(decimals)
        .text(text);
    ui.horizontal(|ui| ui.add(slider).on_hover_text(tip).changed())
        .inner
        .then_some(value)
}

pub fn menu_bar(ui: &mut egui::Ui, app: &mut UvlabApp) {
    egui::MenuBar::new().ui(ui, |ui| {
        ui.menu_button("File", |ui| {
            command_button(ui, app, Command::Open);
            ui.menu_button("Open recent", |ui| {
                if app.recent.is_empty() {
                    ui.label("No recent files");
                }
                for path in app.recent.clone() {
                    command_button(ui, app, Command::OpenPath(path));
                }
            });
            command_button(ui, app, Command::Save);
            command_button(ui, app, Command::SaveAs);
            command_button(ui, app, Command::ExportLayoutPng);
            ui.separator();
            command_button(ui, app, Command::OpenSession);
            command_button(ui, app, Command::SaveSession);
            ui.separator();
            command_button(ui, app, Command::Quit);
        });
        ui.menu_button("Edit", |ui| {
            command_button(ui, app, Command::Undo);
            command_button(ui, app, Command::Redo);
            ui.separator();
            for command in [
                Command::SetSelectMode(SelectMode::Vertices),
                Command::SetSelectMode(SelectMode::Edges),
                Command::SetSelectMode(SelectMode::Faces),
                Command::SetSelectMode(SelectMode::Islands),
                Command::SelectAll,
                Command::SelectNone,
                Command::SelectInvert,
                Command::BoxSelect,
                Command::GrowSelection,
                Command::ShrinkSelection,
            ] {
                command_button(ui, app, command);
            }
            ui.separator();
            for kind in TransformKind::ALL {
                command_button(ui, app, Command::StartTransform(kind));
            }
            command_button(ui, app, Command::StitchIslands);
            command_button(ui, app, Command::SplitSelection);
            command_button(ui, app, Command::AverageIslandScale);
            command_button(ui, app, Command::PackIslands);
            let has_uvs = app.document.file_uvs.is_some();
            ui.add_enabled_ui(has_uvs, |ui| command_button(ui, app, Command::UseFileUvs));
            ui.separator();
            super::unwrap_menu::unwrap_entries(ui, app);
        });
        ui.menu_button("View", |ui| {
            command_button(ui, app, Command::FrameAll);
            command_button(ui, app, Command::ToggleWireframe);
            command_button(ui, app, Command::ResetSplit);
            ui.separator();
            command_button(ui, app, Command::KeepAsA);
            if app.comparison.is_some() {
                command_button(ui, app, Command::StopComparing);
            }
            ui.separator();
            for shading in Shading::ALL {
                command_button(ui, app, Command::SetShading(shading));
            }
        });
        ui.menu_button("Lessons", |ui| super::lessons_window::lessons_menu(ui, app));
        ui.menu_button("Help", |ui| {
            if ui.button("Keyboard shortcuts").clicked() {
                app.show_help = true;
            }
        });
    });
}

/// The status bar: the document on the right, drawn first so that a long status on the left is
/// cut short instead of running under it.
pub fn status_bar(ui: &mut egui::Ui, app: &mut UvlabApp) {
    ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
        let dirty = if app.is_dirty() { " (unsaved)" } else { "" };
        ui.label(format!(
            "{}{dirty}: {} vertices, {} faces",
            app.document.name,
            app.document.mesh.vertex_count(),
            app.document.mesh.face_count()
        ));
        ui.with_layout(egui::Layout::left_to_right(egui::Align::Center), |ui| {
            status_left(ui, app)
        });
    });
}

/// The solve's progress, the last message and the tool's hint.
fn status_left(ui: &mut egui::Ui, app: &mut UvlabApp) {
    if app.is_solving() {
        ui.add(egui::Spinner::new());
        let stage = app.worker.stage;
        let counting = stage.is_none_or(|s| s.solves_charts());
        match (&app.iterating, app.worker.charts_solved) {
            (Some(progress), _) => {
                ui.label(format!(
                    "{}: {}",
                    app.settings.method.label(),
                    progress.describe()
                ));
                command_button(ui, app, Command::StopIterating);
            }
            (None, Some(count)) if count.total > 1 && counting => {
                let fraction = count.done as f32 / count.total as f32;
                let round = match stage {
                    Some(Stage::Segmenting { round }) => format!("round {round}: "),
                    _ => String::new(),
                };
                let text = format!("{round}{} of {} charts solved", count.done, count.total);
                ui.add(
                    egui::ProgressBar::new(fraction)
                        .desired_width(240.0)
                        .text(text),
                );
            }
            (None, _) => {
                ui.label(stage.map_or("Solving…".to_string(), Stage::describe));
            }
        }
        command_button(ui, app, Command::CancelSolve);
    }
    ui.add(egui::Label::new(&app.status).truncate());
    if app.iterating.is_none() {
        ui.add(egui::Label::new(egui::RichText::new(app.tool.hint()).weak()).truncate());
    }
}
