//! `uvlab lesson NAME -o DIR`: every lesson writes its figures and numbers, and the numbers
//! say what the lesson's text claims.

mod common;

use common::{stderr, uvlab};

/// Runs a lesson into a fresh folder and returns its numbers.
fn lesson(name: &str, dir: &std::path::Path) -> serde_json::Value {
    let out = dir.join(name);
    let result = uvlab(&["lesson", name, "-o", out.to_str().unwrap()]);
    assert!(result.status.success(), "{name}: {}", stderr(&result));
    let numbers: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("numbers.json")).unwrap()).unwrap();
    for figure in numbers["figures"].as_array().unwrap() {
        let picture = out.join(figure["picture"].as_str().unwrap());
        let image = image::open(&picture).unwrap().to_rgba8();
        assert_eq!(image.dimensions(), (1200, 600), "{}", picture.display());
    }
    assert!(out.join("lesson.md").exists());
    numbers
}

fn figure<'a>(numbers: &'a serde_json::Value, caption: &str) -> &'a serde_json::Value {
    numbers["figures"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["caption"].as_str().unwrap().starts_with(caption))
        .unwrap_or_else(|| panic!("no figure {caption}"))
}

fn value(figure: &serde_json::Value, measure: &str, statistic: &str) -> f64 {
    figure["measures"][measure][statistic].as_f64().unwrap()
}

#[test]
fn every_lesson_shows_what_it_says() {
    let dir = tempfile::tempdir().unwrap();
    let developable = lesson("developable", dir.path());
    for caption in ["half cylinder", "cone patch"] {
        let f = figure(&developable, caption);
        assert!(
            value(f, "symmetric-dirichlet", "max") < 1.001,
            "{caption} unrolls"
        );
    }
    let cap = figure(&developable, "sphere cap");
    assert!(
        value(cap, "symmetric-dirichlet", "max") > 1.02,
        "a cap cannot"
    );

    let negative = lesson("negative-weights", dir.path());
    assert!(figure(&negative, "harmonic")["flipped"].as_u64().unwrap() > 0);
    assert_eq!(figure(&negative, "Tutte")["flipped"], 0);
    assert_eq!(figure(&negative, "mean value")["flipped"], 0);

    let boundary = lesson("boundary", dir.path());
    let free = value(figure(&boundary, "LSCM"), "conformal-ratio", "mean");
    let fixed = value(figure(&boundary, "Tutte"), "conformal-ratio", "mean");
    assert!(free < 1.01 && fixed > 2.0, "free {free}, fixed {fixed}");

    let resolution = lesson("resolution", dir.path());
    let lscm = |c| value(figure(&resolution, c), "conformal-ratio", "max");
    assert!((lscm("LSCM, regular") - lscm("LSCM, graded")).abs() < 0.01);
    let tutte = |c| value(figure(&resolution, c), "symmetric-dirichlet", "max");
    assert!(tutte("Tutte, graded") > 2.0 * tutte("Tutte, regular"));

    let overlap = lesson("overlap", dir.path());
    let strip = figure(&overlap, "helicoid");
    assert_eq!(strip["flipped"], 0, "locally injective");
    assert!(
        strip["overlapping_pairs"].as_u64().unwrap() > 0,
        "globally not"
    );

    let cuts = lesson("cuts", dir.path());
    let figures = cuts["figures"].as_array().unwrap();
    assert_eq!(figures.len(), 8);
    for pair in figures.windows(2) {
        let seams = |f: &serde_json::Value| f["seam_length"].as_f64().unwrap();
        let mean = |f: &serde_json::Value| value(f, "symmetric-dirichlet", "mean");
        assert!(seams(&pair[1]) > seams(&pair[0]), "more cuts, longer seams");
        assert!(
            mean(&pair[1]) < mean(&pair[0]),
            "more cuts, less distortion"
        );
    }
    assert!(dir.path().join("cuts/distortion-vs-seams.png").exists());

    let projections = lesson("projections", dir.path());
    let stereo = figure(&projections, "stereographic");
    let lambert = figure(&projections, "Lambert");
    assert!(value(stereo, "conformal-ratio", "max") < value(lambert, "conformal-ratio", "max"));
    assert!(value(lambert, "area-ratio", "max") < value(stereo, "area-ratio", "max"));
}

#[test]
fn an_unknown_lesson_names_the_lessons() {
    let result = uvlab(&["lesson", "nope", "-o", "/tmp/uvlab-never"]);
    assert!(!result.status.success());
    let message = stderr(&result);
    assert!(
        message.contains("nope") && message.contains("projections"),
        "{message}"
    );
    let list = uvlab(&["lesson", "--list"]);
    assert!(list.status.success());
    assert_eq!(String::from_utf8_lossy(&list.stdout).lines().count(), 7);
}
