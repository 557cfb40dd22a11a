//! Sessions in the editor: open and save `.uvlab` files, and the recovery file: the session is
//! autosaved a few seconds after every change, removed on a clean exit, and offered back on
//! the next start when it is still there (after a crash or a kill).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use super::{Document, UvlabApp};
use crate::unwrap::session::{self, SessionView};

/// How long the edit state must rest before it is autosaved.
pub const AUTOSAVE_DELAY: Duration = Duration::from_secs(3);

/// uvlab's state folder: `$XDG_STATE_HOME/uvlab`, else `~/.local/state/uvlab`.
fn state_folder() -> Option<PathBuf> {
    let state = std::env::var_os("XDG_STATE_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/state")))?;
    Some(state.join("uvlab"))
}

/// The file named by `variable` if it is set, else `name` in the state folder.
fn state_file(variable: &str, name: &str) -> Option<PathBuf> {
    match std::env::var_os(variable) {
        Some(path) => Some(PathBuf::from(path)),
        None => Some(state_folder()?.join(name)),
    }
}

/// The recovery file: `$UVLAB_RECOVERY` if set, else `recovery.uvlab` in the state folder.
pub fn default_recovery_path() -> Option<PathBuf> {
    state_file("UVLAB_RECOVERY", "recovery.uvlab")
}

/// The list of recent files: `$UVLAB_RECENT` if set, else `recent.txt` in the state folder.
pub fn default_recent_path() -> Option<PathBuf> {
    state_file("UVLAB_RECENT", "recent.txt")
}

/// How many recent files are kept.
pub const RECENT_FILES: usize = 8;

/// Autosave bookkeeping.
#[derive(Default)]
pub struct Autosave {
    pub path: Option<PathBuf>,
    /// The settings last written (or loaded), and when the current ones started to differ.
    written: Option<crate::unwrap::Settings>,
    changed_at: Option<Instant>,
    /// A recovery file found at start, waiting for the user's answer.
    pub offered: Option<PathBuf>,
    /// The mesh that offered file names.
    offered_mesh: Option<String>,
}

impl UvlabApp {
    /// Keeps the recent-files list in `path` (one path a line), reading what is there.
    /// The keymap from `path` (none there: Blender's defaults); what was wrong with the
    /// file is shown once, and the rest of it applies.
    pub fn with_keymap_file(mut self, path: Option<PathBuf>) -> Self {
        if let Some(path) = path {
            let (keymap, problems) = super::keymap::Keymap::load(&path);
            self.keymap = keymap;
            if !problems.is_empty() {
                self.error = Some(problems.join("\n"));
            }
        }
        self
    }

    pub fn with_recent_file(mut self, path: Option<PathBuf>) -> Self {
        if let Some(text) = path
            .as_deref()
            .and_then(|p| crate::io::read_text_capped(p, 1 << 20).ok())
        {
            self.recent = text
                .lines()
                .filter(|l| !l.trim().is_empty())
                .map(PathBuf::from)
                .take(RECENT_FILES)
                .collect();
        }
        self.recent_file = path;
        self
    }

    /// Puts `path` first in the recent files, and writes the list.
    pub fn remember_recent(&mut self, path: &Path) {
        let path = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
        let path = crate::io::normalized_path(&path);
        self.recent.retain(|p| *p != path);
        self.recent.insert(0, path);
        self.recent.truncate(RECENT_FILES);
        if let Some(file) = &self.recent_file {
            let text: String = self
                .recent
                .iter()
                .map(|p| format!("{}\n", p.display()))
                .collect();
            if let Some(folder) = file.parent() {
                let _ = std::fs::create_dir_all(folder);
            }
            // Losing the list is no loss of work: a failed write is not worth a dialog.
            let _ = crate::io::write_atomically(file, text.as_bytes());
        }
    }

    /// Keeps a recovery file at `path`; a file already there is offered for restoring.
    pub fn with_recovery(mut self, path: Option<PathBuf>) -> Self {
        self.autosave.offered = path.as_ref().filter(|p| p.exists()).cloned();
        self.autosave.offered_mesh = self
            .autosave
            .offered
            .as_deref()
            .and_then(Self::mesh_named_by);
        self.autosave.path = path;
        self.autosave.written = Some(self.settings.clone());
        self
    }

    fn view_state(&self) -> SessionView {
        SessionView {
            target: self.camera.target.to_array(),
            distance: self.camera.distance,
            yaw: self.camera.yaw,
            pitch: self.camera.pitch,
            uv_center: self.uv_camera.center.to_array(),
            uv_half_height: self.uv_camera.half_height,
            shading: Some(crate::choice::Choice::name(self.look.shading).to_string()),
            measure: Some(self.look.measure),
            fixed_range: self.look.fixed_range.map(|(low, high)| [low, high]),
            pattern_scale: Some(self.look.pattern_scale),
        }
    }

    pub fn session_file(&self, session_path: &Path) -> session::SessionFile {
        session::describe(
            session_path,
            self.document.path.as_deref(),
            &self.settings,
            &self.document.mesh,
            &self.document.topology,
            Some(self.view_state()),
        )
    }

    pub fn save_session(&mut self, path: &Path) {
        match session::save(path, &self.session_file(path)) {
            Ok(()) => {
                self.saved_settings = Some(self.settings.clone());
                self.status = format!("Saved session {}", path.display());
            }
            Err(error) => self.error = Some(format!("{error}\n\nNothing was overwritten.")),
        }
    }

    /// Opens a session: its mesh, seams, pins, method, options and view. On failure the open
    /// document stays.
    pub fn open_session(&mut self, path: &Path) {
        let loaded = match session::load(path) {
            Ok(loaded) => loaded,
            Err(error) => {
                self.error = Some(format!("{error}\n\nThe open document is unchanged."));
                return;
            }
        };
        let name = loaded
            .mesh_path
            .as_ref()
            .map(|p| crate::io::normalized_path(p).display().to_string())
            .unwrap_or_else(|| super::DEFAULT_MESH_NAME.to_string());
        self.replace_document(Document::new(
            name,
            loaded.mesh_path.clone(),
            loaded.surface,
        ));
        self.settings = loaded.settings;
        self.saved_settings = Some(self.settings.clone());
        if let Some(view) = &loaded.view {
            self.apply_saved_look(view);
        }
        if let Some(view) = loaded.view.filter(|v| v.distance > 0.0) {
            self.camera.target = glam::Vec3::from_array(view.target);
            self.camera.distance = view.distance;
            self.camera.yaw = view.yaw;
            self.camera.pitch = view.pitch;
            if view.uv_half_height > 0.0 {
                self.uv_camera.center = glam::Vec2::from_array(view.uv_center);
                self.uv_camera.half_height = view.uv_half_height;
                self.uv_auto_frame = false;
            }
        }
        self.status = format!("Opened session {}", path.display());
        if let Some(warning) = loaded.mesh_changed {
            self.error = Some(warning);
        }
        self.request_solve_if_changed();
    }

    /// The shading, measure, range and pattern scale a session saved (what it left out stays).
    fn apply_saved_look(&mut self, view: &SessionView) {
        if let Some(shading) = view.shading.as_deref().and_then(|s| s.parse().ok()) {
            self.look.shading = shading;
        }
        if let Some(measure) = view.measure {
            self.look.measure = measure;
        }
        self.look.fixed_range = view
            .fixed_range
            .filter(|[low, high]| low.is_finite() && high.is_finite() && low < high)
            .map(|[low, high]| (low, high));
        if let Some(scale) = view.pattern_scale.filter(|s| s.is_finite() && *s > 0.0) {
            self.look.pattern_scale = scale;
        }
        self.scene_stale = true;
    }

    /// Writes the recovery file once the edit state has rested for [`AUTOSAVE_DELAY`].
    pub(super) fn autosave(&mut self, ctx: &egui::Context) {
        let Some(path) = self.autosave.path.clone() else {
            return;
        };
        if self.autosave.offered.is_some() || self.autosave.written.as_ref() == Some(&self.settings)
        {
            self.autosave.changed_at = None;
            return;
        }
        let since = *self.autosave.changed_at.get_or_insert_with(Instant::now);
        if since.elapsed() < AUTOSAVE_DELAY {
            ctx.request_repaint_after(AUTOSAVE_DELAY - since.elapsed());
            return;
        }
        if let Some(dir) = path.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        let file = self.session_file(&path);
        match session::save(&path, &file) {
            Ok(()) => self.autosave.written = Some(self.settings.clone()),
            Err(error) => self.status = format!("Autosave failed: {error}"),
        }
        self.autosave.changed_at = None;
    }

    /// Writes the recovery file now (tests, and nothing else: the app waits for a pause).
    pub fn autosave_now(&mut self) {
        if let Some(path) = self.autosave.path.clone() {
            let _ = session::save(&path, &self.session_file(&path));
            self.autosave.written = Some(self.settings.clone());
        }
    }

    pub fn recovery_offered(&self) -> Option<&Path> {
        self.autosave.offered.as_deref()
    }

    /// The mesh the offered recovery file would restore, as the prompt names it (read once,
    /// when the file is offered, not on every frame the prompt is drawn).
    pub fn recovery_mesh_name(&self) -> Option<&str> {
        self.autosave.offered_mesh.as_deref()
    }

    /// The mesh the recovery file at `path` names.
    fn mesh_named_by(path: &Path) -> Option<String> {
        let text = crate::io::read_text_capped(path, session::MAX_SESSION_BYTES).ok()?;
        let file = session::parse(&text).ok()?;
        Some(if file.mesh == session::BUILTIN_MESH {
            super::DEFAULT_MESH_NAME.to_string()
        } else {
            let base = path.parent().unwrap_or(Path::new("."));
            crate::io::normalized_path(&base.join(&file.mesh))
                .display()
                .to_string()
        })
    }

    /// The user's answer to the recovery question.
    pub fn answer_recovery(&mut self, restore: bool) {
        let Some(path) = self.autosave.offered.take() else {
            return;
        };
        if restore {
            self.open_session(&path);
            // Restored work is unsaved work.
            self.saved_settings = None;
            self.status = "Restored the work of the last session.".into();
        }
        self.autosave.written = None;
    }

    /// A clean exit: nothing to recover.
    pub fn remove_recovery(&mut self) {
        if let Some(path) = &self.autosave.path {
            let _ = std::fs::remove_file(path);
        }
    }
}
