//! `uvlab info --json` on every public test mesh gives the counts its README lists.

mod common;

use common::{shared_mesh, stdout, uvlab};

struct Expected {
    file: &'static str,
    vertices: u64,
    faces: u64,
    boundary_loops: u64,
    euler: i64,
    genus: i64,
    components: u64,
}

const MESHES: [Expected; 6] = [
    Expected {
        file: "decimated-knight.obj",
        vertices: 502,
        faces: 1000,
        boundary_loops: 0,
        euler: 2,
        genus: 0,
        components: 1,
    },
    Expected {
        file: "halftunnel.obj",
        vertices: 831,
        faces: 1568,
        boundary_loops: 3,
        euler: -1,
        genus: 0,
        components: 1,
    },
    Expected {
        file: "spot.obj",
        vertices: 2930,
        faces: 5856,
        boundary_loops: 0,
        euler: 2,
        genus: 0,
        components: 1,
    },
    Expected {
        file: "fertility.obj",
        vertices: 4494,
        faces: 9000,
        boundary_loops: 0,
        euler: -6,
        genus: 4,
        components: 1,
    },
    Expected {
        file: "camelhead.obj",
        vertices: 11381,
        faces: 22704,
        boundary_loops: 1,
        euler: 1,
        genus: 0,
        components: 1,
    },
    Expected {
        file: "armadillo.obj",
        vertices: 43243,
        faces: 86482,
        boundary_loops: 0,
        euler: 2,
        genus: 0,
        components: 1,
    },
];

#[test]
fn info_reports_the_readme_counts_for_every_shared_mesh() {
    for expected in &MESHES {
        let path = shared_mesh(expected.file);
        let output = uvlab(&["info", path.to_str().unwrap(), "--json"]);
        assert!(
            output.status.success(),
            "{}: {}",
            expected.file,
            common::stderr(&output)
        );
        let json: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
        let name = expected.file;
        assert_eq!(json["vertices"], expected.vertices, "{name} vertices");
        assert_eq!(json["faces"], expected.faces, "{name} faces");
        assert_eq!(
            json["boundary_loops"], expected.boundary_loops,
            "{name} boundary loops"
        );
        assert_eq!(json["euler_characteristic"], expected.euler, "{name} χ");
        assert_eq!(json["genus"], expected.genus, "{name} genus");
        assert_eq!(json["components"], expected.components, "{name} components");
        // The README says none has these defects.
        for key in [
            "non_manifold_edges",
            "non_manifold_vertices",
            "degenerate_faces",
            "unreferenced_vertices",
            "duplicate_faces",
        ] {
            assert_eq!(json[key], 0, "{name} {key}");
        }
        // Edges follow from χ = V − E + F.
        let edges = expected.vertices as i64 + expected.faces as i64 - expected.euler;
        assert_eq!(json["edges"], edges, "{name} edges");
    }
}

#[test]
fn text_info_names_the_topology() {
    let path = shared_mesh("halftunnel.obj");
    let output = uvlab(&["info", path.to_str().unwrap()]);
    assert!(output.status.success());
    let text = stdout(&output);
    assert!(text.contains("831 vertices, 1568 faces"), "{text}");
    assert!(text.contains("3 boundary loops"), "{text}");
    assert!(text.contains("no problems found"), "{text}");
}
