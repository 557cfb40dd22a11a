//! Editing in the window, driven with pointer events: the seam brush, pins dragged with live
//! LSCM, undo and redo, sessions and recovery.

mod common;
mod support;

use egui_kittest::kittest::Queryable as _;
use support::{drag, harness, harness_with, let_undo_keep, settle, shown_uvs, snapshot};
use uvlab::app::Command;
use uvlab::app::tools::Tool;
use uvlab::mesh::Topology;
use uvlab::unwrap::SeamChoice;

/// The vertices touched by `edges`, and whether the edges form one connected piece.
fn connected(topology: &Topology, edges: &[u32]) -> (Vec<u32>, bool) {
    let (vertices, components) = common::edge_graph(topology, edges);
    (vertices, components == 1)
}

#[test]
fn a_seam_stroke_follows_the_surface_and_undoes() {
    let mut harness = harness();
    harness.key_press(egui::Key::S);
    harness.run_steps(1);
    assert_eq!(harness.state().tool, Tool::Seams);
    let before = harness.state().outcome.as_ref().unwrap().seam_edges.clone();
    let (view, _, _) = harness.state().view_rects.unwrap();
    // Across the front of the mug, left to right, a little downwards.
    let points: Vec<egui::Pos2> = (0..=12)
        .map(|k| {
            let t = k as f32 / 12.0;
            view.lerp_inside(egui::vec2(0.3 + 0.35 * t, 0.55 + 0.05 * t))
        })
        .collect();
    harness.hover_at(points[0]);
    harness.run_steps(1);
    let first = harness
        .state()
        .hovered()
        .vertex
        .expect("the stroke starts on the mug");
    harness.hover_at(*points.last().unwrap());
    harness.run_steps(1);
    let last = harness
        .state()
        .hovered()
        .vertex
        .expect("the stroke ends on the mug");
    drag(&mut harness, &points);
    let SeamChoice::Edges { edges } = harness.state().settings.seams.clone() else {
        panic!("painting makes the seams editable");
    };
    let painted: Vec<u32> = edges
        .iter()
        .copied()
        .filter(|e| before.binary_search(e).is_err())
        .collect();
    let topology = harness.state().document.topology.clone();
    let (vertices, one_piece) = connected(&topology, &painted);
    assert!(
        painted.len() >= 8,
        "a stroke across the mug paints many edges: {}",
        painted.len()
    );
    assert!(one_piece, "the stroke is one connected path along edges");
    assert!(
        vertices.contains(&first.0) && vertices.contains(&last.0),
        "it joins the ends"
    );
    settle(&mut harness);
    assert!(harness.state().outcome.as_ref().unwrap().seam_edges.len() > before.len());
    snapshot(&mut harness, "seam_stroke");

    // The stroke is one undo step.
    harness.run_steps(6);
    harness.state_mut().send(Command::Undo);
    harness.run_steps(1);
    assert_eq!(harness.state().settings.seams, SeamChoice::Auto);
    harness.state_mut().send(Command::Redo);
    harness.run_steps(1);
    assert_eq!(harness.state().settings.seams, SeamChoice::Edges { edges });
}

/// With the pin tool, a click on the vertex in the middle of the mug body's chart in the UV
/// panel; that vertex.
fn pin_the_body(
    harness: &mut egui_kittest::Harness<'static, uvlab::app::UvlabApp>,
) -> uvlab::mesh::VertexId {
    harness.state_mut().send(Command::SetTool(Tool::Pins));
    harness.run_steps(1);
    let (_, uv_rect, _) = harness.state().view_rects.unwrap();
    let spot = uv_rect.lerp_inside(egui::vec2(0.55, 0.55));
    harness.hover_at(spot);
    harness.run_steps(1);
    let vertex = harness.state().hovered().vertex.unwrap();
    harness.get_by_label("Pins").hover();
    harness.hover_at(spot);
    harness.run_steps(1);
    harness.drag_at(spot);
    harness.run_steps(1);
    harness.drop_at(spot);
    harness.run_steps(1);
    settle(harness);
    vertex
}

#[test]
fn dragging_a_pin_moves_its_chart_live() {
    let mut harness = harness();
    // Pin a vertex in the middle of the body's chart: the chart's two automatic pins are pinned
    // with it, where they are.
    let vertex = pin_the_body(&mut harness);
    let pins = harness.state().settings.pins.clone();
    assert_eq!(pins.len(), 3, "the pin and its two partners: {pins:?}");
    let partners: Vec<_> = pins
        .iter()
        .filter(|p| p.vertex != vertex)
        .copied()
        .collect();
    let pinned_uv = pins.iter().find(|p| p.vertex == vertex).unwrap().uv;
    // Nothing moved yet: LSCM with its own pins held, and one more pin where its vertex is,
    // reproduces the chart.
    let app = harness.state();
    assert!((app.current_uv(vertex).unwrap() - pinned_uv).length() < 1e-9);
    let before = app.outcome.as_ref().unwrap().layout.clone();

    // Drag the pin to the right and down.
    let start = app.uv_to_screen(pinned_uv).unwrap();
    let end = start + egui::vec2(60.0, 40.0);
    let points: Vec<egui::Pos2> = (0..=8)
        .map(|k| start + (end - start) * (k as f32 / 8.0))
        .collect();
    harness.hover_at(start);
    harness.run_steps(1);
    harness.drag_at(start);
    harness.run_steps(1);
    for &p in &points[1..] {
        harness.hover_at(p);
        harness.run_steps(1);
        assert!(
            harness.state().is_dragging_pin(),
            "the pin follows the pointer"
        );
    }
    // The UV under the pointer when it lets go.
    let expected = harness.state().screen_to_uv(end).unwrap();
    let camera_during_drag = harness.state().uv_camera;
    harness.drop_at(end);
    harness.run_steps(1);
    assert!(!harness.state().is_dragging_pin());
    settle(&mut harness);
    // The UV panel does not re-frame on release: the pin stays under the pointer.
    assert_eq!(harness.state().uv_camera, camera_during_drag);
    let app = harness.state();
    let moved = app
        .settings
        .pins
        .iter()
        .find(|p| p.vertex == vertex)
        .unwrap()
        .uv;
    assert!(
        (moved - expected).length() < 1e-6,
        "the pin ends where the drag ended: {moved} vs {expected}"
    );
    // After the whole layout is solved again, the pins are honoured exactly.
    assert!((app.current_uv(vertex).unwrap() - moved).length() < 1e-9);
    for partner in &partners {
        let stayed = app
            .settings
            .pins
            .iter()
            .find(|p| p.vertex == partner.vertex)
            .unwrap()
            .uv;
        assert_eq!(stayed, partner.uv, "the other pins stayed");
        assert!((app.current_uv(partner.vertex).unwrap() - partner.uv).length() < 1e-9);
    }
    let after = &app.outcome.as_ref().unwrap().layout;
    let chart = before.face_chart[app.document.topology.vertex_faces(vertex.0)[0] as usize];
    let changed = (0..before.face_chart.len())
        .filter(|&f| before.face_chart[f] == chart)
        .any(|f| (before.corner_uvs[3 * f] - after.corner_uvs[3 * f]).length() > 1e-6);
    assert!(changed, "the chart moved with its pin");
    snapshot(&mut harness, "pin_dragged");

    // A click a few points off the pin's marker (closer to another vertex) takes that pin away.
    let marker = harness.state().uv_to_screen(moved).unwrap() + egui::vec2(6.0, -4.0);
    harness.hover_at(marker);
    harness.run_steps(1);
    harness.drag_at(marker);
    harness.run_steps(1);
    harness.drop_at(marker);
    harness.run_steps(1);
    assert!(
        !is_pinned(&harness, vertex),
        "clicking the marker unpins its vertex"
    );
}

fn is_pinned(
    harness: &egui_kittest::Harness<'static, uvlab::app::UvlabApp>,
    vertex: uvlab::mesh::VertexId,
) -> bool {
    harness
        .state()
        .settings
        .pins
        .iter()
        .any(|p| p.vertex == vertex)
}

/// Triangles of `chart` whose orientation in `layout` is against the chart's majority.
fn folded_in_chart(layout: &uvlab::mesh::UvLayout, chart: u32) -> usize {
    let signs: Vec<bool> = (0..layout.face_chart.len())
        .filter(|&f| layout.face_chart[f] == chart)
        .map(|f| {
            let [a, b, c] = [0, 1, 2].map(|k| layout.corner_uvs[3 * f + k]);
            (b - a).perp_dot(c - a) > 0.0
        })
        .collect();
    let positive = signs.iter().filter(|&&s| s).count();
    positive.min(signs.len() - positive)
}

/// Under SLIM a pin drag is live too, and keeps the chart injective at every frame: a long
/// drag across the panel folds no triangle of the body's chart, then the pin ends where it was
/// let go.
#[test]
fn dragging_a_pin_under_slim_keeps_its_chart_injective() {
    let mut harness = harness();
    harness
        .state_mut()
        .send(Command::SetMethod(uvlab::unwrap::Method::Slim));
    settle(&mut harness);
    let vertex = pin_the_body(&mut harness);
    let app = harness.state();
    assert!(app.settings.pins.len() >= 2, "{:?}", app.settings.pins);
    let pinned_uv = app.current_uv(vertex).unwrap();
    let layout = &app.outcome.as_ref().unwrap().layout;
    let chart = layout.face_chart[app.document.topology.vertex_faces(vertex.0)[0] as usize];
    assert_eq!(
        folded_in_chart(layout, chart),
        0,
        "SLIM's chart before the drag"
    );

    let start = app.uv_to_screen(pinned_uv).unwrap();
    let end = start + egui::vec2(150.0, 90.0);
    harness.hover_at(start);
    harness.run_steps(1);
    harness.drag_at(start);
    harness.run_steps(1);
    let before = harness.state().outcome.as_ref().unwrap().layout.clone();
    for k in 1..=10 {
        harness.hover_at(start + (end - start) * (k as f32 / 10.0));
        harness.run_steps(1);
        let app = harness.state();
        assert!(app.is_dragging_pin(), "the pin follows the pointer");
        let layout = &app.outcome.as_ref().unwrap().layout;
        assert_eq!(folded_in_chart(layout, chart), 0, "frame {k} folds");
    }
    let during = harness.state().outcome.as_ref().unwrap().layout.clone();
    let moved = (0..during.face_chart.len())
        .filter(|&f| during.face_chart[f] == chart)
        .any(|f| (before.corner_uvs[3 * f] - during.corner_uvs[3 * f]).length() > 1e-6);
    assert!(moved, "the chart moved during the drag");
    let expected = harness.state().screen_to_uv(end).unwrap();
    harness.drop_at(end);
    harness.run_steps(1);
    settle(&mut harness);
    let app = harness.state();
    let pin = app
        .settings
        .pins
        .iter()
        .find(|p| p.vertex == vertex)
        .unwrap();
    assert!(
        (pin.uv - expected).length() < 1e-6,
        "{} vs {expected}",
        pin.uv
    );
}

#[test]
fn a_session_round_trips_and_the_cli_reproduces_it() {
    let dir = tempfile::tempdir().unwrap();
    let session = dir.path().join("mug.uvlab");
    let mut harness = harness();
    // A seam by hand and two pins, as a user would leave them.
    let topology = harness.state().document.topology.clone();
    let app = harness.state_mut();
    app.toggle_seam(
        topology
            .find_edge(0, 1)
            .or_else(|| topology.face_edges[0].first().copied())
            .unwrap(),
    );
    settle(&mut harness);
    let app = harness.state_mut();
    let some_vertex = app.document.mesh.triangles[100][0];
    app.toggle_pin(uvlab::mesh::VertexId(some_vertex));
    settle(&mut harness);
    let app = harness.state_mut();
    app.save_session(&session);
    let settings = app.settings.clone();
    let uvs = app.outcome.as_ref().unwrap().layout.corner_uvs.clone();
    assert!(app.error.is_none(), "{:?}", app.error);
    assert_eq!(
        settings.pins.len(),
        3,
        "the pin and the chart's two automatic pins"
    );

    let mut reopened = support::harness();
    reopened.state_mut().open(&session);
    settle(&mut reopened);
    let app = reopened.state();
    assert_eq!(app.settings.seams, settings.seams);
    assert_eq!(app.settings.pins, settings.pins);
    assert_eq!(
        app.outcome.as_ref().unwrap().layout.corner_uvs,
        uvs,
        "same UVs, bit for bit"
    );

    // The command line applies the same session to the same UVs.
    let out = dir.path().join("out.obj");
    let result = common::uvlab(&[
        "unwrap",
        "--session",
        session.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(result.status.success(), "{}", common::stderr(&result));
    let written = uvlab::io::load(&out).unwrap();
    let cli_uvs = written.corner_uvs.unwrap();
    let worst = cli_uvs
        .iter()
        .zip(&uvs)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "CLI and editor UVs differ by {worst}");
}

#[test]
fn a_recovery_file_left_behind_is_offered() {
    let dir = tempfile::tempdir().unwrap();
    let recovery = dir.path().join("recovery.uvlab");
    {
        let mut harness = harness_with(Some(recovery.clone()));
        assert!(harness.state().recovery_offered().is_none());
        harness
            .state_mut()
            .send(Command::SetMethod(uvlab::unwrap::Method::Harmonic));
        harness.run_steps(1);
        harness.state_mut().autosave_now();
        // Dropped without a clean exit: as after a crash.
    }
    assert!(recovery.exists());
    let mut harness = harness_with(Some(recovery.clone()));
    assert_eq!(harness.state().recovery_offered(), Some(recovery.as_path()));
    harness.get_by_label("Restore unsaved work?");
    harness.get_by_label("Restore").click();
    harness.run_steps(1);
    settle(&mut harness);
    assert_eq!(
        harness.state().settings.method,
        uvlab::unwrap::Method::Harmonic
    );
    assert!(harness.state().recovery_offered().is_none());
}

#[test]
fn every_kind_of_edit_undoes_and_redoes_in_order() {
    let mut harness = harness();
    let layout = shown_uvs;
    // Each edit's name, the edit state after it and the layout solved from that state.
    let mut states = vec![("start", harness.state().settings.clone(), layout(&harness))];
    let mut record = |harness: &mut egui_kittest::Harness<'static, uvlab::app::UvlabApp>,
                      name: &'static str| {
        let_undo_keep(harness);
        let now = harness.state().settings.clone();
        assert_ne!(
            now,
            states.last().unwrap().1,
            "{name} changed the edit state"
        );
        states.push((name, now, layout(harness)));
    };

    // Seams: paint a path, erase part of it, toggle one edge, clear them all.
    let topology = harness.state().document.topology.clone();
    let (from, to) = (
        0u32,
        (harness.state().document.mesh.vertex_count() / 2) as u32,
    );
    harness.state_mut().send(Command::PaintSeams {
        from,
        to,
        erase: false,
    });
    record(&mut harness, "paint seams");
    let SeamChoice::Edges { edges: painted } = harness.state().settings.seams.clone() else {
        panic!("painting makes the seams editable");
    };
    let middle = topology.edges[painted[painted.len() / 2] as usize];
    harness.state_mut().send(Command::PaintSeams {
        from: middle[0],
        to: middle[1],
        erase: true,
    });
    record(&mut harness, "erase seams");
    harness.state_mut().send(Command::ToggleSeam(painted[0]));
    record(&mut harness, "toggle a seam edge");
    harness.state_mut().send(Command::ClearSeams);
    record(&mut harness, "clear seams");
    harness.state_mut().send(Command::CutToDisk);
    record(&mut harness, "cut to disk");

    // Pins: add one (with its chart's partners), drag it, remove it, add again, clear all.
    let vertex = pin_the_body(&mut harness);
    record(&mut harness, "add a pin");
    let pinned = harness.state().settings.pins.clone();
    let uv = pinned.iter().find(|p| p.vertex == vertex).unwrap().uv;
    let start = harness.state().uv_to_screen(uv).unwrap();
    let points: Vec<egui::Pos2> = (0..=6)
        .map(|k| start + egui::vec2(8.0, 5.0) * k as f32)
        .collect();
    drag(&mut harness, &points);
    record(&mut harness, "drag a pin");
    let dragged = harness.state().settings.pins.clone();
    assert_ne!(
        dragged.iter().find(|p| p.vertex == vertex).unwrap().uv,
        uv,
        "the drag moved the pin"
    );
    harness.state_mut().send(Command::TogglePin(vertex));
    record(&mut harness, "remove a pin");
    assert!(!is_pinned(&harness, vertex));
    harness.state_mut().send(Command::TogglePin(vertex));
    record(&mut harness, "pin again");
    harness.state_mut().send(Command::ClearPins);
    record(&mut harness, "clear pins");

    // Options: packing off, a method, a boundary.
    harness.state_mut().send(Command::SetPacking(false));
    record(&mut harness, "packing off");
    harness
        .state_mut()
        .send(Command::SetMethod(uvlab::unwrap::Method::Harmonic));
    record(&mut harness, "method");

    // Back to the start one step at a time, each step the state before that edit, and the
    // layout solved from it; then forward again to the end.
    for k in (0..states.len() - 1).rev() {
        harness.state_mut().send(Command::Undo);
        harness.run_steps(1);
        assert_eq!(
            harness.state().settings,
            states[k].1,
            "undo of '{}' restores the state before it",
            states[k + 1].0
        );
        let_undo_keep(&mut harness);
        assert!(
            layout(&harness) == states[k].2,
            "after undoing '{}', the layout is the one solved before it",
            states[k + 1].0
        );
    }
    harness.state_mut().send(Command::Undo);
    harness.run_steps(1);
    assert_eq!(
        harness.state().settings,
        states[0].1,
        "nothing before the start"
    );
    for (name, state, uvs) in &states[1..] {
        harness.state_mut().send(Command::Redo);
        harness.run_steps(1);
        assert_eq!(
            &harness.state().settings,
            state,
            "redo of '{name}' brings it back"
        );
        let_undo_keep(&mut harness);
        assert!(&layout(&harness) == uvs, "and its layout, after '{name}'");
    }

    // Opening a mesh starts a new history: undo has nothing to go back to.
    let dir = tempfile::tempdir().unwrap();
    let quad = dir.path().join("quad.obj");
    std::fs::write(
        &quad,
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nf 1 2 3\nf 1 3 4\nf 2 5 6\nf 2 6 3\n",
    )
    .unwrap();
    harness.state_mut().open(&quad);
    let_undo_keep(&mut harness);
    assert!(harness.state().document.name.contains("quad"));
    let opened = harness.state().settings.clone();
    harness.state_mut().send(Command::Undo);
    harness.run_steps(1);
    assert_eq!(
        harness.state().settings,
        opened,
        "the mug's edits are not undone onto the quad"
    );
}
