//! `uvlab pack IN -o OUT`: the charts already in a file repacked, their shapes kept.

mod common;

use std::path::Path;

use common::{shared_mesh, stderr, stdout, uvlab, uvlab_within};
use glam::DVec2;
use uvlab::mesh::UvLayout;

/// Spot cut into charts and left unpacked, side by side where the method put them.
fn unpacked_spot(dir: &Path) -> std::path::PathBuf {
    let out = dir.join("spot_charts.obj");
    let run = uvlab(&[
        "unwrap",
        shared_mesh("spot.obj").to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--seams",
        "charts",
        "--no-pack",
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    out
}

fn islands(path: &Path) -> (uvlab::mesh::SurfaceWithAttributes, UvLayout) {
    let surface = uvlab::io::load(path).unwrap();
    let uvs = surface.corner_uvs.clone().expect("the file has UVs");
    let layout = UvLayout::islands_of_corner_uvs(&surface.mesh, uvs);
    (surface, layout)
}

/// Per island of `before`: the similarity (scale, turn) that takes its UVs to those of
/// `after`, asserting every corner follows it: the shapes are kept.
fn similarities(before: &UvLayout, after: &UvLayout) -> Vec<(f64, f64)> {
    let mut reference: Vec<Option<usize>> = vec![None; before.chart_count];
    for f in 0..before.face_chart.len() {
        let chart = before.face_chart[f] as usize;
        reference[chart].get_or_insert(3 * f);
    }
    let mut found = Vec::new();
    for (chart, r) in reference.iter().enumerate() {
        let r = r.unwrap();
        let (in0, in1) = (before.corner_uvs[r], before.corner_uvs[r + 1]);
        let (out0, out1) = (after.corner_uvs[r], after.corner_uvs[r + 1]);
        let (e_in, e_out) = (in1 - in0, out1 - out0);
        let scale = e_out.length() / e_in.length();
        let turn = e_in.perp_dot(e_out).atan2(e_in.dot(e_out));
        let rotation = DVec2::from_angle(turn);
        let size = e_out.length();
        for f in (0..before.face_chart.len()).filter(|&f| before.face_chart[f] as usize == chart) {
            for c in 3 * f..3 * f + 3 {
                let expected = out0 + rotation.rotate(before.corner_uvs[c] - in0) * scale;
                let off = (after.corner_uvs[c] - expected).length();
                assert!(
                    off < 1e-6 * size.max(1e-3) + 1e-9,
                    "chart {chart}, corner {c}: {off} off its similarity"
                );
            }
        }
        found.push((scale, turn));
    }
    found
}

#[test]
fn repacking_keeps_every_chart_shape_and_the_mesh_and_fills_the_square() {
    let dir = tempfile::tempdir().unwrap();
    let input = unpacked_spot(dir.path());
    let out = dir.path().join("repacked.obj");
    let report = dir.path().join("repacked.json");
    let run = uvlab(&[
        "pack",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(stdout(&run).contains("charts repacked"), "{}", stdout(&run));
    let (surface_in, before) = islands(&input);
    let (surface_out, after) = islands(&out);
    assert_eq!(
        surface_out.mesh, surface_in.mesh,
        "positions and faces as read"
    );
    assert!(before.chart_count > 3, "{} charts", before.chart_count);
    assert_eq!(after.chart_count, before.chart_count);
    assert_eq!(after.face_chart, before.face_chart);
    similarities(&before, &after);
    let stats = uvlab(&["stats", out.to_str().unwrap(), "--json"]);
    let stats: serde_json::Value = serde_json::from_str(&stdout(&stats)).unwrap();
    assert_eq!(stats["overlapping_pairs"], 0);
    assert_eq!(stats["flipped_triangles"], 0);
    assert_eq!(stats["inside_unit_square"], true);
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
    let utilization = report["packing"]["utilization"].as_f64().unwrap();
    let uv_area = stats["uv_area"].as_f64().unwrap();
    assert!(
        (utilization - uv_area).abs() < 1e-6,
        "{utilization} {uv_area}"
    );
    // Measured 0.54 on these twelve charts; far below, packing has broken.
    assert!(utilization > 0.45, "utilization {utilization}");
    assert_eq!(report["chart_count"], before.chart_count);
}

#[test]
fn no_rotate_and_keep_scale_keep_orientation_and_relative_size() {
    let dir = tempfile::tempdir().unwrap();
    let input = unpacked_spot(dir.path());
    let out = dir.path().join("kept.obj");
    let run = uvlab(&[
        "pack",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--no-rotate",
        "--keep-scale",
        "--margin",
        "8",
        "--texture-size",
        "512",
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let (_, before) = islands(&input);
    let (_, after) = islands(&out);
    let found = similarities(&before, &after);
    let (first_scale, _) = found[0];
    for (chart, (scale, turn)) in found.iter().enumerate() {
        assert!(turn.abs() < 1e-9, "chart {chart} turned by {turn}");
        assert!(
            (scale / first_scale - 1.0).abs() < 1e-9,
            "chart {chart} scaled by {scale}, the first by {first_scale}"
        );
    }
    // Without the flags the charts are turned and scaled each on its own.
    let free = dir.path().join("free.obj");
    let run = uvlab(&[
        "pack",
        input.to_str().unwrap(),
        "-o",
        free.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let found = similarities(&before, &islands(&free).1);
    assert!(found.iter().any(|(_, turn)| turn.abs() > 1e-3));
    assert!(
        found
            .iter()
            .any(|(s, _)| (s / found[0].0 - 1.0).abs() > 1e-3)
    );
}

#[test]
fn a_file_without_uvs_or_an_impossible_margin_is_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.obj");
    let mesh = shared_mesh("spot.obj");
    let run = uvlab(&["pack", mesh.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(2));
    let message = stderr(&run);
    assert!(
        message.contains("spot.obj") && message.contains("no UVs") && message.contains("unwrap"),
        "{message}"
    );
    assert!(!out.exists());
    // UVs on some corners only: the warning says how many, and the refusal what is needed.
    let partial = dir.path().join("partial.obj");
    std::fs::write(
        &partial,
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nf 1/1 2/2 3/3\nf 1 3 4\n",
    )
    .unwrap();
    let run = uvlab(&[
        "pack",
        partial.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(2));
    let message = stderr(&run);
    assert!(
        message.contains("3 of 6 face corners") && message.contains("every face corner needs one"),
        "{message}"
    );
    assert!(!out.exists());
    let input = unpacked_spot(dir.path());
    let run = uvlab(&[
        "pack",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--margin",
        "300",
    ]);
    assert_eq!(run.status.code(), Some(2));
    assert!(stderr(&run).contains("--margin 300"), "{}", stderr(&run));
    assert!(!out.exists());
}

/// Found by the charts fuzz target: with 4 texels between charts on a 32-texel texture (an
/// eighth of the square), dozens of charts fit at no scale, and packing halved its scale for
/// ever. Now the margin is halved until they fit, and the note says so.
#[test]
fn charts_too_many_for_their_margin_are_packed_closer_with_a_note() {
    let dir = tempfile::tempdir().unwrap();
    // 60 separate triangles, each its own chart.
    let mut obj = String::new();
    for i in 0..60 {
        let x = 2.0 * i as f64;
        obj += &format!("v {x} 0 0\nv {} 0 0\nv {x} 1 0\n", x + 1.0);
    }
    for i in 0..60 {
        obj += &format!("f {} {} {}\n", 3 * i + 1, 3 * i + 2, 3 * i + 3);
    }
    let input = dir.path().join("triangles.obj");
    std::fs::write(&input, obj).unwrap();
    let out = dir.path().join("packed.obj");
    let run = uvlab_within(
        60,
        &[
            "unwrap",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--pack",
            "--margin",
            "4",
            "--texture-size",
            "32",
        ],
    );
    let err = stderr(&run);
    assert!(run.status.success(), "{err}");
    assert!(
        err.contains(
            "60 charts do not fit the square with 4 texels between them on a 32-texel texture"
        ),
        "{err}"
    );
    let (surface, layout) = islands(&out);
    assert_eq!(layout.chart_count, 60);
    assert!(
        layout
            .corner_uvs
            .iter()
            .all(|uv| (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y))
    );
    assert!(uvlab::distortion::overlapping_pairs(&surface.mesh, &layout).is_empty());
    // `uvlab pack` says the same.
    let again = dir.path().join("again.obj");
    let run = uvlab_within(
        60,
        &[
            "pack",
            out.to_str().unwrap(),
            "-o",
            again.to_str().unwrap(),
            "--margin",
            "4",
            "--texture-size",
            "32",
        ],
    );
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(stderr(&run).contains("texels apart"), "{}", stderr(&run));
}
