//! One pipeline for every caller: `uvlab unwrap`, `uvlab render`, sessions and the editor give
//! the same UVs for the same settings, and both kinds of `unwrap` write one report schema.

mod common;
mod support;

use common::{shared_mesh, stderr, uvlab};

fn corner_uvs(path: &std::path::Path) -> Vec<glam::DVec2> {
    uvlab::io::load(path)
        .unwrap()
        .corner_uvs
        .expect("the output has UVs")
}

#[test]
fn unwrap_render_and_the_editor_give_the_same_uvs() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["camelhead.obj", "spot.obj"] {
        let mesh = shared_mesh(name);
        // The command line, with its defaults (auto seams, LSCM, packed).
        let out = dir.path().join(name);
        let run = uvlab(&[
            "unwrap",
            mesh.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(run.status.success(), "{name}: {}", stderr(&run));
        let cli = corner_uvs(&out);

        // The editor, opening the same file with its default settings.
        let mut harness = support::harness();
        harness.state_mut().open(&mesh);
        support::settle(&mut harness);
        let editor = &harness.state().outcome.as_ref().unwrap().layout.corner_uvs;
        assert!(
            cli == *editor,
            "{name}: the editor's UVs differ from `uvlab unwrap`'s"
        );

        // `render` unwrapping the mesh draws the same picture as `render` of the unwrapped
        // file's own UVs, pixel for pixel.
        let png = |input: &std::path::Path, file: &str, extra: &[&str]| {
            let path = dir.path().join(file);
            let mut args = vec![
                "render",
                input.to_str().unwrap(),
                "--view",
                "uv",
                "--size",
                "256x256",
                "-o",
                path.to_str().unwrap(),
            ];
            args.extend_from_slice(extra);
            let run = uvlab(&args);
            assert!(run.status.success(), "{name}: {}", stderr(&run));
            std::fs::read(path).unwrap()
        };
        let rendered = png(&mesh, "unwrapped-by-render.png", &["--method", "lscm"]);
        let from_file = png(&out, "from-file.png", &[]);
        assert!(
            rendered == from_file,
            "{name}: render's own unwrap differs from unwrap's UVs"
        );
    }
}

#[test]
fn unwrap_with_a_mesh_and_with_a_session_write_one_report_schema() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = shared_mesh("spot.obj");
    let session = dir.path().join("spot.uvlab");
    std::fs::write(
        &session,
        format!(
            r#"{{"version": 2, "mesh": "{}", "options": {{"method": "harmonic"}}}}"#,
            mesh.display()
        ),
    )
    .unwrap();
    let report_of = |args: &[&str], file: &str| -> serde_json::Value {
        let report = dir.path().join(file);
        let out = dir.path().join(format!("{file}.obj"));
        let mut all = vec!["unwrap"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["-o", out.to_str().unwrap(), "--report"]);
        all.push(report.to_str().unwrap());
        let run = uvlab(&all);
        assert!(run.status.success(), "{}", stderr(&run));
        serde_json::from_slice(&std::fs::read(report).unwrap()).unwrap()
    };
    let direct = report_of(&[mesh.to_str().unwrap(), "--method", "harmonic"], "a.json");
    let from_session = report_of(&["--session", session.to_str().unwrap()], "b.json");
    let keys = |v: &serde_json::Value| -> Vec<String> {
        let mut keys: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        keys.retain(|k| k != "session");
        keys.sort();
        keys
    };
    assert_eq!(keys(&direct), keys(&from_session));
    for key in ["timings_ms", "seams", "distortion", "settings"] {
        assert_eq!(
            keys(&direct[key]),
            keys(&from_session[key]),
            "the `{key}` objects have the same fields"
        );
    }
    assert_eq!(direct["uvlab"], env!("CARGO_PKG_VERSION"));
    assert_eq!(direct["settings"]["method"], "harmonic");
    assert_eq!(from_session["settings"]["method"], "harmonic");
    assert_eq!(from_session["session"], session.display().to_string());
    // The same settings, so the same layout: the distortion summaries agree exactly.
    assert_eq!(direct["distortion"], from_session["distortion"]);
    assert_eq!(direct["chart_count"], from_session["chart_count"]);
}

/// No module below the line imports the GUI, the renderer or clap (DESIGN.md's layers).
#[test]
fn the_core_knows_nothing_of_clap_egui_or_wgpu() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut offenders = Vec::new();
    for layer in [
        "mesh",
        "io",
        "linalg",
        "param",
        "distortion",
        "seams",
        "pack",
        "unwrap",
    ] {
        for path in common::files_below(&root.join(layer)) {
            let text = std::fs::read_to_string(&path).unwrap();
            for (n, line) in text.lines().enumerate() {
                if ["clap", "egui", "eframe", "wgpu", "rfd"]
                    .iter()
                    .any(|word| line.contains(word))
                {
                    offenders.push(format!("{}:{}: {line}", path.display(), n + 1));
                }
            }
        }
    }
    assert!(offenders.is_empty(), "{}", offenders.join("\n"));
}

#[test]
fn iterative_methods_stream_through_compute_and_stop_or_cancel_between_iterations() {
    use std::sync::atomic::{AtomicBool, Ordering};
    use uvlab::mesh::Topology;
    use uvlab::unwrap::pipeline::{ChartIterate, PipelineError, Progress, compute};
    use uvlab::unwrap::{Method, Settings};

    let mesh = uvlab::fixtures::sphere_cap(10, 30, 80.0);
    let topology = Topology::build(&mesh);
    let settings = Settings {
        method: Method::Slim,
        ..Default::default()
    };
    for cancel_instead in [false, true] {
        let flag = AtomicBool::new(false);
        let seen = std::cell::Cell::new(0);
        let on_iterate = |it: &ChartIterate| {
            assert_eq!(it.iterations, 20);
            assert_eq!(it.iterate.uvs.len(), it.chart_mesh.vertex_count());
            seen.set(seen.get() + 1);
            if seen.get() == 2 {
                flag.store(true, Ordering::Relaxed);
            }
        };
        let progress = Progress {
            cancel: cancel_instead.then_some(&flag),
            stop_iterating: (!cancel_instead).then_some(&flag),
            on_iterate: Some(&on_iterate),
            ..Progress::default()
        };
        let result = compute(&mesh, &topology, &settings, &progress);
        assert_eq!(seen.get(), 2, "stops within one iteration");
        if cancel_instead {
            assert!(matches!(result, Err(PipelineError::Cancelled)));
        } else {
            let outcome = result.unwrap();
            assert_eq!(outcome.charts[0].diagnostics.energies.len(), 2);
            assert!(
                outcome
                    .notes
                    .iter()
                    .any(|n| n.contains("stopped after 2 of 20")),
                "{:?}",
                outcome.notes
            );
            assert_eq!(outcome.report.flipped_triangles, 0);
        }
    }
}

#[test]
fn the_editor_streams_slim_keeps_its_iterates_and_recalls_a_method_instantly() {
    use uvlab::app::Command;
    use uvlab::unwrap::Method;

    let mut harness = support::harness();
    harness.state_mut().send(Command::SetMethod(Method::Slim));
    support::settle(&mut harness);
    let app = harness.state();
    assert!(app.history.seen > 0 && !app.history.entries.is_empty());
    let outcome = app.outcome.as_ref().unwrap();
    assert_eq!(outcome.report.flipped_triangles, 0);
    let slim_uvs = outcome.layout.corner_uvs.clone();
    assert!(app.status.starts_with("SLIM"), "{}", app.status);

    harness.state_mut().send(Command::SetMethod(Method::Lscm));
    support::settle(&mut harness);
    harness.state_mut().send(Command::SetMethod(Method::Slim));
    support::settle(&mut harness);
    let app = harness.state();
    assert!(app.status.contains("recalled"), "{}", app.status);
    assert_eq!(app.outcome.as_ref().unwrap().layout.corner_uvs, slim_uvs);
}

/// The overlap check splits its work by core count and the packer tries two scales at once:
/// neither may change a byte. The same unwrap on one core (`taskset -c 0`, which
/// `available_parallelism` follows) and on all of them writes the same file and report.
#[test]
fn one_core_and_all_cores_write_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = common::shared_mesh("fertility.obj");
    let run = |name: &str, one_core: bool| {
        let out = dir.path().join(format!("{name}.obj"));
        let report = dir.path().join(format!("{name}.json"));
        let args = [
            "unwrap",
            mesh.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--seams",
            "charts",
            "--report",
            report.to_str().unwrap(),
        ];
        let mut command = if one_core {
            let mut c = std::process::Command::new("taskset");
            c.args(["-c", "0", env!("CARGO_BIN_EXE_uvlab")]);
            c
        } else {
            std::process::Command::new(env!("CARGO_BIN_EXE_uvlab"))
        };
        let output = command
            .args(args)
            .output()
            .expect("taskset (util-linux) runs");
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        let mut report: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
        // Timings differ from run to run; everything else must not.
        report["timings_ms"] = serde_json::Value::Null;
        report["output"] = serde_json::Value::Null;
        for chart in report["charts"].as_array_mut().unwrap() {
            chart["diagnostics"] = serde_json::Value::Null;
        }
        (std::fs::read(&out).unwrap(), report)
    };
    let (one_file, one_report) = run("one", true);
    let (all_file, all_report) = run("all", false);
    assert!(
        one_file == all_file,
        "the OBJ differs between one core and all"
    );
    assert_eq!(one_report, all_report);
}

/// The progress a caller hears while charts are solved: each pass (a segmentation round)
/// counts up to its total, and listening changes no byte of the result (charts are solved
/// in batches between reports).
#[test]
fn chart_progress_counts_each_pass_to_its_end_and_changes_nothing() {
    use uvlab::unwrap::pipeline::{self, Progress};
    use uvlab::unwrap::{SeamChoice, Settings};
    let mesh = uvlab::fixtures::shared_mesh("fertility.obj");
    let topology = uvlab::mesh::Topology::build(&mesh);
    let settings = Settings {
        seams: SeamChoice::Charts(Default::default()),
        ..Default::default()
    };
    let heard = std::cell::RefCell::new(Vec::new());
    let on_charts_solved = |done: usize, total: usize| heard.borrow_mut().push((done, total));
    let listening = Progress {
        on_charts_solved: Some(&on_charts_solved),
        ..Progress::default()
    };
    let with = pipeline::compute(&mesh, &topology, &settings, &listening).unwrap();
    let without = pipeline::compute(&mesh, &topology, &settings, &Progress::none()).unwrap();
    assert!(with.layout.corner_uvs == without.layout.corner_uvs);
    let heard = heard.into_inner();
    let passes: Vec<&[(usize, usize)]> = heard.split_inclusive(|&(d, t)| d == t).collect();
    assert!(
        passes.len() > 1,
        "a segmentation solves a pass a round: {heard:?}"
    );
    for pass in &passes {
        let total = pass[0].1;
        assert_eq!(pass[0].0, 0, "{pass:?}");
        assert!(pass.iter().all(|&(_, t)| t == total), "{pass:?}");
        assert!(pass.windows(2).all(|w| w[0].0 < w[1].0), "{pass:?}");
        assert_eq!(pass.last().unwrap().0, total);
    }
    // The first pass solves every chart the segmentation started with.
    assert!(passes[0][0].1 >= 100, "{:?}", passes[0]);
}

/// Cancel abandons a running solve: the worker is idle at once, the layout from before stays,
/// and the next change solves as usual.
#[test]
fn cancel_keeps_the_layout_shown_and_the_next_change_solves() {
    use uvlab::app::Command;
    use uvlab::unwrap::{Iterative, Method};

    let mut harness = support::harness();
    // Armadillo, so that SLIM runs for seconds and the cancel comes while it runs.
    harness.state_mut().open(&shared_mesh("armadillo.obj"));
    support::settle(&mut harness);
    let before = support::shown_uvs(&harness);
    let slow = Iterative {
        iterations: Some(400),
        ..Default::default()
    };
    harness.state_mut().send(Command::SetIterative(slow));
    harness.state_mut().send(Command::SetMethod(Method::Slim));
    harness.run_steps(2);
    assert!(harness.state().is_solving());
    harness.state_mut().send(Command::CancelSolve);
    harness.run_steps(2);
    let app = harness.state();
    assert!(!app.is_solving());
    assert!(app.status.starts_with("Cancelled"), "{}", app.status);
    assert!(app.outcome.as_ref().unwrap().layout.corner_uvs == before);
    // A reply that was on its way is dropped.
    std::thread::sleep(std::time::Duration::from_millis(300));
    harness.run_steps(2);
    assert!(harness.state().outcome.as_ref().unwrap().layout.corner_uvs == before);

    harness
        .state_mut()
        .send(Command::SetMethod(Method::Harmonic));
    support::settle(&mut harness);
    let app = harness.state();
    assert!(app.status.starts_with("Harmonic"), "{}", app.status);
    assert!(app.outcome.as_ref().unwrap().layout.corner_uvs != before);
}

/// The stages a caller hears begin, in order: cutting, solving, packing and measuring, or a
/// segmentation's rounds in place of the first two; without packing, no packing stage and no
/// cuts for packing.
#[test]
fn each_stage_is_heard_as_it_begins() {
    use uvlab::unwrap::pipeline::{self, Progress, Stage};
    use uvlab::unwrap::{SeamChoice, Settings};
    let mesh = uvlab::fixtures::shared_mesh("spot.obj");
    let topology = uvlab::mesh::Topology::build(&mesh);
    let stages_of = |settings: &Settings| {
        let heard = std::cell::RefCell::new(Vec::new());
        let on_stage = |stage: Stage| heard.borrow_mut().push(stage);
        let progress = Progress {
            on_stage: Some(&on_stage),
            ..Progress::default()
        };
        pipeline::compute(&mesh, &topology, settings, &progress).unwrap();
        heard.into_inner()
    };
    let packed = Settings {
        pack: Some(Default::default()),
        ..Default::default()
    };
    assert_eq!(
        stages_of(&packed),
        [
            Stage::Cutting,
            Stage::Solving,
            Stage::Packing,
            Stage::Measuring
        ]
    );
    let unpacked = Settings {
        pack: None,
        ..Default::default()
    };
    assert_eq!(
        stages_of(&unpacked),
        [Stage::Cutting, Stage::Solving, Stage::Measuring]
    );
    let charts = Settings {
        seams: SeamChoice::Charts(Default::default()),
        pack: Some(Default::default()),
        ..Default::default()
    };
    let heard = stages_of(&charts);
    let (rounds, rest) = heard.split_at(heard.len() - 2);
    assert_eq!(rest, [Stage::Packing, Stage::Measuring]);
    // The rounds, numbered in turn, with the merge once between the last two, or before the
    // last three when the cuts for packing cut a chart (spot has such charts): then those
    // come between the last two.
    let at = |wanted: Stage| -> Vec<usize> {
        (0..rounds.len()).filter(|&k| rounds[k] == wanted).collect()
    };
    assert_eq!(
        at(Stage::CuttingForPacking),
        [rounds.len() - 2],
        "{heard:?}"
    );
    assert_eq!(at(Stage::Merging), [rounds.len() - 4], "{heard:?}");
    let unpacked_charts = Settings {
        pack: None,
        ..charts.clone()
    };
    let heard_unpacked = stages_of(&unpacked_charts);
    assert!(
        !heard_unpacked.contains(&Stage::CuttingForPacking),
        "{heard_unpacked:?}"
    );
    let splitting: Vec<Stage> = rounds
        .iter()
        .copied()
        .filter(|&s| s != Stage::Merging && s != Stage::CuttingForPacking)
        .collect();
    assert!(splitting.len() > 1, "{heard:?}");
    for (k, stage) in splitting.iter().enumerate() {
        assert_eq!(*stage, Stage::Segmenting { round: k + 1 });
    }
}

/// The editor keeps one chart cache per mesh: segmenting again under another budget through it
/// gives the bytes of a fresh solve (the merge's trial solves it left there included).
#[test]
fn segmenting_again_through_one_cache_gives_the_fresh_bytes() {
    use uvlab::unwrap::chart_cache::ChartCache;
    use uvlab::unwrap::pipeline::{self, Progress};
    use uvlab::unwrap::{SeamChoice, Segmentation, Settings};
    let mesh = uvlab::fixtures::shared_mesh("decimated-knight.obj");
    let topology = uvlab::mesh::Topology::build(&mesh);
    let mut cache = ChartCache::new();
    for budget in [1.04, 1.2, 1.04] {
        let settings = Settings {
            seams: SeamChoice::Charts(Segmentation::with_budget(budget)),
            pack: Some(Default::default()),
            ..Default::default()
        };
        let progress = Progress::default();
        let reused =
            pipeline::compute_reusing(&mesh, &topology, &settings, &progress, &mut cache).unwrap();
        let fresh = pipeline::compute(&mesh, &topology, &settings, &progress).unwrap();
        assert_eq!(
            reused.layout.chart_count, fresh.layout.chart_count,
            "{budget}"
        );
        assert_eq!(
            reused.layout.corner_uvs, fresh.layout.corner_uvs,
            "{budget}"
        );
        assert_eq!(reused.report.overlapping_pairs, Some(0), "{budget}");
    }
}

/// A segmentation solves many charts that its later rounds split or merge away. The iterates
/// heard are the final charts' only, numbered as the layout numbers them, on the faces the
/// layout gives them, and each chart's last iterate is its UVs in the layout. (Before, the
/// mug's four charts came with iterates of "chart 36" of an earlier round's set.)
#[test]
fn a_segmentation_reports_the_iterates_of_its_final_charts_only() {
    use std::collections::BTreeMap;
    use uvlab::mesh::{FaceId, Topology};
    use uvlab::unwrap::pipeline::{ChartIterate, Progress, compute};
    use uvlab::unwrap::{Method, SeamChoice, Segmentation, Settings};

    let surface = uvlab::io::from_bytes(
        uvlab::io::Format::Obj,
        std::path::Path::new("mug.obj"),
        uvlab::io::BUILTIN_MUG_OBJ,
    )
    .unwrap();
    let mesh = surface.mesh;
    let topology = Topology::build(&mesh);
    let settings = Settings {
        method: Method::Arap,
        seams: SeamChoice::Charts(Segmentation::default()),
        ..Default::default()
    };
    // Per chart heard: its chart count, faces, iterations, and its last iterate's corner UVs.
    type Heard = (usize, Vec<u32>, Vec<usize>, Vec<glam::DVec2>);
    let heard = std::cell::RefCell::new(BTreeMap::<usize, Heard>::new());
    let on_iterate = |it: &ChartIterate| {
        let corners: Vec<glam::DVec2> = it
            .chart_mesh
            .triangles
            .iter()
            .flatten()
            .map(|&v| it.iterate.uvs[v as usize])
            .collect();
        let mut heard = heard.borrow_mut();
        let entry = heard
            .entry(it.chart)
            .or_insert_with(|| (it.charts, it.faces.to_vec(), Vec::new(), Vec::new()));
        assert_eq!(entry.0, it.charts, "one chart set");
        assert_eq!(entry.1, it.faces, "chart {} keeps its faces", it.chart);
        entry.2.push(it.iterate.iteration);
        entry.3 = corners;
    };
    let progress = Progress {
        on_iterate: Some(&on_iterate),
        ..Progress::default()
    };
    let heard_outcome = compute(&mesh, &topology, &settings, &progress).unwrap();
    let quiet_outcome = compute(&mesh, &topology, &settings, &Progress::default()).unwrap();
    assert_eq!(
        heard_outcome.layout.corner_uvs, quiet_outcome.layout.corner_uvs,
        "hearing the iterates changes no UV"
    );
    let layout = &heard_outcome.layout;
    assert!(layout.chart_count > 1, "the mug is segmented");
    let heard = heard.into_inner();
    assert_eq!(
        heard.keys().copied().collect::<Vec<_>>(),
        (0..layout.chart_count).collect::<Vec<_>>(),
        "every final chart, and no other, has iterates"
    );
    for (&chart, (charts, faces, iterations, last)) in &heard {
        assert_eq!(*charts, layout.chart_count);
        let layout_faces: Vec<u32> = (0..mesh.face_count() as u32)
            .filter(|&f| layout.face_chart[f as usize] as usize == chart)
            .collect();
        assert_eq!(*faces, layout_faces, "chart {chart}'s faces");
        assert!(
            iterations.windows(2).all(|w| w[1] == w[0] + 1) && iterations[0] == 1,
            "chart {chart}: one run, in order: {iterations:?}"
        );
        // The layout shows the solved UVs placed (packed): the placement maps one to the other.
        let placement = heard_outcome.chart_placements[chart];
        let scale = placement.determinant().abs().sqrt();
        let shown = faces
            .iter()
            .flat_map(|&f| (0..3).map(move |c| FaceId(f).corner(c).index()))
            .map(|corner| layout.corner_uvs[corner]);
        let worst = last
            .iter()
            .zip(shown)
            .map(|(&uv, shown)| (placement.apply(uv) - shown).length())
            .fold(0.0, f64::max);
        assert!(
            worst <= 1e-12 * scale.max(1.0),
            "chart {chart}'s last iterate is {worst} off its UVs in the layout"
        );
    }
}
