//! The editor bugs a new user found (issue 9), each held by a test in the editor harness.

mod common;
mod support;

use egui::{Key, Modifiers};
use egui_kittest::kittest::Queryable as _;
use support::{harness, harness_with, settle};
use uvlab::app::Command;
use uvlab::unwrap::Method;

#[test]
fn ctrl_shift_z_redoes_and_ctrl_z_undoes() {
    let mut harness = harness();
    harness.get_by_label("Harmonic (cotan)").click();
    harness.run_steps(8);
    std::thread::sleep(std::time::Duration::from_millis(1100));
    harness.run_steps(2);
    assert_eq!(harness.state().settings.method, Method::Harmonic);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.run_steps(2);
    assert_eq!(
        harness.state().settings.method,
        Method::Lscm,
        "Ctrl+Z undoes"
    );
    harness.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    harness.run_steps(2);
    assert_eq!(
        harness.state().settings.method,
        Method::Harmonic,
        "Ctrl+Shift+Z redoes (it used to undo again)"
    );
}

#[test]
fn ctrl_shift_s_never_writes_over_the_opened_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let copy = dir.path().join("t.obj");
    std::fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/meshes/spot.obj"),
        &copy,
    )
    .unwrap();
    let original = std::fs::read(&copy).unwrap();
    let mut readonly = std::fs::metadata(&copy).unwrap().permissions();
    readonly.set_readonly(true);
    std::fs::set_permissions(&copy, readonly).unwrap();

    let mut harness = harness();
    harness.state_mut().open(&copy);
    settle(&mut harness);
    harness.get_by_label("Tutte (uniform)").click();
    settle(&mut harness);
    // Save as: a dialog (none here), never Save.
    harness.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::S);
    harness.run_steps(3);
    assert_eq!(std::fs::read(&copy).unwrap(), original);
    assert!(!harness.state().confirm_overwrite);
    // Save asks before writing over the opened mesh...
    harness.state_mut().send(Command::Save);
    harness.run_steps(2);
    assert!(
        harness.state().confirm_overwrite,
        "saving in place asks first"
    );
    // Cancel (the modal's buttons fade in over several frames; the state is what counts).
    harness.state_mut().confirm_overwrite = false;
    harness.run_steps(2);
    assert_eq!(std::fs::read(&copy).unwrap(), original);
    // ...and a read-only file is refused even when confirmed, and stays read-only.
    harness.state_mut().send(Command::SaveOverSource);
    harness.run_steps(2);
    assert_eq!(std::fs::read(&copy).unwrap(), original);
    assert!(std::fs::metadata(&copy).unwrap().permissions().readonly());
    let error = harness.state().error.clone().unwrap_or_default();
    assert!(error.contains("read-only"), "{error}");
}

#[test]
fn saving_over_the_opened_mesh_keeps_the_original_once() {
    let dir = tempfile::tempdir().unwrap();
    let copy = dir.path().join("m.obj");
    std::fs::copy(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../shared/meshes/camelhead.obj"
        ),
        &copy,
    )
    .unwrap();
    // shared/ is laid read-only: the copy is made writable, as a user's own file would be.
    let mut writable = std::fs::metadata(&copy).unwrap().permissions();
    #[allow(clippy::permissions_set_readonly_false)]
    writable.set_readonly(false);
    std::fs::set_permissions(&copy, writable).unwrap();
    let original = std::fs::read(&copy).unwrap();
    let mut harness = harness();
    harness.state_mut().open(&copy);
    settle(&mut harness);
    harness.state_mut().send(Command::Save);
    harness.run_steps(2);
    assert!(
        harness.state().confirm_overwrite,
        "saving in place asks first"
    );
    assert_eq!(
        std::fs::read(&copy).unwrap(),
        original,
        "nothing written yet"
    );
    harness.state_mut().send(Command::SaveOverSource);
    harness.run_steps(3);
    assert_eq!(harness.state().error, None);
    let backup = dir.path().join("m.orig.obj");
    assert_eq!(std::fs::read(&backup).unwrap(), original);
    let saved = std::fs::read_to_string(&copy).unwrap();
    assert!(saved.contains("\nvt "), "the layout was saved in place");
    // Asked once per document: the second save writes without a question.
    harness.state_mut().send(Command::Save);
    harness.run_steps(2);
    assert!(!harness.state().confirm_overwrite);
}

#[test]
fn framing_keeps_the_orbit_angle() {
    let mut harness = harness();
    let (view, _, _) = harness.state().view_rects.unwrap();
    let c = view.center();
    support::drag(&mut harness, &[c, c + egui::vec2(60.0, 25.0)]);
    let turned = harness.state().camera;
    harness.key_press(Key::F);
    harness.run_steps(2);
    let framed = harness.state().camera;
    assert_eq!((framed.yaw, framed.pitch), (turned.yaw, turned.pitch));
}

#[test]
fn the_uv_panel_comes_back_after_the_window_is_made_tiny() {
    let mut harness = harness();
    // The UV panel's share of the two views.
    let width_of_uv = |h: &egui_kittest::Harness<'static, uvlab::app::UvlabApp>| {
        let (surface, uv, _) = h.state().view_rects.unwrap();
        uv.width() / (uv.width() + surface.width())
    };
    let before = width_of_uv(&harness);
    harness.set_size(egui::vec2(200.0, 150.0));
    harness.run_steps(3);
    harness.set_size(egui::vec2(support::WINDOW[0], support::WINDOW[1]));
    harness.run_steps(3);
    let after = width_of_uv(&harness);
    // The side panel gets its width back too.
    let (surface, _, _) = harness.state().view_rects.unwrap();
    assert!(
        surface.left() >= 290.0,
        "side panel {} px wide",
        surface.left()
    );
    assert!(
        after > 0.4 && (after - before).abs() < 0.05,
        "UV panel share {before} before, {after} after"
    );
    // And the split can be reset from the View menu.
    harness.state_mut().uv_fraction = 0.2;
    harness.state_mut().send(Command::ResetSplit);
    harness.run_steps(3);
    let (surface, uv, _) = harness.state().view_rects.unwrap();
    let share = uv.width() / (uv.width() + surface.width());
    assert!((share - 0.5).abs() < 0.02, "{share}");
}

#[test]
fn the_side_panel_keeps_its_width() {
    let mut harness = harness();
    let left = |h: &egui_kittest::Harness<'static, uvlab::app::UvlabApp>| {
        h.state().view_rects.unwrap().0.left()
    };
    let before = left(&harness);
    for label in ["Tutte (uniform)", "Heatmap", "Spectral conformal"] {
        harness.get_by_label(label).click();
        settle(&mut harness);
        assert_eq!(left(&harness), before, "after {label}");
    }
}

#[test]
fn the_recovery_prompt_names_the_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let recovery = dir.path().join("recovery.uvlab");
    std::fs::write(
        &recovery,
        r#"{"version": 2, "mesh": "builtin:mug.obj", "options": {"method": "harmonic"}}"#,
    )
    .unwrap();
    let harness = harness_with(Some(recovery));
    let prompt = harness.get_by_label_contains("did not close cleanly");
    let text = format!("{prompt:?}");
    assert!(text.contains("mug.obj"), "{text}");
}

#[test]
fn the_3d_view_shows_no_tooltip() {
    let mut harness = harness();
    let (view, _, _) = harness.state().view_rects.unwrap();
    harness.hover_at(view.center());
    for _ in 0..20 {
        harness.step();
        std::thread::sleep(std::time::Duration::from_millis(40));
    }
    // The status bar says it once; a tooltip would say it a second time.
    assert_eq!(
        harness.query_all_by_label_contains("drag to orbit").count(),
        1,
        "no tooltip over the view"
    );
}

#[test]
fn recent_files_include_the_command_line_and_outlive_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let list = dir.path().join("recent.txt");
    // As `uvlab a/../shared/meshes/spot.obj` names it.
    let mesh = std::path::PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/../../shared/meshes/spot.obj"
    ));
    let new_app = || {
        uvlab::app::UvlabApp::new(
            &egui::Context::default(),
            uvlab::app::Document::default_mesh(),
        )
        .with_recent_file(Some(list.clone()))
    };
    let mut first = new_app();
    first.remember_recent(&mesh);
    drop(first);
    let second = new_app();
    assert_eq!(second.recent.len(), 1);
    assert!(
        second.recent[0].ends_with("shared/meshes/spot.obj"),
        "{:?}",
        second.recent
    );
    assert!(!second.recent[0].to_string_lossy().contains(".."));
}

#[test]
fn a_session_reopens_with_its_shading_and_measure() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("look.uvlab");
    let mut harness = harness();
    harness
        .state_mut()
        .send(Command::SetMeasure(uvlab::distortion::Measure::AreaRatio));
    harness.run_steps(2);
    harness.state_mut().look.pattern_scale = 24.0;
    harness.state_mut().save_session(&path);
    let mut reopened = support::harness();
    reopened.state_mut().open_session(&path);
    settle(&mut reopened);
    let look = reopened.state().look;
    assert_eq!(look.shading, uvlab::render::Shading::Heatmap);
    assert_eq!(look.measure, uvlab::distortion::Measure::AreaRatio);
    assert_eq!(look.pattern_scale, 24.0);
}

#[test]
fn errors_say_their_cause_once() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.obj");
    let cases = [
        (
            "truncated.uvlab",
            r#"{"version": 2, "mesh": "#,
            "EOF while parsing",
        ),
        (
            "missing.uvlab",
            r#"{"version": 2, "mesh": "gone.obj"}"#,
            "No such file",
        ),
    ];
    for (name, text, cause) in cases {
        let session = dir.path().join(name);
        std::fs::write(&session, text).unwrap();
        let run = std::process::Command::new(env!("CARGO_BIN_EXE_uvlab"))
            .args(["unwrap", "--session"])
            .arg(&session)
            .arg("-o")
            .arg(&out)
            .output()
            .unwrap();
        let message = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{message}");
        assert_eq!(message.matches(cause).count(), 1, "{name}: {message}");
        assert_eq!(message.lines().count(), 1, "{name}: one line: {message}");
    }
}

#[test]
fn placing_pins_where_the_vertices_are_keeps_the_chart() {
    let mut harness = harness();
    let mesh = uvlab::fixtures::shared_mesh_path("camelhead.obj");
    harness.state_mut().open(&mesh);
    settle(&mut harness);
    let before = harness.state().outcome.clone().unwrap();
    let boundary = harness.state().document.topology.boundary_loops[0][10];
    // An interior vertex (the first one not on the boundary), then a boundary vertex.
    let on_boundary = |v: u32| harness.state().document.topology.boundary_loops[0].contains(&v);
    let interior = (0..before.layout.corner_uvs.len() as u32 / 3)
        .find(|&v| !on_boundary(v))
        .unwrap();
    for vertex in [interior, boundary] {
        harness
            .state_mut()
            .send(Command::TogglePin(uvlab::mesh::VertexId(vertex)));
        harness.run_steps(2);
        settle(&mut harness);
        let app = harness.state();
        let after = app.outcome.as_ref().unwrap();
        let moved = before
            .layout
            .corner_uvs
            .iter()
            .zip(&after.layout.corner_uvs)
            .map(|(a, b)| a.distance(*b))
            .fold(0.0, f64::max);
        assert!(moved < 1e-6, "pin on {vertex}: the chart moved by {moved}");
        assert_eq!(
            after.report.flipped_triangles,
            before.report.flipped_triangles
        );
        assert_eq!(
            after.overlapping_pairs.len(),
            before.overlapping_pairs.len()
        );
        assert!(
            app.settings
                .pins
                .iter()
                .any(|p| p.vertex == uvlab::mesh::VertexId(vertex))
        );
    }
    // The automatic partners are shown as the user's pins now (filled markers).
    let app = harness.state();
    assert!(app.settings.pins.len() >= 3, "{:?}", app.settings.pins);
}

#[test]
fn where_no_file_dialog_shows_the_app_asks_for_a_path() {
    let dir = tempfile::tempdir().unwrap();
    let mut harness = harness();
    // No desktop portal here: the dialog returns at once, and the app offers a path field.
    harness.state_mut().send(Command::SaveAs);
    harness.run_steps(2);
    let prompt = harness
        .state()
        .path_prompt
        .clone()
        .expect("a path field is offered");
    assert_eq!(prompt.purpose, uvlab::app::PathPurpose::SaveMesh);
    // (Windows fade in over a few frames.)
    harness.run_steps(10);
    harness.get_by_label_contains("No file dialog could be shown");
    let target = dir.path().join("typed.obj");
    harness
        .state_mut()
        .send(prompt.purpose.command(target.clone()));
    harness.run_steps(2);
    assert!(target.exists(), "the typed path was saved");
}

#[test]
fn messages_show_paths_normalized() {
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_uvlab"))
        .args(["info", "/tmp/./no-such-folder/../missing.obj"])
        .output()
        .unwrap();
    let message = String::from_utf8_lossy(&run.stderr);
    assert!(message.contains("/tmp/missing.obj"), "{message}");
    assert!(
        !message.contains("/./") && !message.contains(".."),
        "{message}"
    );
}

/// DESIGN.md's size limits for the editor: files under 400 lines, functions under 80.
#[test]
fn the_editor_is_split_into_small_rooms() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/app");
    let mut problems = Vec::new();
    for path in common::files_below(&root) {
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        if lines.len() > 400 {
            problems.push(format!("{}: {} lines", path.display(), lines.len()));
        }
        for (i, line) in lines.iter().enumerate() {
            let trimmed = line.trim_start();
            let indent = &line[..line.len() - trimmed.len()];
            let is_fn = ["fn ", "pub fn ", "pub(super) fn ", "pub(in crate::app) fn "]
                .iter()
                .any(|p| trimmed.starts_with(p));
            if !is_fn || trimmed.ends_with(';') {
                continue;
            }
            let closing = format!("{indent}}}");
            let length = lines[i..]
                .iter()
                .position(|l| *l == closing)
                .map_or(0, |end| end + 1);
            if length > 80 {
                problems.push(format!(
                    "{}:{}: {length}-line function",
                    path.display(),
                    i + 1
                ));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
