//! `uvlab unwrap` and `uvlab stats` end to end through the binary.

mod common;

use common::{shared_mesh, stderr, stdout, uvlab};

fn stats_json(path: &std::path::Path) -> serde_json::Value {
    let output = uvlab(&["stats", path.to_str().unwrap(), "--json"]);
    assert!(output.status.success(), "{}", stderr(&output));
    serde_json::from_str(&stdout(&output)).unwrap()
}

#[test]
fn every_method_unwraps_camelhead_and_fixed_boundary_ones_never_flip() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = shared_mesh("camelhead.obj");
    for method in ["tutte", "mean-value", "harmonic", "lscm", "scp", "abf"] {
        let out = dir.path().join(format!("{method}.obj"));
        let report = dir.path().join(format!("{method}.json"));
        let run = uvlab(&[
            "unwrap",
            mesh.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--method",
            method,
            "--report",
            report.to_str().unwrap(),
        ]);
        assert!(run.status.success(), "{method}: {}", stderr(&run));
        let stats = stats_json(&out);
        assert_eq!(stats["faces"], 22704);
        assert_eq!(stats["charts"], 1, "{method}");
        if ["tutte", "mean-value", "harmonic"].contains(&method) {
            assert_eq!(stats["flipped_triangles"], 0, "{method}");
        }
        // Each method's own conformality on camelhead (measured: Tutte 2.38, mean value 1.52,
        // harmonic 1.084, LSCM, SCP and ABF++ 1.074, as libigl's LSCM), with a little room:
        // a regression in any one of them moves it out.
        let ratio = stats["measures"]["conformal-ratio"]["mean"]
            .as_f64()
            .unwrap();
        let highest = match method {
            "tutte" => 2.45,
            "mean-value" => 1.56,
            "harmonic" => 1.10,
            _ => 1.08,
        };
        assert!(ratio < highest, "{method}: conformal ratio {ratio}");
        let report: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
        // The stages run one after the other inside the total, and solving takes time.
        let timing = |key: &str| report["timings_ms"][key].as_f64().unwrap();
        let stages: f64 = ["seams", "solve", "pack", "distortion"]
            .iter()
            .map(|k| timing(k))
            .sum();
        assert!(
            stages <= timing("total") + 1.0 && timing("solve") > 0.0,
            "{method}: stages {stages} ms in a total of {} ms",
            timing("total")
        );
        assert_eq!(report["charts"].as_array().unwrap().len(), 1);
        // The report and `stats` on the written file measure the same layout alike.
        let reported = report["distortion"]["measures"]["symmetric-dirichlet"]["mean"]
            .as_f64()
            .unwrap();
        let measured = stats["measures"]["symmetric-dirichlet"]["mean"]
            .as_f64()
            .unwrap();
        assert!(
            (reported - measured).abs() <= 1e-6 * measured,
            "{method}: report {reported}, stats {measured}"
        );
        // v lines match the input one to one.
        let written = std::fs::read_to_string(&out).unwrap();
        let input = std::fs::read_to_string(&mesh).unwrap();
        let v = |text: &str| text.lines().filter(|l| l.starts_with("v ")).count();
        assert_eq!(v(&written), v(&input));
    }
}

#[test]
fn conformal_methods_beat_fixed_boundary_on_conformality() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = shared_mesh("camelhead.obj");
    let ratio = |method: &str| {
        let out = dir.path().join(format!("{method}.obj"));
        assert!(
            uvlab(&[
                "unwrap",
                mesh.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "--method",
                method
            ])
            .status
            .success()
        );
        stats_json(&out)["measures"]["conformal-ratio"]["mean"]
            .as_f64()
            .unwrap()
    };
    let (tutte, harmonic, lscm) = (ratio("tutte"), ratio("harmonic"), ratio("lscm"));
    assert!(
        lscm < harmonic && harmonic < tutte,
        "lscm {lscm}, harmonic {harmonic}, tutte {tutte}"
    );
}

#[test]
fn unwrap_is_deterministic_and_gltf_output_works() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = shared_mesh("camelhead.obj");
    for name in ["a.obj", "b.obj", "c.glb", "d.glb"] {
        let out = dir.path().join(name);
        assert!(
            uvlab(&[
                "unwrap",
                mesh.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "--method",
                "scp"
            ])
            .status
            .success()
        );
    }
    let read = |n: &str| std::fs::read(dir.path().join(n)).unwrap();
    assert_eq!(read("a.obj"), read("b.obj"));
    assert_eq!(read("c.glb"), read("d.glb"));
    assert_eq!(stats_json(&dir.path().join("c.glb"))["charts"], 1);
    // The GLB holds the OBJ's layout: the same faces, corner by corner at the same positions
    // with the same UVs (to f32; the two number their vertices differently).
    let obj = uvlab::io::load(&dir.path().join("a.obj")).unwrap();
    let glb = uvlab::io::load(&dir.path().join("c.glb")).unwrap();
    assert_eq!(obj.mesh.face_count(), glb.mesh.face_count());
    let corner_positions = |s: &uvlab::mesh::SurfaceWithAttributes| -> Vec<glam::DVec3> {
        s.mesh
            .triangles
            .iter()
            .flatten()
            .map(|&v| s.mesh.positions[v as usize])
            .collect()
    };
    let worst_position = corner_positions(&obj)
        .iter()
        .zip(corner_positions(&glb))
        .map(|(p, q)| (*p - q).abs().max_element())
        .fold(0.0, f64::max);
    assert!(
        worst_position < 1e-5,
        "corners moved by up to {worst_position}"
    );
    let (a, b) = (obj.corner_uvs.unwrap(), glb.corner_uvs.unwrap());
    assert_eq!(a.len(), b.len());
    let worst = a
        .iter()
        .zip(&b)
        .map(|(p, q)| (*p - *q).abs().max_element())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "corner UVs differ by up to {worst}");
}

#[test]
fn pins_are_honoured_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let pins = dir.path().join("pins.txt");
    std::fs::write(&pins, "# two pins\n100 0.25 0.5\n9000 0.75 0.125\n").unwrap();
    let out = dir.path().join("pinned.obj");
    let mesh = shared_mesh("camelhead.obj");
    let run = uvlab(&[
        "unwrap",
        mesh.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--pins",
        pins.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let surface = uvlab::io::load(&out).unwrap();
    let uvs = surface.corner_uvs.unwrap();
    for (vertex, expected) in [
        (100u32, glam::DVec2::new(0.25, 0.5)),
        (9000, glam::DVec2::new(0.75, 0.125)),
    ] {
        let corners: Vec<_> = surface
            .mesh
            .triangles
            .iter()
            .flatten()
            .enumerate()
            .filter(|(_, v)| **v == vertex)
            .collect();
        assert!(!corners.is_empty());
        for (c, _) in corners {
            assert_eq!(uvs[c], expected, "vertex {vertex}");
        }
    }
}

#[test]
fn closed_and_multi_boundary_meshes_need_seams() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.obj");
    for (mesh, reason) in [
        ("spot.obj", "closed"),
        ("fertility.obj", "genus 4"),
        ("halftunnel.obj", "3 boundary loops"),
    ] {
        let run = uvlab(&[
            "unwrap",
            shared_mesh(mesh).to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--seams",
            "none",
        ]);
        let err = stderr(&run);
        assert_eq!(run.status.code(), Some(2), "{mesh}: {err}");
        assert!(
            err.contains(mesh)
                && err.contains("component 0")
                && err.contains(reason)
                && err.contains("seams"),
            "{mesh}: {err}"
        );
        assert!(!err.contains("panicked"));
    }
    assert!(!out.exists(), "nothing written on failure");
}

#[test]
fn bad_pins_and_files_without_uvs_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = shared_mesh("camelhead.obj");
    let out = dir.path().join("x.obj");
    let cases = [
        (
            "range.txt",
            "5 0 0\n99999 1 0\n",
            "line 2: vertex 99999 does not exist",
        ),
        ("words.txt", "5 zero 0\n", "'zero' is not a finite number"),
        ("short.txt", "5 0\n", "expected `VERTEX U V`"),
        ("twice.txt", "5 0 0\n5 1 1\n", "pinned twice"),
        ("same.txt", "5 0.5 0.5\n6 0.5 0.5\n", "same UV position"),
        (
            "three.txt",
            "5 0.5 0.5\n6 0.5 0.5\n7 0.5 0.5\n",
            "all 3 pins of the chart lie at the same UV position",
        ),
        (
            "huge.txt",
            "5 1e308 0\n6 0.5 0.5\n",
            "has UV (1e308, 0); pins need finite UVs within ±1e6",
        ),
    ];
    for (name, text, expected) in cases {
        let pins = dir.path().join(name);
        std::fs::write(&pins, text).unwrap();
        let run = uvlab(&[
            "unwrap",
            mesh.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--pins",
            pins.to_str().unwrap(),
        ]);
        let err = stderr(&run);
        assert_eq!(run.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(expected), "{name}: {err}");
        assert!(!err.contains("panicked"));
    }
    let run = uvlab(&["stats", mesh.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(2));
    assert!(stderr(&run).contains("has no UVs"), "{}", stderr(&run));
}

#[test]
fn slim_and_arap_unwrap_with_their_options_and_report_every_iteration() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = shared_mesh("camelhead.obj");
    let run = |args: &[&str], name: &str| {
        let out = dir.path().join(format!("{name}.obj"));
        let report = dir.path().join(format!("{name}.json"));
        let mut all = vec![
            "unwrap",
            mesh.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ];
        all.extend_from_slice(&["--report", report.to_str().unwrap()]);
        all.extend_from_slice(args);
        let output = uvlab(&all);
        assert!(output.status.success(), "{name}: {}", stderr(&output));
        let report: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
        (stats_json(&out), report)
    };
    let (stats, report) = run(
        &[
            "--method",
            "slim",
            "--iterations",
            "6",
            "--energy",
            "conformal",
        ],
        "slim",
    );
    assert_eq!(stats["flipped_triangles"], 0);
    let energies = report["charts"][0]["diagnostics"]["energies"]
        .as_array()
        .unwrap();
    assert_eq!(energies.len(), 6, "{report}");
    let first = energies[0].as_f64().unwrap();
    let last = energies[5].as_f64().unwrap();
    assert!(last < first && last >= 1.0, "AMIPS from {first} to {last}");
    // Symmetric Dirichlet (the default energy), the default 20 iterations: far less
    // distorted than LSCM's 132 on this mesh, and still no flip.
    let (stats, _) = run(&["--method", "slim"], "slim-default");
    assert_eq!(stats["flipped_triangles"], 0);
    let symmetric = stats["measures"]["symmetric-dirichlet"]["mean"]
        .as_f64()
        .unwrap();
    assert!(symmetric < 2.0, "symmetric Dirichlet {symmetric}");
    // ARAP reports its folds instead of hiding them.
    let (stats, report) = run(&["--method", "arap", "--iterations", "10"], "arap");
    assert_eq!(
        report["charts"][0]["diagnostics"]["iterations"].as_u64(),
        Some(10)
    );
    let folded = stats["flipped_triangles"].as_u64().unwrap();
    let notes = report["charts"][0]["diagnostics"]["notes"].to_string();
    assert!(
        folded == 0 || notes.contains(&format!("collapsed {folded}")),
        "{notes}"
    );
    // Out-of-range options are refused by name.
    let output = uvlab(&[
        "unwrap",
        mesh.to_str().unwrap(),
        "-o",
        "x.obj",
        "--iterations",
        "0",
    ]);
    assert!(!output.status.success());
    assert!(
        stderr(&output).contains("--iterations"),
        "{}",
        stderr(&output)
    );
}

/// `--max-distortion` is the segmentation's one knob: a tighter budget cuts more charts and
/// flattens them closer to isometry; values outside 1.001–10 are refused with the range named.
#[test]
fn the_distortion_budget_trades_charts_for_stretch() {
    let dir = tempfile::tempdir().unwrap();
    let knight = shared_mesh("decimated-knight.obj");
    let mut results = Vec::new();
    for budget in ["1.005", "1.1"] {
        let out = dir.path().join(format!("k{budget}.obj"));
        let report = dir.path().join(format!("k{budget}.json"));
        let run = uvlab(&[
            "unwrap",
            knight.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--seams",
            "charts",
            "--max-distortion",
            budget,
            "--report",
            report.to_str().unwrap(),
        ]);
        assert!(run.status.success(), "{}", stderr(&run));
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
        let charts = report["chart_count"].as_u64().unwrap();
        let stats = stats_json(&out);
        let mean = stats["measures"]["symmetric-dirichlet"]["mean"]
            .as_f64()
            .unwrap();
        assert!(
            mean <= budget.parse::<f64>().unwrap() + 1e-9,
            "{budget}: {mean}"
        );
        assert_eq!(stats["flipped_triangles"], 0);
        assert_eq!(stats["overlapping_pairs"], 0);
        results.push((charts, mean));
    }
    let ((tight_charts, tight_mean), (loose_charts, loose_mean)) = (results[0], results[1]);
    assert!(tight_charts > loose_charts, "{results:?}");
    assert!(tight_mean < loose_mean, "{results:?}");
    charts_option_refuses(
        &knight,
        "--max-distortion",
        &["nan", "inf", "0.9", "1", "11"],
        "1.001 to 10",
    );
}

/// `unwrap --seams charts` with `option` set to each of `bad` exits 2, naming `range`.
fn charts_option_refuses(mesh: &std::path::Path, option: &str, bad: &[&str], range: &str) {
    let dir = tempfile::tempdir().unwrap();
    for bad in bad {
        let run = uvlab(&[
            "unwrap",
            mesh.to_str().unwrap(),
            "-o",
            dir.path().join("bad.obj").to_str().unwrap(),
            "--seams",
            "charts",
            &format!("{option}={bad}"),
        ]);
        let err = stderr(&run);
        assert_eq!(run.status.code(), Some(2), "{option} {bad}: {err}");
        assert!(err.contains(range), "{option} {bad}: {err}");
        assert!(!dir.path().join("bad.obj").exists());
    }
}

/// `--seam-visibility` weighs seams by how visible the surface is where they run; `stats`
/// reports the seams' length and visibility for any file; out-of-range weights are refused.
#[test]
fn seams_can_be_asked_to_hide_and_stats_say_where_they_lie() {
    let dir = tempfile::tempdir().unwrap();
    let knight = shared_mesh("decimated-knight.obj");
    let out = dir.path().join("hidden.obj");
    let run = uvlab(&[
        "unwrap",
        knight.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--seams",
        "charts",
        "--seam-visibility",
        "3",
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let stats = stats_json(&out);
    let seams = &stats["seams"];
    let length = seams["seam_length"].as_f64().unwrap();
    let seen = seams["seam_visibility"].as_f64().unwrap();
    let surface = seams["surface_visibility"].as_f64().unwrap();
    assert!(length > 1.0, "charts have seams: {seams}");
    assert!((0.05..0.6).contains(&seen), "{seams}");
    assert!((0.2..0.5).contains(&surface), "{seams}");
    charts_option_refuses(
        &knight,
        "--seam-visibility",
        &["nan", "-1", "11"],
        "0 to 10",
    );
}

/// `--min-hull-fill` sets how poorly a chart may fill its convex hull before it is cut for
/// packing: 0 cuts none, the default cuts some of the knight's concave charts (the report's
/// note and settings say so), and values outside 0 to 1 are refused with the range named.
#[test]
fn the_hull_fill_for_packing_is_an_option() {
    let dir = tempfile::tempdir().unwrap();
    let knight = shared_mesh("decimated-knight.obj");
    let report_of = |fill: Option<&str>| {
        let out = dir.path().join("knight.obj");
        let report = dir.path().join("report.json");
        let mut args = vec![
            "unwrap".to_string(),
            knight.to_str().unwrap().to_string(),
            "-o".to_string(),
            out.to_str().unwrap().to_string(),
            "--seams".to_string(),
            "charts".to_string(),
            "--report".to_string(),
            report.to_str().unwrap().to_string(),
        ];
        args.extend(fill.map(|f| format!("--min-hull-fill={f}")));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let run = uvlab(&args);
        assert!(run.status.success(), "{}", stderr(&run));
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
        report
    };
    let cut = report_of(None);
    let whole = report_of(Some("0"));
    let segmentation_note =
        |report: &serde_json::Value| report["notes"][0].as_str().unwrap().to_string();
    assert!(segmentation_note(&cut).contains("cut for packing"), "{cut}");
    assert!(
        !segmentation_note(&whole).contains("cut for packing"),
        "{whole}"
    );
    assert_eq!(cut["settings"]["seams"]["min_hull_fill"], 0.75);
    assert_eq!(whole["settings"]["seams"]["min_hull_fill"], 0.0);
    assert!(cut["chart_count"].as_u64() > whole["chart_count"].as_u64());
    charts_option_refuses(
        &knight,
        "--min-hull-fill",
        &["nan", "-0.1", "1.5", "inf"],
        "0 to 1",
    );
}

/// A flat grid with one tall spike is a disk, and LSCM folds it over itself: the defaults write
/// that layout (exit 0, the counts in the summary) and say what would unfold it; charts mode
/// gives a layout without folds and no such note.
#[test]
fn a_layout_that_folds_over_itself_says_how_to_unfold_it() {
    let dir = tempfile::tempdir().unwrap();
    let spike = uvlab::fixtures::grid(16, |x, y| {
        let z = if (x, y) == (0.5, 0.5) { 3.0 } else { 0.0 };
        glam::DVec3::new(x, y, z)
    });
    let mesh = dir.path().join("spike.obj");
    uvlab::io::save(&mesh, &uvlab::io::ExportData::mesh_only(&spike)).unwrap();
    let out = dir.path().join("out.obj");
    let run = |seams: &str| {
        uvlab(&[
            "unwrap",
            mesh.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--seams",
            seams,
        ])
    };
    let folded = run("auto");
    let (err, summary) = (stderr(&folded), stdout(&folded));
    assert_eq!(folded.status.code(), Some(0), "{err}");
    assert!(!summary.contains(" 0 overlapping pairs"), "{summary}");
    let hint = err
        .lines()
        .find(|l| l.contains("inside charts"))
        .unwrap_or_else(|| panic!("no hint: {err}"));
    assert!(
        hint.contains("spike.obj")
            && hint.contains("lscm folded them")
            && hint.contains("--seams charts"),
        "{hint}"
    );
    // The hint's counts are the summary's.
    let count_before = |text: &str, what: &str| -> usize {
        let at = text
            .find(what)
            .unwrap_or_else(|| panic!("{what} in {text}"));
        let digits: String = text[..at]
            .trim_end()
            .chars()
            .rev()
            .take_while(char::is_ascii_digit)
            .collect();
        digits.chars().rev().collect::<String>().parse().unwrap()
    };
    assert_eq!(
        count_before(hint, " flipped triangles"),
        count_before(&summary, " flipped,")
    );
    assert_eq!(
        count_before(hint, " overlapping pairs inside"),
        count_before(&summary, " overlapping pairs,")
    );
    let unfolded = run("charts");
    let (err, summary) = (stderr(&unfolded), stdout(&unfolded));
    assert_eq!(unfolded.status.code(), Some(0), "{err}");
    assert!(
        summary.contains(" 0 flipped, 0 overlapping pairs"),
        "{summary}"
    );
    assert!(!err.contains("inside charts"), "{err}");
}
