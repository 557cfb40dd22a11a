//! Islands moved by hand: a moved chart sits exactly where its move puts it, the packer leaves
//! it there and packs the others clear of it, and a session with moves replays headless to
//! the same UVs, byte for byte.

mod common;

use common::{shared_mesh, stderr, uvlab};
use glam::DVec2;
use uvlab::mesh::Topology;
use uvlab::unwrap::island_moves::{Affine2, IslandMove};
use uvlab::unwrap::pipeline::{self, Outcome, Progress};
use uvlab::unwrap::{SeamChoice, Settings};

fn solve(mesh: &uvlab::mesh::TriMesh, topology: &Topology, settings: &Settings) -> Outcome {
    pipeline::compute(mesh, topology, settings, &Progress::default()).unwrap()
}

/// The smallest face of `chart`: the editor names a chart by it.
fn key_face(outcome: &Outcome, chart: u32) -> u32 {
    outcome
        .layout
        .face_chart
        .iter()
        .position(|&c| c == chart)
        .unwrap() as u32
}

/// Halftunnel cut along the seams of its segmentation (13 charts) and packed, and a move of
/// its largest chart: turned by 30° about the square's centre, shrunk to half and shifted
/// right out of the unit square.
fn moved_halftunnel() -> (
    uvlab::mesh::TriMesh,
    Topology,
    Settings,
    Outcome,
    u32,
    Affine2,
) {
    let mesh = uvlab::io::load(&shared_mesh("halftunnel.obj"))
        .unwrap()
        .mesh;
    let topology = Topology::build(&mesh);
    let segmented = Settings {
        seams: SeamChoice::Charts(Default::default()),
        ..Default::default()
    };
    // Hand seams, so that every method cuts the same charts.
    let settings = Settings {
        seams: SeamChoice::Edges {
            edges: solve(&mesh, &topology, &segmented).seam_edges,
        },
        ..Default::default()
    };
    let before = solve(&mesh, &topology, &settings);
    assert!(before.layout.chart_count >= 2, "the test needs charts");
    let chart = (0..before.layout.chart_count as u32)
        .max_by_key(|&c| before.layout.face_chart.iter().filter(|&&f| f == c).count())
        .unwrap();
    let user = Affine2::translation(DVec2::new(1.25, 0.0))
        .after(&Affine2::rotation_about(
            DVec2::splat(0.5),
            30f64.to_radians(),
        ))
        .after(&Affine2::scale_about(DVec2::splat(0.5), 0.5, 0.5));
    let face = key_face(&before, chart);
    let moved = Settings {
        moves: vec![IslandMove {
            face,
            transform: user.after(&before.chart_placements[chart as usize]),
            held: false,
        }],
        ..settings
    };
    (mesh, topology, moved, before, chart, user)
}

#[test]
fn a_moved_island_sits_where_the_move_put_it_and_the_rest_pack_around_it() {
    let (mesh, topology, moved, before, chart, user) = moved_halftunnel();
    let after = solve(&mesh, &topology, &moved);
    assert_eq!(after.layout.face_chart, before.layout.face_chart);
    let mut other_charts_in_square = true;
    for (corner, (&a, &b)) in before
        .layout
        .corner_uvs
        .iter()
        .zip(&after.layout.corner_uvs)
        .enumerate()
    {
        if before.layout.face_chart[corner / 3] == chart {
            // The user's map of what was shown, up to the rounding of the fitted placement.
            assert!(
                (user.apply(a) - b).length() < 1e-9,
                "corner {corner}: {b} instead of {}",
                user.apply(a)
            );
        } else {
            other_charts_in_square &= (0.0..=1.0).contains(&b.x) && (0.0..=1.0).contains(&b.y);
        }
    }
    assert!(other_charts_in_square, "the other charts stay packed");
    assert_eq!(after.report.overlapping_pairs, Some(0));
    assert_eq!(after.report.flipped_triangles, 0);
    // The moved chart's placement is its move; moving it again composes with it.
    assert_eq!(
        after.chart_placements[chart as usize],
        moved.moves[0].transform
    );
}

#[test]
fn a_move_survives_another_method() {
    let (mesh, topology, moved, _, chart, _) = moved_halftunnel();
    let harmonic = Settings {
        method: uvlab::unwrap::Method::Harmonic,
        ..moved.clone()
    };
    let after = solve(&mesh, &topology, &harmonic);
    // The chart is the harmonic map now, still carried right of the unit square.
    let xs: Vec<f64> = after
        .layout
        .corner_uvs
        .iter()
        .enumerate()
        .filter(|(k, _)| after.layout.face_chart[k / 3] == chart)
        .map(|(_, uv)| uv.x)
        .collect();
    assert!(xs.iter().all(|&x| x > 1.0), "the moved chart stays moved");
    assert_eq!(after.report.overlapping_pairs, Some(0));
}

#[test]
fn bad_moves_are_refused_with_their_reason() {
    let mesh = uvlab::io::load(&shared_mesh("spot.obj")).unwrap().mesh;
    let topology = Topology::build(&mesh);
    let collapse = Settings {
        moves: vec![IslandMove {
            face: 0,
            transform: Affine2([[1.0, 2.0, 0.0], [0.5, 1.0, 0.0]]),
            held: false,
        }],
        ..Default::default()
    };
    let error = pipeline::compute(&mesh, &topology, &collapse, &Progress::default())
        .err()
        .unwrap()
        .to_string();
    assert!(error.contains("island move 0 (face 0)"), "{error}");
    let outside = Settings {
        moves: vec![IslandMove {
            face: mesh.face_count() as u32,
            transform: Affine2::IDENTITY,
            held: false,
        }],
        ..Default::default()
    };
    let error = pipeline::compute(&mesh, &topology, &outside, &Progress::default())
        .err()
        .unwrap()
        .to_string();
    assert!(error.contains("the mesh has"), "{error}");
}

#[test]
fn a_session_with_moved_islands_replays_headless_to_the_same_uvs() {
    let (mesh, topology, moved, _, _, _) = moved_halftunnel();
    let in_process = solve(&mesh, &topology, &moved);
    let dir = tempfile::tempdir().unwrap();
    let session = dir.path().join("halftunnel.uvlab");
    let mesh_path = shared_mesh("halftunnel.obj");
    let file = uvlab::unwrap::session::describe(
        &session,
        Some(&mesh_path),
        &moved,
        &mesh,
        &topology,
        None,
    );
    assert_eq!(file.moves.len(), 1);
    uvlab::unwrap::session::save(&session, &file).unwrap();
    let out = dir.path().join("out.obj");
    let run = uvlab(&[
        "unwrap",
        "--session",
        session.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let written = uvlab::io::load(&out).unwrap().corner_uvs.unwrap();
    assert!(
        written == in_process.layout.corner_uvs,
        "the replay's UVs differ"
    );

    // A move naming a face the mesh does not have is one clear line.
    let text = std::fs::read_to_string(&session).unwrap();
    let mut value: serde_json::Value = serde_json::from_str(&text).unwrap();
    value["moves"][0]["face"] = serde_json::json!([0, 0, 0]);
    std::fs::write(&session, value.to_string()).unwrap();
    let run = uvlab(&[
        "unwrap",
        "--session",
        session.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(2));
    let message = stderr(&run);
    assert!(
        message.contains("island move 0 names the face (0, 0, 0)"),
        "{message}"
    );
}
