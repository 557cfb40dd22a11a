//! Unwrap selected (U) and live unwrap, with the menus that open at the pointer: U's methods,
//! Ctrl+E's seam edits and Shift+W's alignments.
//!
//! - **Unwrap selected**: the selected faces are unwrapped with the method picked, and every
//!   other face keeps its UVs byte for byte, its islands held where they are
//!   (`unwrap::kept_uvs`); the unwrapped faces are packed around them. With nothing (or
//!   everything) selected, the whole mesh is unwrapped with that method.
//! - **Use the file's UVs**: the same with nothing selected, on the UVs the file came with.
//! - **Live unwrap** (on by default): every seam or pin edit is solved at once; the worker
//!   keeps the charts of the last solve, so only the charts the edit touched are solved
//!   again. Off, seam and pin edits are drawn (seams marked but not yet cut, in the seam
//!   colour) and wait for U.

use super::edge_selection::SeamEdit;
use super::{Command, UvlabApp};
use crate::unwrap::{Method, Settings};

/// The menus that open at the pointer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointerMenu {
    Unwrap,
    Seams,
    Align,
}

/// Live unwrap, and a menu open at the pointer.
#[derive(Clone, Debug)]
pub struct Unwrapping {
    /// Seam and pin edits are solved at once.
    pub live: bool,
    /// U was chosen: the next request goes out even if only seams or pins changed.
    pub now: bool,
    /// The settings whose seam or pin edits wait for U, as last drawn.
    waiting_for: Option<Settings>,
    pub menu: Option<(PointerMenu, egui::Pos2)>,
}

impl Default for Unwrapping {
    fn default() -> Self {
        Self {
            live: true,
            now: false,
            waiting_for: None,
            menu: None,
        }
    }
}

impl UvlabApp {
    /// Whether the request for the settings now waits for U: live unwrap is off and only the
    /// seams or pins changed since the last request.
    pub(super) fn held_back(&mut self) -> bool {
        if self.unwrapping.live || std::mem::take(&mut self.unwrapping.now) {
            self.unwrapping.waiting_for = None;
            return false;
        }
        // Still waiting for the same edits: nothing to compare or draw again.
        if self.unwrapping.waiting_for.as_ref() == Some(&self.settings) {
            return true;
        }
        let Some(requested) = &self.requested else {
            return false;
        };
        let same_but_seams_and_pins = Settings {
            seams: requested.seams.clone(),
            pins: requested.pins.clone(),
            ..self.settings.clone()
        } == *requested;
        if same_but_seams_and_pins {
            self.status = "Live unwrap is off: the seams and pins wait for U (Unwrap).".into();
            // The marked seams are drawn from the settings: each edit draws them anew.
            self.scene_stale = true;
        }
        self.unwrapping.waiting_for = same_but_seams_and_pins.then(|| self.settings.clone());
        same_but_seams_and_pins
    }

    /// U with `method`: the selected faces (all, with none selected) unwrapped again.
    pub(super) fn unwrap_with(&mut self, method: Method) {
        let faces = self.document.mesh.face_count();
        let count = self.islands.selected.iter().filter(|&&s| s).count();
        self.unwrapping.now = true;
        if count == 0 || count >= faces {
            self.settings.method = method;
            self.settings.kept = Default::default();
            self.settings.moves.clear();
            self.status = format!("Unwrapped every face with {}.", method.label());
            return;
        }
        let seams = self.editable_seams().clone();
        let Some(outcome) = &self.outcome else { return };
        let asked = Settings {
            method,
            ..self.settings.clone()
        };
        let (mesh, topology) = (&self.document.mesh, &self.document.topology);
        let selected = &self.islands.selected;
        self.settings = crate::unwrap::kept_uvs::unwrap_selected(
            mesh,
            topology,
            &asked,
            &outcome.layout,
            &seams,
            selected,
        );
        self.status = format!(
            "Unwrapped {count} selected faces with {}; the rest kept as they were.",
            method.label()
        );
    }

    /// Edit → Use the file's UVs: the opened file's UVs kept byte for byte, its seams the
    /// layout's own, each island held where it lies (Ctrl+P then packs them, shapes kept).
    pub(super) fn use_file_uvs(&mut self) {
        let Some(uvs) = self.document.file_uvs.clone() else {
            self.status =
                "The file has no UVs to use (every face corner needs one: vt in OBJ, TEXCOORD_0 in glTF).".into();
            return;
        };
        let (mesh, topology) = (&self.document.mesh, &self.document.topology);
        let layout = crate::mesh::UvLayout::from_corner_uvs(mesh, topology, uvs);
        let seams = layout.seam_edges(mesh, topology);
        let nothing = vec![false; mesh.face_count()];
        self.settings = crate::unwrap::kept_uvs::unwrap_selected(
            mesh,
            topology,
            &self.settings,
            &layout,
            &seams,
            &nothing,
        );
        self.unwrapping.now = true;
        self.status = format!(
            "Kept the file's UVs: {} islands where the file has them (Ctrl+P packs them).",
            layout.chart_count
        );
    }

    /// The menu open at the pointer, if any: U's methods or Ctrl+E's seam edits.
    pub(super) fn pointer_menu(&mut self, ctx: &egui::Context) {
        let Some((menu, at)) = self.unwrapping.menu else {
            return;
        };
        let mut chosen = None;
        let area = egui::Area::new(egui::Id::unique("pointer menu"))
            .order(egui::Order::Foreground)
            .fixed_pos(at)
            .show(ctx, |ui| {
                egui::Frame::menu(ui.style()).show(ui, |ui| {
                    ui.set_min_width(MENU_WIDTH);
                    menu_entries(ui, menu, &mut chosen)
                })
            });
        let clicked_outside = ctx.input(|i| i.pointer.any_pressed())
            && !ctx
                .input(|i| i.pointer.interact_pos())
                .is_some_and(|p| area.response.rect.contains(p));
        let escaped = ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::Escape));
        if chosen.is_some() || clicked_outside || escaped {
            self.unwrapping.menu = None;
        }
        if let Some(command) = chosen {
            self.send(command);
        }
    }

    /// Opens `menu` at the pointer (or the middle of the window).
    pub(super) fn open_pointer_menu(&mut self, ctx: &egui::Context, menu: PointerMenu) {
        let at = ctx
            .input(|i| i.pointer.hover_pos())
            .unwrap_or_else(|| ctx.content_rect().center());
        self.unwrapping.menu = Some((menu, at));
    }
}

/// Wide enough that no entry wraps.
const MENU_WIDTH: f32 = 230.0;

/// The entries of the menu at the pointer; the one clicked goes to `chosen`.
fn menu_entries(ui: &mut egui::Ui, menu: PointerMenu, chosen: &mut Option<Command>) {
    match menu {
        PointerMenu::Unwrap => {
            ui.strong("Unwrap selected with");
            for method in Method::ALL {
                if ui.button(method.label()).clicked() {
                    *chosen = Some(Command::Unwrap(method));
                }
            }
        }
        PointerMenu::Align => {
            ui.strong("Align");
            for kind in super::align::AlignKind::ALL {
                if ui.button(kind.label()).clicked() {
                    *chosen = Some(Command::Align(kind));
                }
            }
        }
        PointerMenu::Seams => {
            ui.strong("Seams");
            for edit in SeamEdit::ALL {
                if ui.button(edit.label()).clicked() {
                    *chosen = Some(Command::EditSeams(edit));
                }
            }
        }
    }
}

/// The Edit menu's entries for unwrapping and seams: U's methods, live unwrap, Ctrl+E's edits.
pub(super) fn unwrap_entries(ui: &mut egui::Ui, app: &mut UvlabApp) {
    let ctx = ui.ctx().clone();
    let shortcut = |app: &UvlabApp, command: &Command| {
        app.keymap
            .shortcut(command)
            .map(|s| ctx.format_shortcut(&s))
            .unwrap_or_default()
    };
    let unwrap_key = shortcut(app, &Command::UnwrapMenu);
    ui.menu_button(format!("Unwrap selected  {unwrap_key}"), |ui| {
        for method in Method::ALL {
            if ui.button(method.label()).clicked() {
                app.send(Command::Unwrap(method));
            }
        }
    });
    let mut live = app.unwrapping.live;
    if ui
        .checkbox(&mut live, "Live unwrap")
        .on_hover_text(
            "Solve every seam or pin edit at once (the charts it touched); off, they wait for U",
        )
        .changed()
    {
        app.send(Command::SetLiveUnwrap(live));
    }
    let align_key = shortcut(app, &Command::AlignMenu);
    ui.menu_button(format!("Align  {align_key}"), |ui| {
        for kind in super::align::AlignKind::ALL {
            super::menus::command_button(ui, app, Command::Align(kind));
        }
    });
    let seam_key = shortcut(app, &Command::SeamMenu);
    ui.menu_button(format!("Seams  {seam_key}"), |ui| {
        for edit in SeamEdit::ALL {
            super::menus::command_button(ui, app, Command::EditSeams(edit));
        }
    });
}
