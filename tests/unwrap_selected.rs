//! Unwrap selected and live re-solves in the pipeline: faces not selected keep their UVs byte
//! for byte while the selected ones are unwrapped again with another method and packed around
//! them; a solve that reuses an earlier one's charts solves only the charts an edit touched and
//! gives the bytes a fresh solve gives; kept UVs go through a session unchanged.

mod common;

use common::shared_mesh;
use uvlab::mesh::{Topology, TriMesh};
use uvlab::unwrap::chart_cache::ChartCache;
use uvlab::unwrap::kept_uvs::unwrap_selected;
use uvlab::unwrap::pipeline::{self, Outcome, Progress};
use uvlab::unwrap::{Method, SeamChoice, Settings};

fn solve(mesh: &TriMesh, topology: &Topology, settings: &Settings) -> Outcome {
    pipeline::compute(mesh, topology, settings, &Progress::default()).unwrap()
}

/// Halftunnel cut along its segmentation's seams, packed.
fn halftunnel_in_charts() -> (TriMesh, Topology, Settings, Outcome) {
    let mesh = uvlab::io::load(&shared_mesh("halftunnel.obj"))
        .unwrap()
        .mesh;
    let topology = Topology::build(&mesh);
    let segmented = Settings {
        seams: SeamChoice::Charts(Default::default()),
        ..Default::default()
    };
    let settings = Settings {
        seams: SeamChoice::Edges {
            edges: solve(&mesh, &topology, &segmented).seam_edges,
        },
        ..Default::default()
    };
    let outcome = solve(&mesh, &topology, &settings);
    (mesh, topology, settings, outcome)
}

fn bits(outcome: &Outcome, face: usize) -> [u64; 6] {
    let c = &outcome.layout.corner_uvs[3 * face..3 * face + 3];
    [c[0].x, c[0].y, c[1].x, c[1].y, c[2].x, c[2].y].map(f64::to_bits)
}

#[test]
fn unwrap_selected_leaves_every_unselected_corner_byte_for_byte() {
    let (mesh, topology, settings, before) = halftunnel_in_charts();
    // Select the largest chart and a patch of a second one: part of an island is unwrapped
    // too, and the rest of that island stays.
    let layout = &before.layout;
    let size = |c: u32| layout.face_chart.iter().filter(|&&x| x == c).count();
    let mut charts: Vec<u32> = (0..layout.chart_count as u32).collect();
    charts.sort_by_key(|&c| std::cmp::Reverse(size(c)));
    let second: Vec<usize> = (0..mesh.face_count())
        .filter(|&f| layout.face_chart[f] == charts[1])
        .collect();
    let selected: Vec<bool> = (0..mesh.face_count())
        .map(|f| layout.face_chart[f] == charts[0] || second[..second.len() / 2].contains(&f))
        .collect();
    let asked = unwrap_selected(
        &mesh,
        &topology,
        &Settings {
            method: Method::Slim,
            ..settings.clone()
        },
        layout,
        &before.seam_edges,
        &selected,
    );
    let after = solve(&mesh, &topology, &asked);
    let mut changed = 0;
    for (f, &chosen) in selected.iter().enumerate() {
        if chosen {
            changed += usize::from(bits(&before, f) != bits(&after, f));
        } else {
            assert_eq!(
                bits(&before, f),
                bits(&after, f),
                "unselected face {f} moved"
            );
        }
    }
    let selected_count = selected.iter().filter(|&&s| s).count();
    assert!(
        changed > selected_count / 2,
        "{changed} of {selected_count}"
    );
    // The unwrapped faces went through SLIM, unflipped, and were packed clear of the rest.
    assert_eq!(after.report.flipped_triangles, 0);
    assert_eq!(
        after.overlapping_pairs.len(),
        0,
        "{:?}",
        after.overlapping_pairs
    );
    // Unwrapping everything again gives the first layout back.
    let all = unwrap_selected(
        &mesh,
        &topology,
        &settings,
        &after.layout,
        &after.seam_edges,
        &vec![true; mesh.face_count()],
    );
    assert!(all.kept.is_empty() && all.moves.is_empty());
}

/// An edge inside one of `outcome`'s charts that touches a seam (as a brush stroke begins).
fn edge_into_a_chart(topology: &Topology, outcome: &Outcome) -> u32 {
    let layout = &outcome.layout;
    (0..topology.edges.len() as u32)
        .find(|&e| {
            let faces = topology.edge_faces(e);
            faces.len() == 2
                && layout.face_chart[faces[0] as usize] == layout.face_chart[faces[1] as usize]
                && topology.edges[e as usize].iter().any(|&v| {
                    outcome
                        .seam_edges
                        .iter()
                        .any(|&s| topology.edges[s as usize].contains(&v))
                })
        })
        .expect("a chart edge touching a seam")
}

#[test]
fn a_reused_solve_solves_only_the_touched_charts_and_gives_the_fresh_bytes() {
    let (mesh, topology, settings, before) = halftunnel_in_charts();
    let mut cache = ChartCache::new();
    let progress = Progress::default();
    let first =
        pipeline::compute_reusing(&mesh, &topology, &settings, &progress, &mut cache).unwrap();
    assert_eq!(cache.solved, before.layout.chart_count);
    assert_eq!(first.layout.corner_uvs, before.layout.corner_uvs);
    // One more seam edge, inside a chart, from its border in: it touches one chart.
    let mut edges = settings.seams.edges().to_vec();
    edges.push(edge_into_a_chart(&topology, &before));
    edges.sort_unstable();
    let edited = Settings {
        seams: SeamChoice::Edges { edges },
        ..settings.clone()
    };
    let reused =
        pipeline::compute_reusing(&mesh, &topology, &edited, &progress, &mut cache).unwrap();
    assert_eq!(cache.solved, 1, "only the cut chart is solved again");
    assert_eq!(cache.reused, before.layout.chart_count - 1);
    let fresh = solve(&mesh, &topology, &edited);
    assert_eq!(reused.layout.corner_uvs, fresh.layout.corner_uvs);
    // Another method empties the cache: every chart is solved under it.
    let harmonic = Settings {
        method: Method::Harmonic,
        ..edited
    };
    pipeline::compute_reusing(&mesh, &topology, &harmonic, &progress, &mut cache).unwrap();
    assert_eq!(cache.solved, reused.layout.chart_count);
}

#[test]
fn packing_around_held_islands_again_gives_the_fresh_bytes() {
    // As the editor's live unwrap: packing on, every island but the edited one held where it
    // is, edits toggled on and off. The kept islands' cells come from the cache after the
    // first pack; the layout must be the one a fresh solve gives.
    let (mesh, topology, settings, _) = halftunnel_in_charts();
    let packed = Settings {
        pack: Some(Default::default()),
        ..settings
    };
    let before = solve(&mesh, &topology, &packed);
    let edge = edge_into_a_chart(&topology, &before);
    let touched = before.layout.face_chart[topology.edge_faces(edge)[0] as usize];
    let naming = uvlab::unwrap::island_moves::naming_faces(&before.layout);
    let moves: Vec<_> = (0..before.layout.chart_count)
        .filter(|&c| c as u32 != touched)
        .map(|c| uvlab::unwrap::island_moves::IslandMove {
            face: naming[c],
            transform: before.chart_placements[c],
            held: true,
        })
        .collect();
    let mut with_edge = packed.seams.edges().to_vec();
    with_edge.push(edge);
    with_edge.sort_unstable();
    let edits = [with_edge, packed.seams.edges().to_vec()].map(|edges| Settings {
        seams: SeamChoice::Edges { edges },
        moves: moves.clone(),
        ..packed.clone()
    });
    let mut cache = ChartCache::new();
    let progress = Progress::default();
    for turn in 0..4 {
        let edit = &edits[turn % 2];
        let reused =
            pipeline::compute_reusing(&mesh, &topology, edit, &progress, &mut cache).unwrap();
        let fresh = solve(&mesh, &topology, edit);
        assert_eq!(
            reused.layout.corner_uvs, fresh.layout.corner_uvs,
            "turn {turn}"
        );
        assert_eq!(reused.packing, fresh.packing);
        assert_eq!(reused.overlapping_pairs.len(), 0);
    }
    assert!(
        cache.obstacles.reused >= 3 * moves.len(),
        "held islands' cells reused: {} of {} charts",
        cache.obstacles.reused,
        moves.len()
    );
}

#[test]
fn kept_uvs_go_through_a_session_unchanged() {
    let (mesh, topology, settings, before) = halftunnel_in_charts();
    let selected: Vec<bool> = (0..mesh.face_count()).map(|f| f % 3 == 0).collect();
    let asked = unwrap_selected(
        &mesh,
        &topology,
        &settings,
        &before.layout,
        &before.seam_edges,
        &selected,
    );
    let dir = tempfile::tempdir().unwrap();
    let session_path = dir.path().join("kept.uvlab");
    let mesh_path = shared_mesh("halftunnel.obj");
    let file = uvlab::unwrap::session::describe(
        &session_path,
        Some(&mesh_path),
        &asked,
        &mesh,
        &topology,
        None,
    );
    uvlab::unwrap::session::save(&session_path, &file).unwrap();
    let text = std::fs::read_to_string(&session_path).unwrap();
    let read: uvlab::unwrap::session::SessionFile = serde_json::from_str(&text).unwrap();
    let back = uvlab::unwrap::session::settings_of(&session_path, &read, &mesh, &topology).unwrap();
    assert_eq!(back.kept, asked.kept);
    assert_eq!(back.moves, asked.moves);
    assert_eq!(
        solve(&mesh, &topology, &back).layout.corner_uvs,
        solve(&mesh, &topology, &asked).layout.corner_uvs
    );
}

#[test]
fn a_held_island_stays_put_when_a_chart_before_it_changes_width() {
    let (mesh, topology, settings, before) = halftunnel_in_charts();
    let layout = &before.layout;
    let last = layout.chart_count as u32 - 1;
    let face = layout.face_chart.iter().position(|&c| c == last).unwrap() as u32;
    let placement = before.chart_placements[last as usize];
    let moved = Settings {
        moves: vec![uvlab::unwrap::island_moves::IslandMove {
            face,
            transform: uvlab::unwrap::island_moves::Affine2::translation(glam::DVec2::new(
                1.5, 0.0,
            ))
            .after(&placement),
            held: false,
        }],
        ..settings.clone()
    };
    let first = solve(&mesh, &topology, &moved);
    // Charts 0 and 1 joined (the seams between them removed): the charts before the held
    // one take another width.
    let between = |e: &u32| {
        let mut charts: Vec<u32> = topology
            .edge_faces(*e)
            .iter()
            .map(|&f| layout.face_chart[f as usize])
            .collect();
        charts.sort_unstable();
        charts == [0, 1]
    };
    let mut edges = settings.seams.edges().to_vec();
    let count = edges.len();
    edges.retain(|e| !between(e));
    assert!(edges.len() < count, "charts 0 and 1 share a seam");
    let edited = Settings {
        seams: SeamChoice::Edges { edges },
        ..moved
    };
    let second = solve(&mesh, &topology, &edited);
    assert_ne!(
        first.layout.corner_uvs, second.layout.corner_uvs,
        "the edit changed the layout"
    );
    for f in 0..mesh.face_count() {
        if layout.face_chart[f] == last {
            assert_eq!(bits(&first, f), bits(&second, f), "held face {f}");
        }
    }
}
