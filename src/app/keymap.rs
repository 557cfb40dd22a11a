//! The keymap: Blender's defaults for every command with a shortcut ([`Command::default_shortcut`]),
//! rebindable in a settings file, `$UVLAB_KEYMAP` or `~/.config/uvlab/keymap.json`:
//!
//! ```json
//! {"grab": "G", "seam-brush": "E", "select-none": "Alt+A", "stitch": null}
//! ```
//!
//! Keys are the command names of [`Command::key_name`]; values are a key (egui's names: `A`,
//! `F1`, `Escape`, `Delete`…) after `Ctrl+`, `Shift+` and `Alt+` as wanted, or `null` to unbind.
//! A bad entry is named in one message and skipped; the rest of the file still applies.

use std::path::{Path, PathBuf};

use egui::{Key, KeyboardShortcut, Modifiers};

use super::Command;

/// Largest keymap file read.
const MAX_KEYMAP_BYTES: u64 = 1 << 20;

/// The shortcut of each command: the defaults, with the file's bindings over them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Keymap {
    /// Commands the file rebinds (`None`: unbound).
    overrides: Vec<(Command, Option<KeyboardShortcut>)>,
    /// Where it was read from.
    pub path: Option<PathBuf>,
}

impl Keymap {
    pub fn shortcut(&self, command: &Command) -> Option<KeyboardShortcut> {
        match self.overrides.iter().find(|(c, _)| c == command) {
            Some((_, shortcut)) => *shortcut,
            None => command.default_shortcut(),
        }
    }

    /// The keymap in `text`, and a message for each entry it skipped.
    pub fn parse(text: &str, path: &Path) -> (Keymap, Vec<String>) {
        let mut keymap = Keymap {
            overrides: Vec::new(),
            path: Some(path.to_path_buf()),
        };
        let entries: serde_json::Map<String, serde_json::Value> = match serde_json::from_str(text) {
            Ok(entries) => entries,
            Err(e) => {
                let message = format!(
                    "{}: not a keymap ({e}); it should be a JSON object such as {{\"grab\": \"G\"}}. The default keys apply.",
                    path.display()
                );
                return (keymap, vec![message]);
            }
        };
        let mut problems = Vec::new();
        for (name, value) in entries {
            let Some(command) = Command::with_shortcuts()
                .into_iter()
                .find(|c| c.key_name() == Some(name.as_str()))
            else {
                problems.push(format!(
                    "{}: \"{name}\" is not a command; the commands are {}",
                    path.display(),
                    command_names().join(", ")
                ));
                continue;
            };
            let shortcut = match &value {
                serde_json::Value::Null => None,
                serde_json::Value::String(text) => match parse_shortcut(text) {
                    Some(shortcut) => Some(shortcut),
                    None => {
                        problems.push(format!(
                            "{}: \"{name}\": \"{text}\" is not a key such as \"G\", \"Ctrl+Shift+Z\" or \"F2\"",
                            path.display()
                        ));
                        continue;
                    }
                },
                other => {
                    problems.push(format!(
                        "{}: \"{name}\": {other} is not a key (a string such as \"G\", or null to unbind)",
                        path.display()
                    ));
                    continue;
                }
            };
            keymap.overrides.push((command, shortcut));
        }
        problems.extend(keymap.clashes());
        (keymap, problems)
    }

    /// The keymap at `path` (none there: the defaults), and what was wrong with it.
    pub fn load(path: &Path) -> (Keymap, Vec<String>) {
        match crate::io::read_text_capped(path, MAX_KEYMAP_BYTES) {
            Ok(text) => Keymap::parse(&text, path),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => (
                Keymap {
                    overrides: Vec::new(),
                    path: Some(path.to_path_buf()),
                },
                Vec::new(),
            ),
            Err(e) => (
                Keymap::default(),
                vec![format!(
                    "{}: cannot read the keymap ({e}); the default keys apply",
                    path.display()
                )],
            ),
        }
    }

    /// Two commands on one shortcut, where one of them was rebound (the defaults share S
    /// between the seam brush and scaling over the UV panel, on purpose).
    fn clashes(&self) -> Vec<String> {
        let commands = Command::with_shortcuts();
        let mut found = Vec::new();
        for (i, a) in commands.iter().enumerate() {
            for b in &commands[i + 1..] {
                let rebound = self.overrides.iter().any(|(c, _)| c == a || c == b);
                if let (Some(x), Some(y)) = (self.shortcut(a), self.shortcut(b))
                    && rebound
                    && x == y
                {
                    found.push(format!(
                        "keymap: \"{}\" and \"{}\" are both on {}; the first one listed in Help takes it",
                        a.key_name().unwrap_or_default(),
                        b.key_name().unwrap_or_default(),
                        shortcut_text(&x)
                    ));
                }
            }
        }
        found
    }
}

impl Command {
    /// Whether `modifiers` are exactly this shortcut's (Ctrl+Shift+Z is not Ctrl+Z): egui's own
    /// matching ignores an extra Shift or Alt.
    pub fn consume_exact(input: &mut egui::InputState, shortcut: &egui::KeyboardShortcut) -> bool {
        let before = input.events.len();
        input.events.retain(|event| {
            !matches!(
                event,
                egui::Event::Key { key, modifiers, pressed: true, .. }
                    if *key == shortcut.logical_key && modifiers.matches_exact(shortcut.modifiers)
            )
        });
        input.events.len() != before
    }
}

/// The file the editor reads its keymap from: `$UVLAB_KEYMAP`, else
/// `$XDG_CONFIG_HOME/uvlab/keymap.json` (or `~/.config/uvlab/keymap.json`).
pub fn default_keymap_path() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("UVLAB_KEYMAP") {
        return Some(PathBuf::from(path));
    }
    let config = std::env::var_os("XDG_CONFIG_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|home| PathBuf::from(home).join(".config")))?;
    Some(config.join("uvlab").join("keymap.json"))
}

fn command_names() -> Vec<&'static str> {
    Command::with_shortcuts()
        .iter()
        .filter_map(Command::key_name)
        .collect()
}

/// `Ctrl+Shift+Z`, `Alt+A`, `G`, `F2`: modifiers (any case, `Cmd` for Ctrl too) and one key.
fn parse_shortcut(text: &str) -> Option<KeyboardShortcut> {
    let parts: Vec<&str> = text.split('+').map(str::trim).collect();
    let (key, modifier_names) = parts.split_last()?;
    let mut modifiers = Modifiers::NONE;
    for name in modifier_names {
        modifiers |= match name.to_ascii_lowercase().as_str() {
            "ctrl" | "control" | "cmd" | "command" => Modifiers::COMMAND,
            "shift" => Modifiers::SHIFT,
            "alt" | "option" => Modifiers::ALT,
            _ => return None,
        };
    }
    let key = Key::from_name(key).or_else(|| Key::from_name(&key.to_ascii_uppercase()))?;
    Some(KeyboardShortcut::new(modifiers, key))
}

/// A shortcut as the keymap file writes it.
pub fn shortcut_text(shortcut: &KeyboardShortcut) -> String {
    let m = shortcut.modifiers;
    let mut text = String::new();
    for (on, name) in [(m.command, "Ctrl+"), (m.shift, "Shift+"), (m.alt, "Alt+")] {
        if on {
            text.push_str(name);
        }
    }
    text + shortcut.logical_key.name()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::tools::Tool;

    #[test]
    fn a_file_rebinds_unbinds_and_names_what_it_skips() {
        let text = r#"{"seam-brush": "E", "stitch": null, "select-none": "shift+alt+a",
                       "grabb": "G", "grab": "Hyper+G", "rotate": 3}"#;
        let (keymap, problems) = Keymap::parse(text, Path::new("k.json"));
        let seams = Command::SetTool(Tool::Seams);
        assert_eq!(
            keymap.shortcut(&seams),
            Some(KeyboardShortcut::new(Modifiers::NONE, Key::E))
        );
        assert_eq!(keymap.shortcut(&Command::StitchIslands), None);
        assert_eq!(
            keymap.shortcut(&Command::SelectNone),
            Some(KeyboardShortcut::new(
                Modifiers::SHIFT | Modifiers::ALT,
                Key::A
            ))
        );
        // Untouched commands keep Blender's defaults.
        assert_eq!(
            keymap.shortcut(&Command::Undo),
            Command::Undo.default_shortcut()
        );
        assert_eq!(problems.len(), 3, "{problems:?}");
        // In the sorted order of the file's keys.
        assert!(
            problems[1].contains("\"grabb\" is not a command"),
            "{}",
            problems[1]
        );
        assert!(
            problems[0].contains("\"Hyper+G\" is not a key"),
            "{}",
            problems[0]
        );
        assert!(problems[2].contains("3 is not a key"), "{}", problems[2]);
        // A skipped binding keeps its default.
        let grab = Command::StartTransform(super::super::island_transform::TransformKind::Grab);
        assert_eq!(keymap.shortcut(&grab), grab.default_shortcut());
    }

    #[test]
    fn a_clash_is_named_and_bad_json_keeps_the_defaults() {
        let (_, problems) = Keymap::parse(r#"{"frame-all": "W"}"#, Path::new("k.json"));
        assert!(
            problems
                .iter()
                .any(|p| p.contains("\"frame-all\" and \"wireframe\"")),
            "{problems:?}"
        );
        let (keymap, problems) = Keymap::parse("[1, 2", Path::new("k.json"));
        assert!(problems[0].contains("k.json: not a keymap"), "{problems:?}");
        assert_eq!(
            keymap.shortcut(&Command::Save),
            Command::Save.default_shortcut()
        );
    }

    #[test]
    fn every_command_with_a_shortcut_has_a_name_and_the_defaults_clash_only_on_s() {
        let commands = Command::with_shortcuts();
        let mut names: Vec<&str> = commands.iter().filter_map(Command::key_name).collect();
        assert_eq!(names.len(), commands.len());
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), commands.len(), "names are unique");
        let keymap = Keymap::default();
        let mut shared = Vec::new();
        for (i, a) in commands.iter().enumerate() {
            for b in &commands[i + 1..] {
                if keymap.shortcut(a).is_some() && keymap.shortcut(a) == keymap.shortcut(b) {
                    shared.push((a.key_name().unwrap(), b.key_name().unwrap()));
                }
            }
        }
        assert_eq!(shared, vec![("seam-brush", "scale")]);
        // Every shortcut reads back from its text.
        for command in &commands {
            let shortcut = keymap.shortcut(command).unwrap();
            assert_eq!(parse_shortcut(&shortcut_text(&shortcut)), Some(shortcut));
        }
    }
}
