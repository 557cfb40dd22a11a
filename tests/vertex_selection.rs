//! Vertex select mode (1) in the window, driven with keys and clicks as a user would: a click
//! and Shift+click take vertices, L their island, Ctrl+= and Ctrl+− grow and shrink, A / Alt+A
//! / Ctrl+I all, none and the others, B a box; Ctrl+E marks the edges between selected
//! vertices, Shift+P pins them where they are shown and Alt+P unpins them, each undone and
//! redone.

mod support;

use egui::{Key, Modifiers};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use support::{charts_by_size, click, harness, let_undo_keep, settle, snapshot};
use uvlab::app::UvlabApp;
use uvlab::mesh::VertexId;

/// The UV panel's point on vertex `v`, a pixel into the face `face` around it (so the click
/// hits a face with that corner).
fn vertex_point(harness: &Harness<'static, UvlabApp>, v: u32, face: usize) -> egui::Pos2 {
    let state = harness.state();
    let at = state
        .uv_to_screen(state.current_uv(VertexId(v)).unwrap())
        .unwrap();
    let layout = &state.outcome.as_ref().unwrap().layout;
    let [a, b, c] = layout.face_uvs(uvlab::mesh::FaceId::from_index(face));
    let centre = state.uv_to_screen((a + b + c) / 3.0).unwrap();
    at + (centre - at).normalized() * 1.5
}

fn click_vertex(
    harness: &mut Harness<'static, UvlabApp>,
    v: u32,
    face: usize,
    modifiers: Modifiers,
) {
    let at = vertex_point(harness, v, face);
    click(harness, at, modifiers);
}

fn selected(harness: &Harness<'static, UvlabApp>) -> Vec<u32> {
    let vertices = &harness.state().islands.vertices;
    (0..vertices.len() as u32)
        .filter(|&v| vertices[v as usize])
        .collect()
}

/// A face in the middle of the body (the largest island) whose corners are all inside it, with
/// its corners.
fn body_face(harness: &Harness<'static, UvlabApp>) -> (usize, [u32; 3]) {
    let state = harness.state();
    let layout = &state.outcome.as_ref().unwrap().layout;
    let body = charts_by_size(harness)[0];
    let mesh = &state.document.mesh;
    let topology = &state.document.topology;
    let inside = |v: u32| {
        topology
            .vertex_faces(v)
            .iter()
            .all(|&f| layout.face_chart[f as usize] == body)
    };
    let faces: Vec<usize> = (0..mesh.face_count())
        .filter(|&f| layout.face_chart[f] == body && mesh.triangles[f].iter().all(|&v| inside(v)))
        .collect();
    let face = faces[faces.len() / 2];
    (face, mesh.triangles[face])
}

#[test]
fn vertices_are_selected_by_click_linked_grow_and_all() {
    let mut harness = harness();
    harness.key_press(Key::Num1);
    harness.run_steps(1);
    let (face, [a, b, _]) = body_face(&harness);
    click_vertex(&mut harness, a, face, Modifiers::NONE);
    assert_eq!(selected(&harness), vec![a], "a click takes the vertex");
    click_vertex(&mut harness, b, face, Modifiers::SHIFT);
    let mut both = vec![a, b];
    both.sort_unstable();
    assert_eq!(selected(&harness), both, "Shift adds");
    click_vertex(&mut harness, a, face, Modifiers::SHIFT);
    assert_eq!(
        selected(&harness),
        vec![b],
        "Shift on a selected vertex takes it away"
    );

    // Grow by the ring of edges, shrink back to the one vertex.
    let topology = harness.state().document.topology.clone();
    let ring: Vec<u32> = topology
        .edges
        .iter()
        .filter(|e| e.contains(&b))
        .map(|e| if e[0] == b { e[1] } else { e[0] })
        .collect();
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Equals);
    harness.run_steps(1);
    let mut grown = ring.clone();
    grown.push(b);
    grown.sort_unstable();
    assert_eq!(
        selected(&harness),
        grown,
        "grown by the vertices joined to it"
    );
    // The faces with three selected vertices are the selected faces: the fan around b.
    let faces = &harness.state().islands.selected;
    assert_eq!(
        faces.iter().filter(|&&s| s).count(),
        topology.vertex_faces(b).len(),
        "the fan round the vertex is selected"
    );
    snapshot(&mut harness, "vertices_grown");
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Minus);
    harness.run_steps(1);
    assert_eq!(selected(&harness), vec![b], "shrunk back");

    // L: every vertex of the vertex's island; the selected faces are the island's.
    harness.key_press(Key::L);
    harness.run_steps(1);
    let state = harness.state();
    let layout = &state.outcome.as_ref().unwrap().layout;
    let body = charts_by_size(&harness)[0];
    let mut island: Vec<u32> = (0..layout.face_chart.len())
        .filter(|&f| layout.face_chart[f] == body)
        .flat_map(|f| state.document.mesh.triangles[f])
        .collect();
    island.sort_unstable();
    island.dedup();
    assert_eq!(selected(&harness), island, "L takes the island's vertices");
    let island_faces: Vec<bool> = layout.face_chart.iter().map(|&c| c == body).collect();
    assert_eq!(state.islands.selected, island_faces);

    let count = harness.state().document.mesh.vertex_count();
    harness.key_press_modifiers(Modifiers::COMMAND, Key::I);
    harness.run_steps(1);
    assert_eq!(
        selected(&harness).len(),
        count - island.len(),
        "Ctrl+I inverts"
    );
    harness.key_press_modifiers(Modifiers::ALT, Key::A);
    harness.run_steps(1);
    assert!(selected(&harness).is_empty(), "Alt+A selects none");
    harness.key_press(Key::A);
    harness.run_steps(1);
    assert_eq!(selected(&harness).len(), count, "A selects all");

    // Out of vertex mode the dots go; back in, the selected faces' vertices come back.
    harness.key_press(Key::Num3);
    harness.run_steps(1);
    assert!(harness.state().islands.vertices.is_empty());
    harness.key_press(Key::Num1);
    harness.run_steps(1);
    assert_eq!(selected(&harness).len(), count);
}

#[test]
fn a_box_takes_the_vertices_inside_it() {
    let mut harness = harness();
    harness.key_press(Key::Num1);
    harness.run_steps(1);
    let (face, _) = body_face(&harness);
    let state = harness.state();
    let [p, q, r] = state
        .outcome
        .as_ref()
        .unwrap()
        .layout
        .face_uvs(uvlab::mesh::FaceId::from_index(face));
    let centre = (p + q + r) / 3.0;
    let (lo, hi) = (centre - 0.04, centre + 0.04);
    let (from, to) = (
        state.uv_to_screen(glam::DVec2::new(lo.x, hi.y)).unwrap(),
        state.uv_to_screen(glam::DVec2::new(hi.x, lo.y)).unwrap(),
    );
    harness.hover_at(from);
    harness.key_press(Key::B);
    harness.run_steps(1);
    support::drag(&mut harness, &[from, from.lerp(to, 0.5), to]);
    harness.run_steps(2);
    let chosen = selected(&harness);
    assert!(chosen.len() > 3, "{} vertices in the box", chosen.len());
    // Each has a copy in the box, and every vertex with a copy in it is taken.
    let state = harness.state();
    let layout = &state.outcome.as_ref().unwrap().layout;
    let corners = state.document.mesh.triangles.iter().flatten();
    let mut inside: Vec<u32> = corners
        .zip(&layout.corner_uvs)
        .filter(|(_, uv)| uv.cmpge(lo).all() && uv.cmple(hi).all())
        .map(|(&v, _)| v)
        .collect();
    inside.sort_unstable();
    inside.dedup();
    assert_eq!(chosen, inside);
}

#[test]
fn ctrl_e_marks_the_edge_between_selected_vertices_and_shift_p_pins_them() {
    let mut harness = harness();
    harness.key_press(Key::Num1);
    harness.run_steps(1);
    let (face, [a, b, _]) = body_face(&harness);
    click_vertex(&mut harness, a, face, Modifiers::NONE);
    click_vertex(&mut harness, b, face, Modifiers::SHIFT);
    let edge = harness.state().document.topology.find_edge(a, b).unwrap();
    let_undo_keep(&mut harness);

    // The seams asked for (a lone edge inside an island cuts nothing, so the layout's seams
    // would not show it).
    let seams = |h: &Harness<'static, UvlabApp>| h.state().settings.seams.edges().to_vec();
    let layout_seams = harness.state().outcome.as_ref().unwrap().seam_edges.clone();
    let before = seams(&harness);
    assert!(before.binary_search(&edge).is_err());
    harness.key_press_modifiers(Modifiers::COMMAND, Key::E);
    harness.run_steps(2);
    harness.get_by_label("Mark seam").click();
    harness.run_steps(1);
    settle(&mut harness);
    // The layout's seams become the user's, with the edge.
    let mut marked = layout_seams.clone();
    marked.insert(layout_seams.binary_search(&edge).unwrap_err(), edge);
    assert_eq!(
        seams(&harness),
        marked,
        "the edge between them, and only it, is marked"
    );
    let_undo_keep(&mut harness);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    settle(&mut harness);
    assert_eq!(seams(&harness), before, "undo");
    harness.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    settle(&mut harness);
    assert_eq!(seams(&harness), marked, "redo");
    let_undo_keep(&mut harness);

    // Shift+P: both pinned where they are shown; the layout does not move.
    let shown = |h: &Harness<'static, UvlabApp>, v| h.state().current_uv(VertexId(v)).unwrap();
    let (at_a, at_b) = (shown(&harness, a), shown(&harness, b));
    let pinned = |h: &Harness<'static, UvlabApp>, v| {
        h.state()
            .settings
            .pins
            .iter()
            .any(|p| p.vertex == VertexId(v))
    };
    harness.key_press_modifiers(Modifiers::SHIFT, Key::P);
    harness.run_steps(1);
    settle(&mut harness);
    assert!(
        pinned(&harness, a) && pinned(&harness, b),
        "Shift+P pins them"
    );
    assert!(shown(&harness, a).distance(at_a) < 1e-6 && shown(&harness, b).distance(at_b) < 1e-6);
    snapshot(&mut harness, "vertices_pinned");
    let_undo_keep(&mut harness);
    harness.key_press_modifiers(Modifiers::ALT, Key::P);
    harness.run_steps(1);
    settle(&mut harness);
    assert!(
        !pinned(&harness, a) && !pinned(&harness, b),
        "Alt+P unpins them"
    );
    let_undo_keep(&mut harness);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    settle(&mut harness);
    assert!(pinned(&harness, a) && pinned(&harness, b), "undo of unpin");
    harness.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    settle(&mut harness);
    assert!(
        !pinned(&harness, a) && !pinned(&harness, b),
        "redo of unpin"
    );
}

/// With many charts, automatic pins are drawn only for the selected islands and the one under
/// the pointer: two rings for each of a hundred charts covered both views.
#[test]
fn automatic_pins_of_many_charts_show_for_selected_islands_only() {
    use uvlab::app::Command;
    let mut harness = harness();
    harness
        .state_mut()
        .open(&uvlab::fixtures::shared_mesh_path("decimated-knight.obj"));
    settle(&mut harness);
    // A tight budget, for many charts.
    harness
        .state_mut()
        .send(Command::SetDistortionBudget(1.002));
    harness.state_mut().send(Command::SegmentCharts);
    settle(&mut harness);
    let automatic = |harness: &Harness<'static, UvlabApp>| {
        let markers = harness.state().pin_markers();
        markers.iter().filter(|m| m.2).count()
    };
    let (charts, every_automatic) = {
        let outcome = harness.state().outcome.as_ref().unwrap();
        let pins = &outcome.chart_pins;
        let every: usize = pins
            .iter()
            .filter(|p| p.automatic)
            .map(|p| p.pins.len())
            .sum();
        (pins.len(), every)
    };
    assert!(
        charts > uvlab::app::tools::AUTOMATIC_PINS_OF_EVERY_CHART_UP_TO,
        "{charts} charts"
    );
    assert!(
        every_automatic >= charts,
        "{every_automatic} automatic pins"
    );
    // Nothing selected: at most the hovered island's pins.
    assert!(automatic(&harness) <= 2, "{} shown", automatic(&harness));
    harness.state_mut().send(Command::SelectAll);
    settle(&mut harness);
    assert_eq!(automatic(&harness), every_automatic);
}
