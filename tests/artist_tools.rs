//! The artist's tools of the second wave in the window, driven with keys and clicks as a user
//! would: unwrap selected from U's menu (the rest kept byte for byte), live unwrap off (seam
//! edits drawn and waiting for U), edge selection with loops and Ctrl+E's seam edits, each
//! undone and redone.

mod support;

use egui::{Key, Modifiers};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use support::{
    assert_undo_redo, charts_by_size, click, harness, let_undo_keep, settle, shown_uvs, snapshot,
};
use uvlab::app::{Command, UvlabApp};
use uvlab::mesh::FaceId;

/// The UV panel's point at the centre of face `face`.
fn face_point(harness: &Harness<'static, UvlabApp>, face: usize) -> egui::Pos2 {
    let state = harness.state();
    let [a, b, c] = state
        .outcome
        .as_ref()
        .unwrap()
        .layout
        .face_uvs(FaceId::from_index(face));
    state.uv_to_screen((a + b + c) / 3.0).unwrap()
}

/// The bits of every corner UV of the faces `faces`.
fn corner_bits(uvs: &[glam::DVec2], faces: &[usize]) -> Vec<[u64; 2]> {
    faces
        .iter()
        .flat_map(|&f| &uvs[3 * f..3 * f + 3])
        .map(|uv| [uv.x.to_bits(), uv.y.to_bits()])
        .collect()
}

#[test]
fn unwrap_selected_from_the_u_menu_keeps_every_other_corner_and_undoes() {
    let mut harness = harness();
    let charts = charts_by_size(&harness);
    let layout = harness.state().outcome.as_ref().unwrap().layout.clone();
    let handle: Vec<usize> = (0..layout.face_chart.len())
        .filter(|&f| layout.face_chart[f] == charts[1])
        .collect();
    let rest: Vec<usize> = (0..layout.face_chart.len())
        .filter(|&f| layout.face_chart[f] != charts[1])
        .collect();
    let at = face_point(&harness, handle[handle.len() / 2]);
    click(&mut harness, at, Modifiers::NONE);
    let before = shown_uvs(&harness);
    let_undo_keep(&mut harness);
    harness.key_press(Key::U);
    harness.run_steps(2);
    assert!(
        harness.state().unwrapping.menu.is_some(),
        "U opens its menu"
    );
    snapshot(&mut harness, "unwrap_menu");
    // The method panel names the methods too: the menu's entry is the last one drawn.
    harness
        .query_all_by_label("Harmonic (cotan)")
        .last()
        .expect("the menu lists the methods")
        .click();
    harness.run_steps(1);
    settle(&mut harness);
    assert!(
        harness.state().unwrapping.menu.is_none(),
        "a choice closes the menu"
    );
    let after = shown_uvs(&harness);
    assert_eq!(
        corner_bits(&after, &rest),
        corner_bits(&before, &rest),
        "every unselected corner keeps its UV, byte for byte"
    );
    assert_ne!(corner_bits(&after, &handle), corner_bits(&before, &handle));
    let outcome = harness.state().outcome.as_ref().unwrap();
    assert_eq!(outcome.report.flipped_triangles, 0);
    assert_eq!(
        outcome.overlapping_pairs.len(),
        0,
        "packed clear of the rest"
    );
    assert_undo_redo(&mut harness, &before, &after);
}

#[test]
fn with_live_unwrap_off_seam_edits_are_drawn_and_wait_for_u() {
    let mut harness = harness();
    let before = shown_uvs(&harness);
    let seams_before = harness.state().outcome.as_ref().unwrap().seam_edges.clone();
    harness.state_mut().send(Command::SetLiveUnwrap(false));
    harness.run_steps(1);
    // A seam across the body: the loop through one of its edges, marked from the edge mode.
    let topology = harness.state().document.topology.clone();
    let layout = harness.state().outcome.as_ref().unwrap().layout.clone();
    let charts = charts_by_size(&harness);
    let inner = (0..topology.edges.len() as u32)
        .find(|&e| {
            let faces = topology.edge_faces(e);
            faces.len() == 2
                && faces
                    .iter()
                    .all(|&f| layout.face_chart[f as usize] == charts[0])
                && seams_before.binary_search(&e).is_err()
        })
        .unwrap();
    harness.state_mut().send(Command::ToggleSeam(inner));
    settle(&mut harness);
    assert_eq!(shown_uvs(&harness), before, "the layout waits");
    assert!(harness.state().settings.seams.edges().contains(&inner));
    assert!(
        harness.state().status.contains("wait for U"),
        "{}",
        harness.state().status
    );
    let method = harness.state().settings.method;
    harness.state_mut().send(Command::Unwrap(method));
    settle(&mut harness);
    let outcome = harness.state().outcome.as_ref().unwrap();
    assert!(
        outcome.seam_edges.contains(&inner),
        "U cuts the waiting seam"
    );
    assert_ne!(shown_uvs(&harness), before);
}

#[test]
fn edges_are_selected_by_click_and_loop_and_marked_or_cleared_with_ctrl_e() {
    let mut harness = harness();
    let seams_before = harness.state().outcome.as_ref().unwrap().seam_edges.clone();
    let charts = charts_by_size(&harness);
    harness.key_press(Key::Num2);
    harness.run_steps(1);
    // Click the body's middle face in the UV panel: the edge nearest the pointer.
    let layout = harness.state().outcome.as_ref().unwrap().layout.clone();
    let body: Vec<usize> = (0..layout.face_chart.len())
        .filter(|&f| layout.face_chart[f] == charts[0])
        .collect();
    let at = face_point(&harness, body[body.len() / 2]);
    click(&mut harness, at, Modifiers::NONE);
    let one: Vec<u32> = selected_edges(&harness);
    assert_eq!(one.len(), 1, "a click takes one edge");
    // Alt+click: the loop through that edge, along the mug's rings.
    click(&mut harness, at, Modifiers::ALT);
    let loop_edges = selected_edges(&harness);
    assert!(loop_edges.len() > 4, "a loop of {} edges", loop_edges.len());
    assert!(loop_edges.contains(&one[0]));
    snapshot(&mut harness, "edge_loop_selected");
    let_undo_keep(&mut harness);

    harness.key_press_modifiers(Modifiers::COMMAND, Key::E);
    harness.run_steps(2);
    assert!(
        harness.state().unwrapping.menu.is_some(),
        "Ctrl+E opens the seam menu"
    );
    harness.get_by_label("Mark seam").click();
    harness.run_steps(1);
    settle(&mut harness);
    let marked = harness.state().outcome.as_ref().unwrap().seam_edges.clone();
    for e in &loop_edges {
        assert!(marked.binary_search(e).is_ok(), "edge {e} is a seam");
    }
    snapshot(&mut harness, "edge_loop_marked");
    let_undo_keep(&mut harness);

    // Clear seam on the same selection gives the seams of before.
    harness.state_mut().send(Command::SeamMenu);
    harness.run_steps(2);
    harness.get_by_label("Clear seam").click();
    harness.run_steps(1);
    settle(&mut harness);
    let cleared = harness.state().outcome.as_ref().unwrap().seam_edges.clone();
    for e in &loop_edges {
        assert!(cleared.binary_search(e).is_err(), "edge {e} is no seam");
    }
    let_undo_keep(&mut harness);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    settle(&mut harness);
    assert_eq!(
        harness.state().outcome.as_ref().unwrap().seam_edges,
        marked,
        "undo"
    );
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    settle(&mut harness);
    assert_eq!(
        harness.state().outcome.as_ref().unwrap().seam_edges,
        seams_before,
        "undo again"
    );
    harness.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    settle(&mut harness);
    assert_eq!(
        harness.state().outcome.as_ref().unwrap().seam_edges,
        marked,
        "redo"
    );
}

#[test]
fn seams_from_islands_make_the_layout_seams_the_users() {
    let mut harness = harness();
    let before = shown_uvs(&harness);
    let layout_seams = harness.state().outcome.as_ref().unwrap().seam_edges.clone();
    assert!(
        harness.state().settings.seams.edges().is_empty(),
        "automatic cuts at first"
    );
    harness
        .state_mut()
        .send(Command::EditSeams(uvlab::app::SeamEdit::FromIslands));
    settle(&mut harness);
    assert_eq!(harness.state().settings.seams.edges(), &layout_seams[..]);
    assert_eq!(shown_uvs(&harness), before, "the same cut, the same layout");
}

fn selected_edges(harness: &Harness<'static, UvlabApp>) -> Vec<u32> {
    let edges = &harness.state().islands.edges;
    (0..edges.len() as u32)
        .filter(|&e| edges[e as usize])
        .collect()
}

/// Each chart's UV box.
fn boxes(harness: &Harness<'static, UvlabApp>) -> Vec<(glam::DVec2, glam::DVec2)> {
    let layout = &harness.state().outcome.as_ref().unwrap().layout;
    let mut boxes = vec![(glam::DVec2::MAX, glam::DVec2::MIN); layout.chart_count];
    for (f, &c) in layout.face_chart.iter().enumerate() {
        for p in layout.face_uvs(FaceId::from_index(f)) {
            let b = &mut boxes[c as usize];
            *b = (b.0.min(p), b.1.max(p));
        }
    }
    boxes
}

#[test]
fn shift_w_aligns_the_selected_islands_and_undoes() {
    let mut harness = harness();
    let before = shown_uvs(&harness);
    harness.key_press(Key::A);
    harness.run_steps(1);
    let_undo_keep(&mut harness);
    let centre = harness
        .state()
        .uv_to_screen(glam::DVec2::splat(0.5))
        .unwrap();
    harness.hover_at(centre);
    harness.run_steps(1);
    harness.key_press_modifiers(Modifiers::SHIFT, Key::W);
    harness.run_steps(2);
    assert!(
        harness.state().unwrapping.menu.is_some(),
        "Shift+W opens the align menu"
    );
    harness
        .query_all_by_label("Align right")
        .last()
        .expect("the menu lists the alignments")
        .click();
    harness.run_steps(1);
    settle(&mut harness);
    let lefts: Vec<f64> = boxes(&harness).iter().map(|b| b.1.x).collect();
    assert!(lefts.len() >= 2);
    for x in &lefts {
        assert!((x - lefts[0]).abs() < 1e-9, "right sides {lefts:?}");
    }
    snapshot(&mut harness, "islands_aligned_right");
    let aligned = shown_uvs(&harness);
    assert_undo_redo(&mut harness, &before, &aligned);
}

#[test]
fn straighten_lays_a_chain_of_edges_on_a_line_without_folds_and_undoes() {
    let mut harness = harness();
    let before = shown_uvs(&harness);
    let charts = charts_by_size(&harness);
    let (mesh, topology) = {
        let d = &harness.state().document;
        (d.mesh.clone(), d.topology.clone())
    };
    // Six edges in a row along the body's border.
    let outcome = harness.state().outcome.as_ref().unwrap();
    let layout = outcome.layout.clone();
    let border: Vec<u32> = outcome
        .seam_edges
        .iter()
        .copied()
        .filter(|&e| {
            topology
                .edge_faces(e)
                .iter()
                .any(|&f| layout.face_chart[f as usize] == charts[0])
        })
        .collect();
    let mut chain = vec![border[border.len() / 2]];
    let mut end = topology.edges[chain[0] as usize][1];
    while chain.len() < 6 {
        let next = border
            .iter()
            .copied()
            .find(|e| !chain.contains(e) && topology.edges[*e as usize].contains(&end))
            .expect("the border goes on");
        let [a, b] = topology.edges[next as usize];
        end = if a == end { b } else { a };
        chain.push(next);
    }
    harness.key_press(Key::Num2);
    harness.run_steps(1);
    let mut selected = vec![false; topology.edges.len()];
    for &e in &chain {
        selected[e as usize] = true;
    }
    harness.state_mut().islands.edges = selected;
    let_undo_keep(&mut harness);
    harness
        .state_mut()
        .send(Command::Align(uvlab::app::AlignKind::Straighten));
    settle(&mut harness);
    let outcome = harness.state().outcome.as_ref().unwrap();
    assert_eq!(
        outcome.report.flipped_triangles,
        0,
        "{}",
        harness.state().status
    );
    // The chain's vertices, on the body's side, lie on one line.
    let uv_on_body = |v: u32| {
        let f = *topology
            .vertex_faces(v)
            .iter()
            .find(|&&f| layout.face_chart[f as usize] == charts[0])
            .unwrap();
        outcome.layout.uv(mesh.corner_of(FaceId(f), v).unwrap())
    };
    let points: Vec<glam::DVec2> = chain
        .iter()
        .flat_map(|&e| topology.edges[e as usize])
        .map(uv_on_body)
        .collect();
    let (p, q) = (points[0], points[points.len() - 1]);
    let length = points.iter().map(|x| x.distance(p)).fold(0.0, f64::max);
    for x in &points {
        let off = (q - p).perp_dot(*x - p).abs() / (q - p).length().max(length);
        assert!(off < 1e-9, "{x} is {off} off the line");
    }
    assert_ne!(shown_uvs(&harness), before);
    snapshot(&mut harness, "edges_straightened");
    let straightened = shown_uvs(&harness);
    assert_undo_redo(&mut harness, &before, &straightened);
}

#[test]
fn a_lasso_drawn_with_ctrl_right_drag_selects_the_island_inside_it() {
    let mut harness = harness();
    let charts = charts_by_size(&harness);
    let (lo, hi) = boxes(&harness)[charts[1] as usize];
    // Within the handle's box (clear of the body beside it), point by point as a hand draws.
    let (centre, half) = (0.5 * (lo + hi), 0.3 * (hi - lo));
    let points: Vec<egui::Pos2> = (0..=24)
        .map(|k| {
            let t = k as f64 / 24.0 * std::f64::consts::TAU;
            let (c, s) = (t.cos(), t.sin());
            // A rounded square.
            let d = glam::DVec2::new(c.signum() * c.abs().sqrt(), s.signum() * s.abs().sqrt());
            harness.state().uv_to_screen(centre + half * d).unwrap()
        })
        .collect();
    let ctrl = Modifiers::COMMAND;
    harness.hover_at(points[0]);
    harness.run_steps(1);
    harness.event(egui::Event::ModifiersChanged(ctrl));
    let button = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Secondary,
        pressed,
        modifiers: ctrl,
    };
    harness.event(button(points[0], true));
    harness.run_steps(1);
    for &p in &points[1..] {
        harness.event(egui::Event::PointerMoved(p));
        harness.run_steps(1);
        assert!(
            harness.state().islands.lasso.is_some(),
            "the lasso is drawn"
        );
    }
    snapshot(&mut harness, "lasso_drawn");
    harness.event(button(*points.last().unwrap(), false));
    harness.run_steps(1);

    harness.event(egui::Event::ModifiersChanged(Modifiers::NONE));
    harness.run_steps(1);
    let selected = harness.state().selected_charts();
    assert!(
        selected[charts[1] as usize],
        "the handle is inside the lasso"
    );
    assert!(!selected[charts[0] as usize], "the body is not");
}

#[test]
fn pack_selected_packs_only_the_selected_island_and_undoes() {
    let mut harness = harness();
    let charts = charts_by_size(&harness);
    let layout = harness.state().outcome.as_ref().unwrap().layout.clone();
    let faces_of = |chart: u32| -> Vec<usize> {
        (0..layout.face_chart.len())
            .filter(|&f| layout.face_chart[f] == chart)
            .collect()
    };
    let (body, handle) = (faces_of(charts[0]), faces_of(charts[1]));
    // Unpacked, the islands lie side by side out of the square: packing the handle alone
    // must leave the body there.
    harness.state_mut().send(Command::SetPacking(false));
    settle(&mut harness);
    let at = face_point(&harness, handle[handle.len() / 2]);
    click(&mut harness, at, Modifiers::NONE);
    let moved = shown_uvs(&harness);
    let_undo_keep(&mut harness);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::P);
    settle(&mut harness);
    let packed = shown_uvs(&harness);
    // Held by its placement (a fitted map, so to rounding, not bit for bit).
    for &f in &body {
        for k in 3 * f..3 * f + 3 {
            assert!(
                (packed[k] - moved[k]).length() < 1e-12,
                "the unselected body stays: corner {k} {} -> {}",
                moved[k],
                packed[k]
            );
        }
    }
    for &f in &handle {
        for uv in &packed[3 * f..3 * f + 3] {
            assert!(uv.cmpge(glam::DVec2::ZERO).all() && uv.cmple(glam::DVec2::ONE).all());
        }
    }
    assert_eq!(
        harness
            .state()
            .outcome
            .as_ref()
            .unwrap()
            .overlapping_pairs
            .len(),
        0
    );
    assert_undo_redo(&mut harness, &moved, &packed);
}
