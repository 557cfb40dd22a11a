//! Live unwrap with packing on, in the window: a seam edit that cuts into the body holds the
//! handle where it is shown (its UVs unchanged) and places the body's new shape around it,
//! with no overlap; another method drops the holds and packs anew; undo brings them back; and
//! the session of the edited state replays headless to the same UVs.

mod support;

use egui::{Key, Modifiers};
use egui_kittest::Harness;
use support::{charts_by_size, harness, let_undo_keep, settle, shown_uvs};
use uvlab::app::{Command, UvlabApp};
use uvlab::unwrap::Method;

/// The corner UVs of the faces of chart `chart`.
fn chart_uvs(harness: &Harness<'static, UvlabApp>, chart: u32) -> Vec<glam::DVec2> {
    let layout = &harness.state().outcome.as_ref().unwrap().layout;
    let uvs = shown_uvs(harness);
    (0..layout.face_chart.len())
        .filter(|&f| layout.face_chart[f] == chart)
        .flat_map(|f| uvs[3 * f..3 * f + 3].to_vec())
        .collect()
}

fn held_moves(harness: &Harness<'static, UvlabApp>) -> usize {
    harness
        .state()
        .settings
        .moves
        .iter()
        .filter(|m| m.held)
        .count()
}

#[test]
fn a_live_seam_edit_holds_the_islands_it_does_not_touch() {
    let mut harness = harness();
    let charts = charts_by_size(&harness);
    let (body, handle) = (charts[0], charts[1]);
    let handle_before = chart_uvs(&harness, handle);
    let body_before = chart_uvs(&harness, body);
    // A body edge on its border's seam, as a stroke begins: it cuts into the body.
    let (edge, handle_face) = {
        let state = harness.state();
        let outcome = state.outcome.as_ref().unwrap();
        let topology = &state.document.topology;
        let layout = &outcome.layout;
        let on_seam: Vec<bool> = {
            let mut on = vec![false; state.document.mesh.vertex_count()];
            for &e in &outcome.seam_edges {
                for v in topology.edges[e as usize] {
                    on[v as usize] = true;
                }
            }
            on
        };
        let edge = (0..topology.edges.len() as u32)
            .find(|&e| {
                let faces = topology.edge_faces(e);
                faces.len() == 2
                    && faces.iter().all(|&f| layout.face_chart[f as usize] == body)
                    && outcome.seam_edges.binary_search(&e).is_err()
                    && topology.edges[e as usize]
                        .iter()
                        .filter(|&&v| on_seam[v as usize])
                        .count()
                        == 1
            })
            .unwrap();
        let handle_face = layout.face_chart.iter().position(|&c| c == handle).unwrap();
        (edge, handle_face)
    };
    harness.state_mut().send(Command::ToggleSeam(edge));
    harness.run_steps(1);
    settle(&mut harness);
    let state = harness.state();
    let layout = &state.outcome.as_ref().unwrap().layout;
    let handle_now = layout.face_chart[handle_face];
    // The handle: held, where it was (up to the rounding of its placement's fit).
    assert!(held_moves(&harness) >= 1, "the handle is held");
    let handle_after = chart_uvs(&harness, handle_now);
    assert_eq!(handle_after.len(), handle_before.len());
    let moved = handle_before
        .iter()
        .zip(&handle_after)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f64::max);
    assert!(moved < 1e-9, "the handle moved by {moved}");
    // The body is cut and placed anew, clear of the handle.
    let body_after = chart_uvs(&harness, charts_by_size(&harness)[0]);
    assert_ne!(body_after, body_before, "the body changed");
    let outcome = harness.state().outcome.as_ref().unwrap();
    assert!(outcome.overlapping_pairs.is_empty(), "nothing overlaps");
    assert!(
        outcome
            .layout
            .corner_uvs
            .iter()
            .all(|p| p.cmpge(glam::DVec2::ZERO).all() && p.cmple(glam::DVec2::ONE).all()),
        "everything lies in the square"
    );
    let edited = shown_uvs(&harness);
    let settings = harness.state().settings.clone();

    // The session of this state replays to the same UVs, held islands and all.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("held.uvlab");
    let (mesh, topology) = {
        let d = &harness.state().document;
        (d.mesh.clone(), d.topology.clone())
    };
    let file = uvlab::unwrap::session::describe(&path, None, &settings, &mesh, &topology, None);
    assert!(file.moves.iter().any(|m| m.held));
    uvlab::unwrap::session::save(&path, &file).unwrap();
    let loaded = uvlab::unwrap::session::load(&path).unwrap();
    let replay = uvlab::unwrap::pipeline::compute(
        &mesh,
        &topology,
        &loaded.settings,
        &uvlab::unwrap::pipeline::Progress::none(),
    )
    .unwrap();
    assert!(
        replay.layout.corner_uvs == edited,
        "the replay's UVs differ"
    );
    let_undo_keep(&mut harness);

    // Another method reshapes every island: the holds go, and the layout is packed anew.
    harness
        .state_mut()
        .send(Command::SetMethod(Method::Harmonic));
    harness.run_steps(1);
    settle(&mut harness);
    assert_eq!(held_moves(&harness), 0, "another method drops the holds");
    let_undo_keep(&mut harness);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    settle(&mut harness);
    assert!(held_moves(&harness) >= 1, "undo brings the holds back");
    assert!(shown_uvs(&harness) == edited, "and the layout of before");
}
