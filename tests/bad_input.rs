//! Every kind of bad input gives one clear `error:` line naming the file, exit status 2, and
//! no panic; defective but readable meshes load and `info` reports what is wrong.

mod common;

use std::path::Path;

use common::{shared_mesh, stderr, stdout, uvlab, uvlab_within};

const EVERY_METHOD: [&str; 8] = [
    "lscm",
    "harmonic",
    "tutte",
    "mean-value",
    "scp",
    "abf",
    "arap",
    "slim",
];

/// `uvlab unwrap FILE -o OUT --seams charts --method METHOD`, under a minute's timeout.
fn unwrap_charts(file: &str, out: &Path, method: &str) -> std::process::Output {
    let args = [
        "unwrap",
        file,
        "-o",
        out.to_str().unwrap(),
        "--seams",
        "charts",
        "--method",
        method,
    ];
    uvlab_within(60, &args)
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> String {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path.to_str().unwrap().to_string()
}

/// Runs `uvlab info FILE` and checks the error contract; returns stderr.
fn expect_error(file: &str, must_mention: &[&str]) -> String {
    let output = uvlab(&["info", file]);
    let err = stderr(&output);
    assert_eq!(
        output.status.code(),
        Some(2),
        "{file}: status; stderr: {err}"
    );
    assert!(!err.contains("panicked"), "{file} panicked: {err}");
    assert!(err.starts_with("error: "), "{file}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(
        err.contains(Path::new(file).file_name().unwrap().to_str().unwrap()),
        "names the file: {err}"
    );
    for word in must_mention {
        assert!(err.contains(word), "{file}: expected '{word}' in: {err}");
    }
    err
}

#[test]
fn missing_path() {
    expect_error("/nonexistent/dir/model.obj", &["cannot read"]);
}

#[test]
fn empty_file() {
    let dir = tempfile::tempdir().unwrap();
    expect_error(&write(dir.path(), "empty.obj", b""), &["empty"]);
    expect_error(&write(dir.path(), "empty.glb", b""), &["empty"]);
}

#[test]
fn random_bytes() {
    let dir = tempfile::tempdir().unwrap();
    // A fixed pseudo-random sequence (xorshift), so the test is the same every run.
    let mut state = 0x2545F4914F6CDD1Du64;
    let bytes: Vec<u8> = (0..4096)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state as u8
        })
        .collect();
    expect_error(
        &write(dir.path(), "noise.obj", &bytes),
        &["not a text file"],
    );
    expect_error(&write(dir.path(), "noise.glb", &bytes), &[]);
    expect_error(&write(dir.path(), "noise.gltf", &bytes), &[]);
}

#[test]
fn text_that_is_not_obj() {
    let dir = tempfile::tempdir().unwrap();
    expect_error(
        &write(
            dir.path(),
            "notes.obj",
            b"hello world\nthis is not a mesh\n",
        ),
        &["no vertices and no faces"],
    );
    expect_error(
        &write(dir.path(), "points.obj", b"v 0 0 0\nv 1 0 0\n"),
        &["no faces"],
    );
}

#[test]
fn truncated_obj() {
    let dir = tempfile::tempdir().unwrap();
    let cut_in_face = write(
        dir.path(),
        "cut_face.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2",
    );
    expect_error(
        &cut_in_face,
        &["line 4", "face 0 has 2 vertices", "truncated"],
    );
    let cut_in_vertex = write(dir.path(), "cut_vertex.obj", b"v 0 0 0\nv 1 0 0\nv 0 1");
    expect_error(&cut_in_vertex, &["line 3", "vertex 2", "truncated"]);
    let cut_in_number = write(
        dir.path(),
        "cut_number.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/",
    );
    // "3/" is a complete index with an empty uv slot; the file loads.
    let output = uvlab(&["info", &cut_in_number]);
    assert!(output.status.success(), "{}", stderr(&output));
}

#[test]
fn face_index_out_of_range() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(
        dir.path(),
        "range.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9001\n",
    );
    expect_error(
        &file,
        &["face 1 (line 5) uses vertex 9001, but the file has 3 vertices"],
    );
    let zero = write(
        dir.path(),
        "zero.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
    );
    expect_error(&zero, &["line 4", "start at 1"]);
    let uv = write(
        dir.path(),
        "uv.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n",
    );
    expect_error(&uv, &["texture coordinate 2"]);
}

#[test]
fn nan_or_infinite_coordinate() {
    let dir = tempfile::tempdir().unwrap();
    let nan = write(
        dir.path(),
        "nan.obj",
        b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n",
    );
    expect_error(&nan, &["line 2", "vertex 1", "NaN or infinite"]);
    let inf = write(
        dir.path(),
        "inf.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n",
    );
    expect_error(&inf, &["line 3", "vertex 2"]);
}

#[test]
fn unknown_extension() {
    let dir = tempfile::tempdir().unwrap();
    expect_error(
        &write(dir.path(), "model.stl", b"solid x"),
        &["unknown file type", ".obj"],
    );
}

#[test]
fn gltf_without_triangles() {
    let dir = tempfile::tempdir().unwrap();
    let lines = br#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
        "meshes":[{"primitives":[{"attributes":{"POSITION":0},"mode":1}]}],
        "buffers":[{"byteLength":24,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAA"}],
        "bufferViews":[{"buffer":0,"byteLength":24}],
        "accessors":[{"bufferView":0,"componentType":5126,"count":2,"type":"VEC3","min":[0,0,0],"max":[1,0,0]}]}"#;
    expect_error(
        &write(dir.path(), "lines.gltf", lines),
        &["no triangle primitive"],
    );
    let no_meshes = br#"{"asset":{"version":"2.0"},"scenes":[{"nodes":[]}],"scene":0}"#;
    expect_error(
        &write(dir.path(), "nothing.gltf", no_meshes),
        &["no triangle primitive"],
    );
    // Found by fuzzing: the glTF crate's validation indexed a missing accessor and panicked.
    let missing_position = br#"{"asset":{"version":"2.0"},"accessors":[],
        "meshes":[{"primitives":[{"attributes":{"POSITION":5}}]}]}"#;
    expect_error(
        &write(dir.path(), "missing.gltf", missing_position),
        &[
            "mesh 0, primitive 0",
            "POSITION is accessor 5",
            "0 accessors",
        ],
    );
    let broken = br#"{"asset":{"version":"2.0"}, "meshes": [ "#;
    expect_error(
        &write(dir.path(), "broken.gltf", broken),
        &["not valid glTF"],
    );
}

#[test]
fn non_manifold_and_unreferenced_meshes_load_and_are_reported() {
    let dir = tempfile::tempdir().unwrap();
    // Three triangles on edge 1-2, plus an unused vertex 6.
    let file = write(
        dir.path(),
        "fin.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 1 1 1\nv -1 -1 0\nv 9 9 9\nf 1 2 3\nf 2 1 4\nf 2 1 5\nf 1 6 3\n",
    );
    let output = uvlab(&["info", &file, "--json"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let json: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    assert_eq!(json["non_manifold_edges"], 1);
    assert_eq!(json["unreferenced_vertices"], 1);
    assert_eq!(json["examples"]["unreferenced_vertices"][0], 6);
    assert_eq!(
        json["examples"]["non_manifold_edges"][0],
        serde_json::json!([0, 1])
    );
    let text = stdout(&uvlab(&["info", &file]));
    assert!(text.contains("1 non-manifold edges: edge 0"), "{text}");
    assert!(text.contains("1 unreferenced vertices: vertex 6"), "{text}");
}

#[test]
fn degenerate_mesh_loads_and_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(
        dir.path(),
        "flat.obj",
        b"v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\nf 1 1 4\n",
    );
    let output = uvlab(&["info", &file, "--json"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let json: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    assert_eq!(json["degenerate_faces"], 1);
    assert_eq!(json["faces_repeating_a_vertex"], 1);
}

/// Faces wound against their neighbours are flipped on load (and said so), so that cutting to
/// a disk sees the surface it is: before, `--seams auto` looped forever on these.
#[test]
fn faces_wound_the_other_way_are_flipped_and_said_so() {
    let dir = tempfile::tempdir().unwrap();
    let two = write(
        dir.path(),
        "two.obj",
        b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 2 0 0\nf 1 2 3\nf 2 3 4\n",
    );
    // halftunnel with five faces reversed.
    let text = std::fs::read_to_string(shared_mesh("halftunnel.obj")).unwrap();
    let mut faces_seen = 0;
    let reversed: String = text
        .lines()
        .map(|line| {
            if let Some(rest) = line.strip_prefix("f ") {
                faces_seen += 1;
                if faces_seen % 97 == 0 && faces_seen <= 5 * 97 {
                    let mut corners: Vec<&str> = rest.split_whitespace().collect();
                    corners.reverse();
                    return format!("f {}\n", corners.join(" "));
                }
            }
            format!("{line}\n")
        })
        .collect();
    let tunnel = write(dir.path(), "tunnel.obj", reversed.as_bytes());
    for (file, count) in [(&two, "1 face"), (&tunnel, "5 faces")] {
        for command in ["unwrap", "render"] {
            let out = dir.path().join(format!(
                "out-{command}.{}",
                if command == "render" { "png" } else { "obj" }
            ));
            let output = uvlab_within(
                60,
                &[
                    command,
                    file,
                    "-o",
                    out.to_str().unwrap(),
                    "--seams",
                    "auto",
                ],
            );
            let err = stderr(&output);
            assert!(output.status.success(), "{file} {command}: {err}");
            assert!(
                err.contains(&format!("flipped {count} wound against")),
                "{err}"
            );
            assert!(out.exists());
        }
    }
    // The same surface as the unflipped file: the same charts and no folds.
    let output = uvlab_within(
        60,
        &[
            "unwrap",
            &tunnel,
            "-o",
            dir.path().join("t.obj").to_str().unwrap(),
        ],
    );
    let report = stdout(&output);
    assert!(
        report.contains(" 0 flipped, 0 overlapping pairs"),
        "{report}"
    );
}

/// A normal that is not a number is not copied to the output: the normals are dropped, with a
/// warning naming the corner.
#[test]
fn non_finite_normals_are_dropped_not_copied() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(
        dir.path(),
        "vn.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn nan 0 1\nvn 0 0 1\nvn 0 0 1\nf 1//1 2//2 3//3\n",
    );
    let out = dir.path().join("out.obj");
    let output = uvlab_within(30, &["unwrap", &file, "-o", out.to_str().unwrap()]);
    let err = stderr(&output);
    assert!(output.status.success(), "{err}");
    assert!(
        err.contains(
            "normals dropped: corner 0 of face 0 has a normal that is not a finite number"
        ),
        "{err}"
    );
    let written = std::fs::read_to_string(&out).unwrap();
    assert!(!written.to_lowercase().contains("nan"), "{written}");
    assert!(!written.contains("\nvn "), "{written}");
}

/// A change made to a glTF's JSON.
type Mutation = dyn Fn(&mut serde_json::Value);

/// A one-triangle glTF with an embedded buffer, changed by `mutate`.
fn gltf_triangle(dir: &Path, name: &str, mutate: impl Fn(&mut serde_json::Value)) -> String {
    use base64::Engine as _;
    let mut buffer: Vec<u8> = [0f32, 0., 0., 1., 0., 0., 0., 1., 0.]
        .iter()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    buffer.extend([0u16, 1, 2, 0].iter().flat_map(|x| x.to_le_bytes()));
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&buffer)
    );
    let mut gltf = serde_json::json!({
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": buffer.len(), "uri": uri}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 6}
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}
        ],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
        "scene": 0
    });
    mutate(&mut gltf);
    write(dir, name, gltf.to_string().as_bytes())
}

/// Damaged or hostile glTF: one clear error each, never a panic, an abort, a hang or a read
/// outside the file's folder; a missing texture image does not stop the geometry loading.
#[test]
fn damaged_gltf_files_are_refused_with_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cases: Vec<(&str, Box<Mutation>, &str)> = vec![
        (
            "own_child.gltf",
            Box::new(|g| g["nodes"][0]["children"] = serde_json::json!([0])),
            "node 0 is its own ancestor",
        ),
        (
            "cycle.gltf",
            Box::new(|g| {
                g["nodes"] =
                    serde_json::json!([{"mesh": 0, "children": [1]}, {"mesh": 0, "children": [0]}])
            }),
            "its own ancestor",
        ),
        (
            "float_indices.gltf",
            Box::new(|g| g["accessors"][1]["componentType"] = 5126.into()),
            "indices must be Scalar of U8 or U16 or U32",
        ),
        (
            "past_end.gltf",
            Box::new(|g| g["accessors"][1]["count"] = 300.into()),
            "run past the end of buffer view 1",
        ),
        (
            "u16_positions.gltf",
            Box::new(|g| g["accessors"][0]["componentType"] = 5123.into()),
            "POSITION must be Vec3 of F32",
        ),
        (
            "two_corners.gltf",
            Box::new(|g| g["accessors"][1]["count"] = 2.into()),
            "2 corners in a triangle primitive, not a multiple of 3",
        ),
        (
            "sparse.gltf",
            Box::new(|g| {
                g["accessors"][0]["sparse"] = serde_json::json!({"count": 3_000_000_000u64,
                    "indices": {"bufferView": 1, "componentType": 5123}, "values": {"bufferView": 0}})
            }),
            "sparse part (3000000000 entries) does not fit",
        ),
        (
            "bad_data_uri.gltf",
            Box::new(|g| {
                g["buffers"][0]["uri"] = "data:application/octet-stream;base64,!!!!".into()
            }),
            "buffer 0: its data URI is not valid base64",
        ),
        (
            "escape.gltf",
            Box::new(|g| g["buffers"][0]["uri"] = "../../../../dev/zero".into()),
            "outside the glTF's folder",
        ),
        (
            "absolute.gltf",
            Box::new(|g| g["buffers"][0]["uri"] = "/dev/zero".into()),
            "outside the glTF's folder",
        ),
        (
            "short.gltf",
            Box::new(|g| g["buffers"][0]["byteLength"] = 4000.into()),
            "buffer 0 is 44 bytes long, but the file says 4000",
        ),
    ];
    for (name, mutate, expected) in cases {
        let file = gltf_triangle(d, name, mutate);
        let output = uvlab_within(30, &["info", &file]);
        let err = stderr(&output);
        assert_eq!(output.status.code(), Some(2), "{name}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(name),
            "{name}: {err}"
        );
        assert!(err.contains(expected), "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
    }
    // Geometry does not need the texture image, so a missing one is no reason to refuse.
    let textured = gltf_triangle(d, "textured.gltf", |g| {
        g["images"] = serde_json::json!([{"uri": "missing.png"}]);
        g["textures"] = serde_json::json!([{"source": 0}]);
    });
    let output = uvlab_within(30, &["info", &textured]);
    assert!(output.status.success(), "{}", stderr(&output));
    // An external buffer beside the file is read (and only its byteLength of it).
    let external = gltf_triangle(d, "external.gltf", |g| {
        g["buffers"][0]["uri"] = "tri%20angle.bin".into()
    });
    let embedded: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(gltf_triangle(d, "plain.gltf", |_| {})).unwrap(),
    )
    .unwrap();
    use base64::Engine as _;
    let uri = embedded["buffers"][0]["uri"].as_str().unwrap();
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(uri.split_once(";base64,").unwrap().1)
        .unwrap();
    std::fs::write(d.join("tri angle.bin"), [bytes, vec![0; 100]].concat()).unwrap();
    let output = uvlab_within(30, &["info", &external]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(
        stdout(&output).contains("3 vertices, 1 faces"),
        "{}",
        stdout(&output)
    );
}

/// A surface without area (a collinear strip) is refused by every method in words, not
/// written as every UV on one point nor failed as "not positive definite".
#[test]
fn a_surface_without_area_is_refused_by_every_method() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = String::new();
    for i in 0..9 {
        text += &format!("v {} 0 0\n", i % 3 + 3 * (i / 3));
    }
    for (a, b, c) in [
        (1, 2, 5),
        (1, 5, 4),
        (2, 3, 6),
        (2, 6, 5),
        (4, 5, 8),
        (4, 8, 7),
    ] {
        text += &format!("f {a} {b} {c}\n");
    }
    let file = write(dir.path(), "collinear.obj", text.as_bytes());
    let out = dir.path().join("out.obj");
    for method in [
        "tutte",
        "mean-value",
        "harmonic",
        "lscm",
        "scp",
        "slim",
        "arap",
        "abf",
    ] {
        let output = uvlab_within(
            30,
            &[
                "unwrap",
                &file,
                "-o",
                out.to_str().unwrap(),
                "--method",
                method,
            ],
        );
        let err = stderr(&output);
        assert_eq!(output.status.code(), Some(2), "{method}: {err}");
        assert!(
            err.contains("chart 0 (6 faces): it has no area: all its triangles are degenerate"),
            "{method}: {err}"
        );
        assert!(!out.exists(), "{method} wrote an output");
    }
}

/// A surface with area and, hanging from one of its vertices, a triangle with none (two of
/// its corners at one point, as scans leave behind): that triangle's chart is laid on a line
/// with a note, and the rest is unwrapped, under every method and with automatic charts,
/// instead of the whole unwrap failing for one triangle.
#[test]
fn a_chart_without_area_beside_one_with_area_is_laid_on_a_line() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = String::new();
    let n = 6;
    for i in 0..=n {
        for j in 0..=n {
            text += &format!("v {} {} {}\n", i, j, 0.1 * ((i * j) % 3) as f64);
        }
    }
    let at = |i: usize, j: usize| i * (n + 1) + j + 1;
    for i in 0..n {
        for j in 0..n {
            let (a, b, c, d) = (at(i, j), at(i, j + 1), at(i + 1, j), at(i + 1, j + 1));
            text += &format!("f {a} {b} {d}\nf {a} {d} {c}\n");
        }
    }
    // Two new vertices at one point, joined to vertex 1: a triangle with no area.
    let count = (n + 1) * (n + 1);
    text += &format!("v -2 -3 0\nv -2 -3 0\nf 1 {} {}\n", count + 1, count + 2);
    let file = write(dir.path(), "hanging.obj", text.as_bytes());
    let out = dir.path().join("out.obj");
    for (method, seams) in [
        ("lscm", "auto"),
        ("harmonic", "auto"),
        ("arap", "auto"),
        ("lscm", "charts"),
    ] {
        let output = uvlab_within(
            60,
            &[
                "unwrap",
                &file,
                "-o",
                out.to_str().unwrap(),
                "--method",
                method,
                "--seams",
                seams,
            ],
        );
        let err = stderr(&output);
        assert!(output.status.success(), "{method} {seams}: {err}");
        assert!(
            err.contains("it has no area (all its triangles are degenerate): laid on a line"),
            "{method} {seams}: {err}"
        );
        let surface = uvlab::io::load(&out).unwrap();
        let uvs = surface.corner_uvs.expect("UVs written");
        assert!(
            uvs.iter().all(|uv| uv.is_finite()
                && (0.0..=1.0).contains(&uv.x)
                && (0.0..=1.0).contains(&uv.y)),
            "{method} {seams}: every UV finite and in the square"
        );
        let last = surface.mesh.face_count() - 1;
        let [a, b, c] = [0, 1, 2].map(|k| uvs[3 * last + k]);
        assert_eq!(
            (b - a).perp_dot(c - a),
            0.0,
            "{method} {seams}: no area in UV"
        );
        // The triangle's two collapsed corners stay at one point; its third lies apart.
        assert!(
            (b - c).length() < 1e-12 && (a - b).length() > 1e-3,
            "{a} {b} {c}"
        );
    }
}

/// A glTF whose TEXCOORD_0 holds a NaN: the UVs are dropped with a warning naming the corner,
/// and `stats` shows that warning before saying the file has no UVs (found by fuzzing the
/// reader: the warning was kept but `stats` never printed it).
#[test]
fn stats_names_the_non_finite_uv_it_dropped() {
    use base64::Engine as _;
    let dir = tempfile::tempdir().unwrap();
    let mut buffer: Vec<u8> = [0f32, 0., 0., 1., 0., 0., 0., 1., 0.]
        .iter()
        .chain(&[0f32, 0., f32::NAN, 0., 0., 1.])
        .flat_map(|x| x.to_le_bytes())
        .collect();
    buffer.extend([0u16, 1, 2, 0].iter().flat_map(|x| x.to_le_bytes()));
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&buffer)
    );
    let gltf = serde_json::json!({
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": buffer.len(), "uri": uri}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 24},
            {"buffer": 0, "byteOffset": 60, "byteLength": 6}
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"},
            {"bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR"}
        ],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1},
                                    "indices": 2}]}],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
        "scene": 0
    });
    let file = write(dir.path(), "nan-uv.gltf", gltf.to_string().as_bytes());
    let output = uvlab_within(30, &["stats", &file]);
    let err = stderr(&output);
    assert_eq!(output.status.code(), Some(2), "{err}");
    assert!(
        err.contains("UVs dropped: corner 1 of face 0 has a UV that is not a finite number"),
        "{err}"
    );
    assert!(err.contains("the file has no UVs"), "{err}");
    assert!(!stdout(&output).to_lowercase().contains("nan"));
}

/// A zero-area face under `--seams charts` (found by fuzzing): the chart growing left it
/// without a label, and the merge step then sized a table by that label (u32::MAX) and
/// aborted. Now it joins a neighbour's chart, is never split off on its own (it has nothing
/// to flatten), and its vertex that lies on no face with area is placed along it
/// (`unwrap::flaps`), so every method unwraps the file.
#[test]
fn a_zero_area_face_under_charts_does_not_abort() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(
        dir.path(),
        "degenerate.obj",
        b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 3 4\nf 1 5 2\n",
    );
    let out = dir.path().join("out.obj");
    // Vertex 5 lies on the zero-area face only: every method solves the square without that
    // face and puts vertex 5 on the line through vertices 1 and 2, twice as far from 1.
    for method in EVERY_METHOD {
        let output = unwrap_charts(&file, &out, method);
        assert!(output.status.success(), "{method}: {}", stderr(&output));
        assert!(
            stdout(&output).contains(" 1 charts"),
            "{method}: {}",
            stdout(&output)
        );
        let written = uvlab::io::load(&out).unwrap();
        let uvs = written.corner_uvs.unwrap();
        let (uv1, uv5, uv2) = (uvs[6], uvs[7], uvs[8]);
        let expected = uv1 + (uv2 - uv1) * 2.0;
        assert!(
            uv5.distance(expected) < 1e-9,
            "{method}: {uv5} vs {expected}"
        );
    }
}

/// A strip of slivers 1e-7 high: LSCM and SLIM cannot factorize its system in floating point,
/// and say so naming the slivers and what to do; harmonic (a fixed boundary) unwraps it.
#[test]
fn slivers_are_named_when_they_break_the_factorization() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(
        dir.path(),
        "sliver.obj",
        b"v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1e-7 0\nv 1 1e-7 0\nv 2 1e-7 0\n\
          f 1 2 5\nf 1 5 4\nf 2 3 6\nf 2 6 5\n",
    );
    let out = dir.path().join("out.obj");
    let unwrap = |method: &str| {
        let args = [
            "unwrap",
            &file,
            "-o",
            out.to_str().unwrap(),
            "--method",
            method,
        ];
        uvlab_within(30, &args)
    };
    for method in ["lscm", "slim"] {
        let output = unwrap(method);
        assert_eq!(output.status.code(), Some(2), "{method}");
        let err = stderr(&output);
        assert!(
            err.contains("sliver.obj") && err.contains("4 of its triangles are slivers"),
            "{method}: {err}"
        );
        assert_eq!(err.lines().count(), 1, "{method}: {err}");
        assert!(!out.exists(), "{method}: an output was written");
    }
    let harmonic = unwrap("harmonic");
    assert!(harmonic.status.success(), "{}", stderr(&harmonic));
}

/// A strip whose middle column has its two vertices at one point: the triangles with area
/// left and right of it meet only through the two triangles with no area there, so LSCM
/// (two pins, both on one side) cannot factorize its system. With seams allowed (auto, the
/// default) the strip is cut there into two charts, and a note says why; with `--seams
/// none` LSCM refuses, naming the parts and a triangle with no area. Harmonic (a fixed
/// boundary) and charts unwrap it too.
#[test]
fn parts_held_together_only_by_triangles_with_no_area_are_cut_apart_or_named() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = String::new();
    for i in 0..6 {
        let top = if i == 2 { 0.0 } else { 0.2 };
        text += &format!("v {} 0 0\nv {} {top} 0\n", 0.1 * i as f64, 0.1 * i as f64);
    }
    for i in 0..5 {
        let [a, b, c, d] = [2 * i + 1, 2 * i + 2, 2 * i + 3, 2 * i + 4];
        text += &format!("f {a} {c} {d}\nf {a} {d} {b}\n");
    }
    let file = write(dir.path(), "pinched.obj", text.as_bytes());
    let out = dir.path().join("out.obj");
    let unwrap = |extra: &[&str]| {
        let mut args = vec!["unwrap", &file, "-o", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        uvlab_within(30, &args)
    };
    let refused = unwrap(&["--seams", "none"]);
    assert_eq!(refused.status.code(), Some(2));
    let err = stderr(&refused);
    assert!(
        err.contains("pinched.obj")
            && err.contains("its triangles with area form 2 parts")
            && err.contains("the first is face 2"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(!out.exists(), "an output was written");
    let cut = unwrap(&[]);
    assert!(cut.status.success(), "{}", stderr(&cut));
    assert!(
        stderr(&cut)
            .contains("a chart's triangles with area met only through triangles with no area")
            && String::from_utf8_lossy(&cut.stdout).contains("2 charts with lscm"),
        "{}",
        stderr(&cut)
    );
    for extra in [&[][..], &["--method", "harmonic"], &["--seams", "charts"]] {
        let output = unwrap(extra);
        assert!(output.status.success(), "{extra:?}: {}", stderr(&output));
        let stats = uvlab_within(30, &["stats", out.to_str().unwrap()]);
        let text = String::from_utf8_lossy(&stats.stdout);
        assert!(
            text.contains("0 flipped") && text.contains("0 overlapping pairs"),
            "{extra:?}: {text}"
        );
    }
}

/// The knight with one corner of every fifth face moved onto another (vertices at one point,
/// edges of no length, faces with no area and faces lying on one another), and a seventh of
/// its faces repeated, as a damaged scan might be. Under charts such meshes used to fail in
/// five ways: a shortest path that stepped back and forth along edges of no length until
/// memory ran out (spot, every 11th face so damaged), ABF++ panicking on a chart with
/// zero-area flaps, LSCM and ARAP refusing charts whose faces with area met at a vertex only,
/// SLIM refusing a folded start, and splits that left a half with no area, were undone, and
/// kept overlapping charts. Every method now unwraps it soundly: no flip, no overlap, little
/// distortion.
#[test]
fn collapsed_vertices_under_charts_unwrap_soundly_with_every_method() {
    let dir = tempfile::tempdir().unwrap();
    let knight = uvlab::io::load(&shared_mesh("decimated-knight.obj"))
        .unwrap()
        .mesh;
    let mut positions = knight.positions.clone();
    for tri in knight.triangles.iter().step_by(5) {
        positions[tri[2] as usize] = positions[tri[1] as usize];
    }
    let mut text = String::new();
    for p in &positions {
        text += &format!("v {} {} {}\n", p.x, p.y, p.z);
    }
    let repeated = knight.triangles.iter().step_by(7);
    for tri in knight.triangles.iter().chain(repeated) {
        text += &format!("f {} {} {}\n", tri[0] + 1, tri[1] + 1, tri[2] + 1);
    }
    let file = write(dir.path(), "collapsed.obj", text.as_bytes());
    let out = dir.path().join("out.obj");
    for method in EVERY_METHOD {
        let run = unwrap_charts(&file, &out, method);
        let err = stderr(&run);
        assert!(run.status.success(), "{method}: {err}");
        assert!(!err.contains("panicked"), "{method}: {err}");
        let surface = uvlab::io::load(&out).unwrap();
        let uvs = surface.corner_uvs.clone().expect("the output has UVs");
        assert!(uvs.iter().all(|uv| uv.is_finite()), "{method}");
        let islands = uvlab::mesh::UvLayout::islands_of_corner_uvs(&surface.mesh, uvs);
        let overlaps = uvlab::distortion::overlapping_pairs(&surface.mesh, &islands);
        assert!(overlaps.is_empty(), "{method}: {overlaps:?}");
        let stats = uvlab(&["stats", out.to_str().unwrap(), "--json"]);
        let stats: serde_json::Value = serde_json::from_str(&stdout(&stats)).unwrap();
        assert_eq!(stats["flipped_triangles"], 0, "{method}");
        let mean = stats["measures"]["symmetric-dirichlet"]["mean"]
            .as_f64()
            .unwrap();
        // The cap per chart is 1.1 (1.03–1.04 comes out); the fixed boundaries of Tutte,
        // mean value and harmonic come to 1.12 over their many small charts.
        assert!(mean < 1.2, "{method}: mean symmetric Dirichlet {mean}");
    }
}
