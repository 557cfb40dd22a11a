//! The island tools in the window, driven with pointer and key events as a user would: select
//! by click, Shift-click, box, L, A / Alt+A / Ctrl+I; grab, rotate, scale and mirror with typed
//! values; cancel; undo and redo; pack again with Ctrl+P.

mod support;

use egui::{Key, Modifiers};
use egui_kittest::Harness;
use egui_kittest::kittest::{Queryable, by};
use glam::DVec2;
use support::{charts_by_size, click, harness, let_undo_keep, settle, shown_uvs, snapshot};
use uvlab::app::UvlabApp;
use uvlab::mesh::FaceId;

/// A point of the UV panel inside `chart` (the centre of its middle face).
fn point_in(harness: &Harness<'static, UvlabApp>, chart: u32) -> egui::Pos2 {
    let state = harness.state();
    let layout = &state.outcome.as_ref().unwrap().layout;
    let faces: Vec<usize> = (0..layout.face_chart.len())
        .filter(|&f| layout.face_chart[f] == chart)
        .collect();
    let [a, b, c] = layout.face_uvs(FaceId::from_index(faces[faces.len() / 2]));
    state.uv_to_screen((a + b + c) / 3.0).unwrap()
}

/// Alt+A, then Ctrl+P: every island packed again.
fn pack_all(harness: &mut Harness<'static, UvlabApp>) {
    harness.key_press_modifiers(Modifiers::ALT, Key::A);
    harness.run_steps(1);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::P);
    settle(harness);
}

fn selected(harness: &Harness<'static, UvlabApp>) -> Vec<bool> {
    harness.state().selected_charts()
}

fn chart_uvs(harness: &Harness<'static, UvlabApp>, chart: u32) -> Vec<DVec2> {
    let layout = &harness.state().outcome.as_ref().unwrap().layout;
    layout
        .corner_uvs
        .iter()
        .enumerate()
        .filter(|(k, _)| layout.face_chart[k / 3] == chart)
        .map(|(_, &uv)| uv)
        .collect()
}

#[test]
fn islands_are_selected_by_click_shift_click_box_and_keys() {
    let mut harness = harness();
    let charts = charts_by_size(&harness);
    let (body, handle) = (charts[0] as usize, charts[1] as usize);
    let at_body = point_in(&harness, body as u32);
    let at_handle = point_in(&harness, handle as u32);

    click(&mut harness, at_handle, Modifiers::NONE);
    assert!(selected(&harness)[handle]);
    assert!(!selected(&harness)[body]);
    // The faces of the island are selected, in the 3D view too (one selection for both).
    let faces = harness
        .state()
        .islands
        .selected
        .iter()
        .filter(|&&s| s)
        .count();
    let layout_faces = harness
        .state()
        .outcome
        .as_ref()
        .unwrap()
        .layout
        .face_chart
        .iter()
        .filter(|&&c| c as usize == handle)
        .count();
    assert_eq!(faces, layout_faces);
    snapshot(&mut harness, "island_selected");

    click(&mut harness, at_body, Modifiers::SHIFT);
    assert_eq!(selected(&harness), vec![true, true]);
    click(&mut harness, at_handle, Modifiers::SHIFT);
    assert!(!selected(&harness)[handle], "Shift-click takes away");
    click(&mut harness, at_handle, Modifiers::NONE);
    assert!(
        !selected(&harness)[body],
        "a click selects its island alone"
    );

    // Keys, with the pointer over the UV panel.
    harness.hover_at(at_body);
    harness.key_press_modifiers(Modifiers::ALT, Key::A);
    harness.run_steps(1);
    assert_eq!(selected(&harness), vec![false, false]);
    harness.key_press(Key::A);
    harness.run_steps(1);
    assert_eq!(selected(&harness), vec![true, true]);
    click(&mut harness, at_handle, Modifiers::NONE);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::I);
    harness.run_steps(1);
    assert!(selected(&harness)[body]);
    assert!(!selected(&harness)[handle]);
    harness.hover_at(at_handle);
    harness.run_steps(1);
    harness.key_press(Key::L);
    harness.run_steps(1);
    assert_eq!(
        selected(&harness),
        vec![true, true],
        "L adds the island under the pointer"
    );

    // B, then a drag around the handle's middle face only.
    harness.key_press_modifiers(Modifiers::ALT, Key::A);
    harness.run_steps(1);
    harness.key_press(Key::B);
    harness.run_steps(1);
    let from = at_handle - egui::vec2(6.0, 6.0);
    let to = at_handle + egui::vec2(6.0, 6.0);
    support::drag(&mut harness, &[from, at_handle, to]);
    assert!(selected(&harness)[handle]);
    assert!(!selected(&harness)[body]);
    // A click on nothing selects nothing.
    let (_, uv_rect, _) = harness.state().view_rects.unwrap();
    click(
        &mut harness,
        uv_rect.left_top() + egui::vec2(4.0, 4.0),
        Modifiers::NONE,
    );
    assert_eq!(selected(&harness), vec![false, false]);
}

#[test]
fn a_grab_with_a_typed_value_moves_its_island_exactly_and_undoes() {
    let mut harness = harness();
    let charts = charts_by_size(&harness);
    let handle = charts[1];
    let at_handle = point_in(&harness, handle);
    let before = shown_uvs(&harness);
    let handle_before = chart_uvs(&harness, handle);
    let body_before = chart_uvs(&harness, charts[0]);
    click(&mut harness, at_handle, Modifiers::NONE);
    let_undo_keep(&mut harness);

    // G, X (along U), 0.25, Enter.
    harness.key_press(Key::G);
    harness.run_steps(1);
    harness.key_press(Key::X);
    harness.event(egui::Event::Text("0.25".into()));
    harness.run_steps(1);
    assert!(
        harness.state().status.contains("typed 0.25"),
        "{}",
        harness.state().status
    );
    harness.key_press(Key::Enter);
    harness.run_steps(1);
    settle(&mut harness);
    // Both islands are held: the handle where it was put, the body where it was.
    assert_eq!(harness.state().settings.moves.len(), 2);
    for (a, b) in handle_before.iter().zip(chart_uvs(&harness, handle)) {
        assert!(
            (b - (*a + DVec2::new(0.25, 0.0))).length() < 1e-9,
            "{a} → {b}"
        );
    }
    for (a, b) in body_before.iter().zip(chart_uvs(&harness, charts[0])) {
        assert!((b - *a).length() < 1e-9, "the body stays: {a} → {b}");
    }
    snapshot(&mut harness, "island_moved");

    // One undo step back to the same bytes, and redo.
    let_undo_keep(&mut harness);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    settle(&mut harness);
    assert!(harness.state().settings.moves.is_empty());
    assert!(shown_uvs(&harness) == before, "undo gives the layout back");
    harness.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    settle(&mut harness);
    assert_eq!(harness.state().settings.moves.len(), 2);
    for (a, b) in handle_before.iter().zip(chart_uvs(&harness, handle)) {
        assert!((b - (*a + DVec2::new(0.25, 0.0))).length() < 1e-9);
    }

    // Ctrl+P with the handle selected packs the handle again around the body, held in place.
    harness.key_press_modifiers(Modifiers::COMMAND, Key::P);
    settle(&mut harness);
    assert_eq!(harness.state().settings.moves.len(), 1);
    for (a, b) in body_before.iter().zip(chart_uvs(&harness, charts[0])) {
        assert!((b - *a).length() < 1e-9);
    }
    let report = &harness.state().outcome.as_ref().unwrap().report;
    assert_eq!(report.overlapping_pairs, Some(0));
    assert!(
        report.inside_unit_square,
        "the handle is packed back into the square"
    );
    // With nothing selected, every island: the packed layout is back, byte for byte.
    pack_all(&mut harness);
    assert!(harness.state().settings.moves.is_empty());
    assert!(shown_uvs(&harness) == before);
}

#[test]
fn rotate_scale_and_mirror_take_typed_values_and_esc_cancels() {
    let mut harness = harness();
    let charts = charts_by_size(&harness);
    let handle = charts[1];
    let at_handle = point_in(&harness, handle);
    let before = shown_uvs(&harness);
    click(&mut harness, at_handle, Modifiers::NONE);

    // Esc leaves everything as it was, byte for byte, and no edit.
    harness.key_press(Key::G);
    harness.run_steps(1);
    harness.hover_at(at_handle + egui::vec2(80.0, 40.0));
    harness.run_steps(2);
    assert!(
        shown_uvs(&harness) != before,
        "the island follows the pointer"
    );
    harness.key_press(Key::Escape);
    harness.run_steps(2);
    assert!(shown_uvs(&harness) == before);
    assert!(harness.state().settings.moves.is_empty());
    // Back over the island: the pointer may have left the UV panel, and its keys with it.
    harness.hover_at(at_handle);
    harness.run_steps(1);

    // Each transform's map, read from the island's new corners: R 90 turns it a quarter
    // (determinant 1), S 0.5 halves it (1/4), mirror X flips it (−1).
    let handle_uvs = chart_uvs(&harness, handle);
    let centre_and_spread = |uvs: &[DVec2]| {
        let (lo, hi) = uvs.iter().fold((DVec2::MAX, DVec2::MIN), |(lo, hi), &p| {
            (lo.min(p), hi.max(p))
        });
        (0.5 * (lo + hi), hi - lo)
    };
    let (centre, spread) = centre_and_spread(&handle_uvs);
    for (keys, typed, check) in [
        (
            vec![(Modifiers::NONE, Key::R)],
            "90",
            Box::new(move |c: DVec2, s: DVec2| {
                (c - centre).length() < 1e-9 && (s - DVec2::new(spread.y, spread.x)).length() < 1e-9
            }) as Box<dyn Fn(DVec2, DVec2) -> bool>,
        ),
        (
            vec![(Modifiers::NONE, Key::S)],
            "0.5",
            Box::new(move |c: DVec2, s: DVec2| {
                (c - centre).length() < 1e-9 && (s - 0.5 * spread).length() < 1e-9
            }),
        ),
    ] {
        for (modifiers, key) in keys {
            harness.key_press_modifiers(modifiers, key);
        }
        harness.run_steps(1);
        harness.event(egui::Event::Text(typed.into()));
        harness.run_steps(1);
        harness.key_press(Key::Enter);
        settle(&mut harness);
        let (c, s) = centre_and_spread(&chart_uvs(&harness, handle));
        assert!(
            check(c, s),
            "{typed}: centre {c}, spread {s} (from {centre}, {spread})"
        );
        // Back to the packed layout for the next one.
        pack_all(&mut harness);
        assert!(shown_uvs(&harness) == before);
        let at = point_in(&harness, handle);
        click(&mut harness, at, Modifiers::NONE);
    }

    // Ctrl+M, then X: mirrored in U about its centre.
    let at = point_in(&harness, handle);
    harness.hover_at(at);
    harness.run_steps(1);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::M);
    harness.run_steps(1);
    harness.key_press(Key::X);
    harness.run_steps(1);
    settle(&mut harness);
    let moves = &harness.state().settings.moves;
    assert_eq!(moves.len(), 2);
    let negative = moves
        .iter()
        .filter(|m| m.transform.determinant() < 0.0)
        .count();
    assert_eq!(negative, 1, "one island mirrored");
    let mirrored = chart_uvs(&harness, handle);
    for (a, b) in handle_uvs.iter().zip(&mirrored) {
        let wanted = DVec2::new(2.0 * centre.x - a.x, a.y);
        assert!((*b - wanted).length() < 1e-9, "{a} → {b}, not {wanted}");
    }
    let report = &harness.state().outcome.as_ref().unwrap().report;
    assert_eq!(
        report.flipped_triangles, 0,
        "a mirrored chart is not flipped"
    );
}

#[test]
fn stitch_joins_two_islands_along_their_seam_without_flips_and_undoes() {
    let mut harness = harness();
    // A tight budget: small islands, which stitch without folding.
    harness
        .state_mut()
        .send(uvlab::app::Command::SetDistortionBudget(1.005));
    harness.state_mut().send(uvlab::app::Command::SegmentCharts);
    settle(&mut harness);
    let topology = harness.state().document.topology.clone();
    let (a, b, seam_before, charts_before) = {
        let outcome = harness.state().outcome.as_ref().unwrap();
        let chart_of = |f: u32| outcome.layout.face_chart[f as usize];
        // Two islands that share a seam, the smaller as small as any such pair has it (a
        // small island stitches without folding): a seam edge between different charts.
        let size = |c: u32| {
            outcome
                .layout
                .face_chart
                .iter()
                .filter(|&&x| x == c)
                .count()
        };
        let e = *outcome
            .seam_edges
            .iter()
            .filter(|&&e| {
                let faces = topology.edge_faces(e);
                faces.len() == 2 && chart_of(faces[0]) != chart_of(faces[1])
            })
            .min_by_key(|&&e| {
                let faces = topology.edge_faces(e);
                (size(chart_of(faces[0])).min(size(chart_of(faces[1]))), e)
            })
            .expect("the segmentation has neighbouring charts");
        let faces = topology.edge_faces(e);
        (
            chart_of(faces[0]),
            chart_of(faces[1]),
            outcome.seam_edges.clone(),
            outcome.layout.chart_count,
        )
    };
    let shared: Vec<u32> = {
        let layout = &harness.state().outcome.as_ref().unwrap().layout;
        seam_before
            .iter()
            .copied()
            .filter(|&e| {
                let faces = topology.edge_faces(e);
                let mut pair: Vec<u32> = faces
                    .iter()
                    .map(|&f| layout.face_chart[f as usize])
                    .collect();
                pair.sort_unstable();
                faces.len() == 2 && pair == [a.min(b), a.max(b)]
            })
            .collect()
    };
    assert!(!shared.is_empty());
    let at_a = point_in(&harness, a);
    let at_b = point_in(&harness, b);
    click(&mut harness, at_a, Modifiers::NONE);
    click(&mut harness, at_b, Modifiers::SHIFT);
    let_undo_keep(&mut harness);
    harness.key_press(Key::V);
    harness.run_steps(1);
    settle(&mut harness);

    snapshot(&mut harness, "islands_stitched");
    let outcome = harness.state().outcome.as_ref().unwrap();
    let layout = &outcome.layout;
    assert_eq!(
        layout.chart_count,
        charts_before - 1,
        "two islands became one"
    );
    let mesh = &harness.state().document.mesh;
    for &e in &shared {
        assert!(
            outcome.seam_edges.binary_search(&e).is_err(),
            "edge {e} is no seam now"
        );
        // Both sides of the stitched edge have one UV at each end.
        let faces = topology.edge_faces(e);
        for v in topology.edges[e as usize] {
            let uv = |f: u32| layout.uv(mesh.corner_of(FaceId(f), v).unwrap());
            assert_eq!(uv(faces[0]), uv(faces[1]), "edge {e}, vertex {v}");
        }
    }
    assert_eq!(
        outcome.report.flipped_triangles,
        0,
        "no flip introduced: {}",
        harness.state().status
    );

    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    settle(&mut harness);
    let outcome = harness.state().outcome.as_ref().unwrap();
    assert_eq!(outcome.seam_edges, seam_before, "undo gives the seams back");
    assert_eq!(outcome.layout.chart_count, charts_before);
    harness.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    settle(&mut harness);
    assert_eq!(
        harness.state().outcome.as_ref().unwrap().layout.chart_count,
        charts_before - 1,
        "redo stitches again"
    );
}

/// Each chart's texel density, √(UV area / surface area).
fn densities(harness: &Harness<'static, UvlabApp>) -> Vec<f64> {
    let state = harness.state();
    let layout = &state.outcome.as_ref().unwrap().layout;
    let mesh = &state.document.mesh;
    let mut uv = vec![0.0; layout.chart_count];
    let mut surface = vec![0.0; layout.chart_count];
    for (f, &c) in layout.face_chart.iter().enumerate() {
        let [a, b, d] = layout.face_uvs(FaceId::from_index(f));
        uv[c as usize] += 0.5 * (b - a).perp_dot(d - a).abs();
        surface[c as usize] += mesh.triangle_area(f);
    }
    uv.iter()
        .zip(&surface)
        .map(|(u, s)| (u / s).sqrt())
        .collect()
}

#[test]
fn average_scale_gives_the_islands_one_texel_density_again() {
    let mut harness = harness();
    let charts = charts_by_size(&harness);
    let (body, handle) = (charts[0] as usize, charts[1] as usize);
    let packed = densities(&harness);
    assert!(
        (packed[body] / packed[handle] - 1.0).abs() < 1e-9,
        "packing scales all alike"
    );
    // The handle shrunk to half by hand: half the density.
    let at_handle = point_in(&harness, handle as u32);
    click(&mut harness, at_handle, Modifiers::NONE);
    harness.key_press(Key::S);
    harness.run_steps(1);
    harness.event(egui::Event::Text("0.5".into()));
    harness.key_press(Key::Enter);
    harness.run_steps(1);
    settle(&mut harness);
    let shrunk = densities(&harness);
    assert!(
        (shrunk[handle] / shrunk[body] - 0.5).abs() < 1e-9,
        "{shrunk:?}"
    );
    let_undo_keep(&mut harness);

    // Ctrl+A on every island (none selected): one density, the area-weighted mean.
    harness.key_press_modifiers(Modifiers::ALT, Key::A);
    harness.run_steps(1);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::A);
    harness.run_steps(1);
    settle(&mut harness);
    let averaged = densities(&harness);
    assert!(
        (averaged[handle] / averaged[body] - 1.0).abs() < 1e-9,
        "{averaged:?}"
    );
    assert!(averaged[body] < shrunk[body] && averaged[body] > shrunk[handle]);
    assert_eq!(
        harness
            .state()
            .outcome
            .as_ref()
            .unwrap()
            .report
            .flipped_triangles,
        0
    );
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    settle(&mut harness);
    let undone = densities(&harness);
    assert!(
        (undone[handle] / undone[body] - 0.5).abs() < 1e-9,
        "undo: {undone:?}"
    );
}

#[test]
fn faces_are_selected_grown_shrunk_and_split_into_an_island() {
    let mut harness = harness();
    let charts_before = harness.state().outcome.as_ref().unwrap().layout.chart_count;
    let body = charts_by_size(&harness)[0];
    let at_body = point_in(&harness, body);
    let count = |harness: &Harness<'static, UvlabApp>| {
        harness
            .state()
            .islands
            .selected
            .iter()
            .filter(|&&s| s)
            .count()
    };
    harness.key_press(Key::Num3);
    harness.run_steps(1);
    click(&mut harness, at_body, Modifiers::NONE);
    assert_eq!(count(&harness), 1, "face mode: a click takes one face");
    let one = harness.state().islands.selected.clone();
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Equals);
    harness.run_steps(1);
    let grown = count(&harness);
    assert!((6..=16).contains(&grown), "one ring around a face: {grown}");
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Minus);
    harness.run_steps(1);
    assert!(
        harness.state().islands.selected == one,
        "shrink undoes a grow"
    );
    for _ in 0..3 {
        harness.key_press_modifiers(Modifiers::COMMAND, Key::Equals);
        harness.run_steps(1);
    }
    let patch = harness.state().islands.selected.clone();
    let_undo_keep(&mut harness);

    // Y: the patch becomes an island of its own.
    harness.key_press(Key::Y);
    harness.run_steps(1);
    settle(&mut harness);
    let outcome = harness.state().outcome.as_ref().unwrap();
    let layout = &outcome.layout;
    assert_eq!(layout.chart_count, charts_before + 1);
    let patch_charts: std::collections::BTreeSet<u32> = (0..patch.len())
        .filter(|&f| patch[f])
        .map(|f| layout.face_chart[f])
        .collect();
    assert_eq!(patch_charts.len(), 1, "the patch is one island");
    let chart = *patch_charts.first().unwrap();
    assert!(
        (0..patch.len()).all(|f| patch[f] == (layout.face_chart[f] == chart)),
        "and nothing else is in it"
    );
    assert_eq!(outcome.report.flipped_triangles, 0);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    settle(&mut harness);
    assert_eq!(
        harness.state().outcome.as_ref().unwrap().layout.chart_count,
        charts_before
    );
}

#[test]
fn a_files_own_uvs_are_kept_as_they_are_and_ctrl_p_repacks_them_keeping_their_shapes() {
    use uvlab::unwrap::pipeline::{Progress, compute};
    // A file with a layout of its own: the mug unwrapped, then shrunk into a corner of the
    // square, as no unwrap of the editor's would leave it.
    let document = uvlab::app::Document::default_mesh();
    let (mesh, topology) = (&document.mesh, &document.topology);
    let outcome = compute(mesh, topology, &Default::default(), &Progress::none()).unwrap();
    let file_uvs: Vec<DVec2> = outcome
        .layout
        .corner_uvs
        .iter()
        .map(|uv| *uv * 0.5 + DVec2::new(0.1, 0.05))
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mug_with_uvs.obj");
    uvlab::io::save(
        &path,
        &uvlab::io::ExportData {
            mesh,
            corner_uvs: Some(&file_uvs),
            face_charts: Some(&outcome.layout.face_chart),
            corner_normals: None,
        },
    )
    .unwrap();

    // The built-in mug has no UVs to keep: the command says so and changes nothing.
    let mut harness = harness();
    let before = harness.state().settings.clone();
    harness.state_mut().send(uvlab::app::Command::UseFileUvs);
    settle(&mut harness);
    assert_eq!(harness.state().settings, before);
    assert!(
        harness.state().status.contains("no UVs"),
        "{}",
        harness.state().status
    );

    harness.state_mut().open(&path);
    settle(&mut harness);
    assert_ne!(
        shown_uvs(&harness),
        file_uvs,
        "opened, the mesh is unwrapped as usual"
    );
    harness.get_by_label("Edit").click();
    harness.run_steps(2);
    harness
        .get(by().label_contains("Use the file's UVs"))
        .click();
    settle(&mut harness);
    let kept = shown_uvs(&harness);
    assert!(kept == file_uvs, "the file's UVs, byte for byte");
    let islands = harness.state().outcome.as_ref().unwrap().layout.chart_count;
    assert_eq!(islands, outcome.layout.chart_count);

    pack_all(&mut harness);
    let layout = harness.state().outcome.as_ref().unwrap().layout.clone();
    assert_eq!(layout.chart_count, islands);
    assert!(layout.corner_uvs != kept, "packed anew");
    let area = |uvs: &[DVec2]| -> f64 {
        uvs.chunks_exact(3)
            .map(|t| 0.5 * (t[1] - t[0]).perp_dot(t[2] - t[0]).abs())
            .sum()
    };
    assert!(
        area(&layout.corner_uvs) > 2.0 * area(&kept),
        "the square filled again"
    );
    assert!(
        layout
            .corner_uvs
            .iter()
            .all(|uv| (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y))
    );
    // Each island moved as a whole: every corner follows the similarity its first edge takes.
    for chart in 0..islands as u32 {
        let corners: Vec<usize> = (0..kept.len())
            .filter(|&k| layout.face_chart[k / 3] == chart)
            .collect();
        let (k0, k1) = (corners[0], corners[1]);
        let (e_in, e_out) = (
            kept[k1] - kept[k0],
            layout.corner_uvs[k1] - layout.corner_uvs[k0],
        );
        let scale = e_out.length() / e_in.length();
        let turn = DVec2::from_angle(e_in.perp_dot(e_out).atan2(e_in.dot(e_out)));
        for &k in &corners {
            let expected = layout.corner_uvs[k0] + turn.rotate(kept[k] - kept[k0]) * scale;
            assert!(
                (layout.corner_uvs[k] - expected).length() < 1e-9,
                "island {chart} kept its shape"
            );
        }
    }
}
