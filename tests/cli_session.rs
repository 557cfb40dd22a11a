//! Hand-written sessions through `uvlab unwrap --session` and `uvlab render --session`: seams
//! cut where listed, pins honoured exactly, clear errors.

mod common;

use common::{shared_mesh, stderr, uvlab};
use uvlab::mesh::{Topology, UvLayout};
use uvlab::seams::paths::{EdgeGraph, shortest_path};

#[test]
fn a_hand_written_session_with_seams_and_pins() {
    let dir = tempfile::tempdir().unwrap();
    let mesh_path = shared_mesh("spot.obj");
    let mesh = uvlab::io::load(&mesh_path).unwrap().mesh;
    let topology = Topology::build(&mesh);
    // A seam along the shortest path between two vertices, written as vertex pairs.
    let graph = EdgeGraph::new(&mesh, &topology);
    let path = shortest_path(&graph, &topology, 10, 1500).unwrap();
    let pairs: Vec<String> = path
        .iter()
        .map(|&e| {
            let [a, b] = topology.edges[e as usize];
            format!("[{a}, {b}]")
        })
        .collect();
    let session = dir.path().join("spot.uvlab");
    std::fs::write(
        &session,
        format!(
            r#"{{"version": 1, "mesh": "{}", "seams": [{}],
                "pins": [[10, 0.125, 0.25], [1500, 0.875, 0.75]], "method": "lscm"}}"#,
            mesh_path.display(),
            pairs.join(", ")
        ),
    )
    .unwrap();
    let out = dir.path().join("out.obj");
    let result = uvlab(&[
        "unwrap",
        "--session",
        session.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(result.status.success(), "{}", stderr(&result));
    let written = uvlab::io::load(&out).unwrap();
    let uvs = written.corner_uvs.unwrap();
    let layout = UvLayout::from_corner_uvs(&written.mesh, &topology, uvs.clone());
    // Every listed edge is a seam in the output.
    let seams = layout.seam_edges(&written.mesh, &topology);
    for e in &path {
        assert!(
            seams.binary_search(e).is_ok(),
            "edge {e} of the session is a seam"
        );
    }
    // The pins sit exactly where the session put them (the copy of each pinned vertex in the
    // wedge of its smallest face).
    for (vertex, uv) in [(10u32, [0.125, 0.25]), (1500, [0.875, 0.75])] {
        let face = *topology.vertex_faces(vertex).iter().min().unwrap() as usize;
        let corner = written.mesh.triangles[face]
            .iter()
            .position(|&v| v == vertex)
            .unwrap();
        let got = uvs[3 * face + corner];
        assert_eq!([got.x, got.y], uv, "pin on vertex {vertex}");
    }
}

#[test]
fn render_applies_a_session() {
    let dir = tempfile::tempdir().unwrap();
    let session = dir.path().join("mug.uvlab");
    std::fs::write(
        &session,
        r#"{"version": 1, "mesh": "builtin:mug.obj", "method": "harmonic"}"#,
    )
    .unwrap();
    let out = dir.path().join("mug.png");
    let result = uvlab(&[
        "render",
        "--session",
        session.to_str().unwrap(),
        "--size",
        "160x80",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(result.status.success(), "{}", stderr(&result));
    assert!(common::stdout(&result).contains("2 charts"));
    let image = image::open(&out).unwrap();
    assert_eq!((image.width(), image.height()), (160, 80));
}

#[test]
fn bad_sessions_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let mesh_path = shared_mesh("spot.obj");
    let out = dir.path().join("out.obj");
    let cases = [
        (
            r#"{"version": 1, "mesh": "nowhere.obj"}"#.to_string(),
            "nowhere.obj",
        ),
        (
            r#"{"version": 7, "mesh": "m.obj"}"#.to_string(),
            "version 7",
        ),
        (
            r#"{"version": 1, "mesh": "#.to_string(),
            "not a valid session",
        ),
        (
            format!(
                r#"{{"version": 1, "mesh": "{}", "seams": [[1, 99999]]}}"#,
                mesh_path.display()
            ),
            "seam 0 (1, 99999) is not an edge of the mesh (the mesh has 2930 vertices",
        ),
        (
            format!(
                r#"{{"version": 1, "mesh": "{}", "pins": [[99999, 0, 0]]}}"#,
                mesh_path.display()
            ),
            "pin 0 is on vertex 99999, but the mesh has 2930 vertices",
        ),
    ];
    for (i, (text, expected)) in cases.iter().enumerate() {
        let session = dir.path().join(format!("bad{i}.uvlab"));
        std::fs::write(&session, text).unwrap();
        let result = uvlab(&[
            "unwrap",
            "--session",
            session.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(result.status.code(), Some(2), "case {i}");
        let message = stderr(&result);
        assert!(message.contains(expected), "case {i}: {message}");
        assert!(
            message.contains(&format!("bad{i}.uvlab")),
            "case {i} names the file: {message}"
        );
        assert!(!out.exists(), "nothing is written on an error");
    }
}

#[test]
fn a_changed_mesh_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("m.obj");
    std::fs::copy(shared_mesh("decimated-knight.obj"), &mesh).unwrap();
    let session = dir.path().join("s.uvlab");
    std::fs::write(
        &session,
        r#"{"version": 1, "mesh": "m.obj", "mesh_hash": "fnv1a64:0000000000000000"}"#,
    )
    .unwrap();
    let out = dir.path().join("out.obj");
    let result = uvlab(&[
        "unwrap",
        "--session",
        session.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(result.status.success(), "{}", stderr(&result));
    assert!(
        stderr(&result).contains("changed since the session was saved"),
        "{}",
        stderr(&result)
    );
}
