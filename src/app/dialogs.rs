//! The dialogs: errors, unsaved work, saving over the opened mesh, crash recovery, and the
//! list of shortcuts; and the in-app path field where no file dialog could be shown.

use std::path::PathBuf;

use super::{Command, Confirm, UvlabApp};

pub fn dialogs(ctx: &egui::Context, app: &mut UvlabApp) {
    error_window(ctx, app);
    unsaved_work(ctx, app);
    overwrite_question(ctx, app);
    recovery_offer(ctx, app);
    shortcuts_window(ctx, app);
    path_field(ctx, app);
    super::lessons_window::lesson_window(ctx, app);
}

/// Where no file dialog could open: say so, and take a typed path.
fn path_field(ctx: &egui::Context, app: &mut UvlabApp) {
    let Some(prompt) = app.path_prompt.as_mut() else {
        return;
    };
    let mut send = None;
    let mut close = false;
    egui::Window::new(prompt.purpose.title())
        .collapsible(false)
        .show(ctx, |ui| {
            ui.label(
                "No file dialog could be shown (no desktop portal or GTK found). Type the \
                 file's path:",
            );
            let field = ui.add(
                egui::TextEdit::singleline(&mut prompt.text)
                    .hint_text("/path/to/file")
                    .desired_width(360.0),
            );
            let entered = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            ui.horizontal(|ui| {
                let ok = ui.button("OK").clicked();
                if (ok || entered) && !prompt.text.trim().is_empty() {
                    send = Some(prompt.purpose.command(prompt.text.trim().into()));
                }
                close |= ui.button("Cancel").clicked();
            });
        });
    if let Some(command) = send {
        app.send(command);
        close = true;
    }
    if close {
        app.path_prompt = None;
    }
}

fn error_window(ctx: &egui::Context, app: &mut UvlabApp) {
    if let Some(error) = app.error.clone() {
        let mut open = true;
        egui::Window::new("Error")
            .collapsible(false)
            .open(&mut open)
            .show(ctx, |ui| {
                ui.label(error);
                if ui.button("OK").clicked() {
                    app.error = None;
                }
            });
        if !open {
            app.error = None;
        }
    }
}

fn unsaved_work(ctx: &egui::Context, app: &mut UvlabApp) {
    if let Some(Confirm { then }) = &app.confirm {
        let then = then.clone();
        let modal = egui::Modal::new(egui::Id::unique("unsaved")).show(ctx, |ui| {
            ui.heading("Unsaved changes");
            ui.label("The layout has changed since it was last saved.");
            ui.horizontal(|ui| {
                if ui.button("Discard and continue").clicked() {
                    app.confirm = None;
                    app.saved_settings = Some(app.settings.clone());
                    app.send(then.clone());
                }
                if ui.button("Cancel").clicked() {
                    app.confirm = None;
                }
            });
        });
        if modal.should_close() {
            app.confirm = None;
        }
    }
}

fn overwrite_question(ctx: &egui::Context, app: &mut UvlabApp) {
    if app.confirm_overwrite {
        let name = app
            .document
            .path
            .as_deref()
            .map(|p| crate::io::normalized_path(p).display().to_string())
            .unwrap_or_default();
        egui::Modal::new(egui::Id::unique("overwrite")).show(ctx, |ui| {
            ui.heading("Save over the opened mesh?");
            ui.label(format!(
                "This writes the layout into {name}. The first time, the original is kept \
                 beside it as a .orig copy."
            ));
            ui.horizontal(|ui| {
                if ui.button("Overwrite").clicked() {
                    app.send(Command::SaveOverSource);
                }
                if ui.button("Save as…").clicked() {
                    app.confirm_overwrite = false;
                    app.send(Command::SaveAs);
                }
                if ui.button("Cancel").clicked() {
                    app.confirm_overwrite = false;
                }
            });
        });
    }
}

fn recovery_offer(ctx: &egui::Context, app: &mut UvlabApp) {
    if let Some(path) = app.recovery_offered().map(|p| p.to_path_buf()) {
        let when = std::fs::metadata(&path)
            .and_then(|m| m.modified())
            .ok()
            .and_then(|t| t.elapsed().ok())
            .map(|d| match d.as_secs() / 60 {
                0 => " less than a minute ago".to_string(),
                1 => " a minute ago".to_string(),
                m => format!(" {m} minutes ago"),
            })
            .unwrap_or_default();
        let mesh = app
            .recovery_mesh_name()
            .unwrap_or("an unknown mesh")
            .to_string();
        egui::Modal::new(egui::Id::unique("recovery")).show(ctx, |ui| {
            ui.heading("Restore unsaved work?");
            ui.label(format!(
                "uvlab did not close cleanly. Its work on {mesh} was saved{when} in {}.",
                crate::io::normalized_path(&path).display()
            ));
            ui.horizontal(|ui| {
                if ui.button("Restore").clicked() {
                    app.answer_recovery(true);
                }
                if ui.button("Discard").clicked() {
                    app.answer_recovery(false);
                }
            });
        });
    }
}

fn shortcuts_window(ctx: &egui::Context, app: &mut UvlabApp) {
    if app.show_help {
        let mut open = true;
        egui::Window::new("Keyboard shortcuts")
            .open(&mut open)
            .show(ctx, |ui| {
                egui::Grid::new("shortcuts").show(ui, |ui| {
                    for command in Command::with_shortcuts() {
                        if let Some(shortcut) = app.keymap.shortcut(&command) {
                            ui.label(command.label());
                            ui.label(ctx.format_shortcut(&shortcut));
                            ui.end_row();
                        }
                    }
                    ui.label("Orbit / pan / zoom (3D)");
                    ui.label("drag / right-drag or shift-drag / scroll");
                    ui.end_row();
                    ui.label("Pan / zoom (UV)");
                    ui.label("drag / scroll");
                    ui.end_row();
                });
                if let Some(path) = &app.keymap.path {
                    ui.label(format!(
                        "Rebind keys in {} (see the README)",
                        path.display()
                    ));
                }
            });
        app.show_help = open;
    }
}

/// What a typed path is for, when no file dialog could be shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathPurpose {
    Open,
    SaveMesh,
    ExportPng,
    SaveSession,
}

impl PathPurpose {
    /// The command that does it with `path`.
    pub fn command(self, path: PathBuf) -> Command {
        match self {
            PathPurpose::Open => Command::OpenPath(path),
            PathPurpose::SaveMesh => Command::SaveTo(path),
            PathPurpose::ExportPng => Command::ExportPngTo(path),
            PathPurpose::SaveSession => Command::SaveSessionTo(path),
        }
    }

    pub fn title(self) -> &'static str {
        match self {
            PathPurpose::Open => "Open a mesh or session",
            PathPurpose::SaveMesh => "Save the mesh with its UVs",
            PathPurpose::ExportPng => "Export the UV layout as PNG",
            PathPurpose::SaveSession => "Save the session",
        }
    }
}

/// The in-app path field shown where no file dialog could open.
#[derive(Clone, Debug, PartialEq)]
pub struct PathPrompt {
    pub purpose: PathPurpose,
    pub text: String,
}
