//! The editor window, driven through egui_kittest with the wgpu renderer (a software
//! rasterizer in CI): snapshots of the whole window, and state after clicks.
//!
//! Snapshots live in `tests/snapshots/`; `UPDATE_SNAPSHOTS=1 cargo test --test editor` writes
//! new ones. Look at every PNG before committing it.

use egui_kittest::kittest::Queryable as _;
use uvlab::app::Command;
use uvlab::distortion::Measure;
use uvlab::render::Shading;
use uvlab::unwrap::Method;

mod support;

use support::{harness, settle, snapshot};

#[test]
fn starts_on_the_default_mesh_unwrapped() {
    let mut harness = harness();
    let app = harness.state();
    assert!(app.document.name.contains("mug"));
    let outcome = app
        .outcome
        .as_ref()
        .expect("the default mesh is unwrapped at start");
    assert_eq!(outcome.report.flipped_triangles, 0);
    assert!(outcome.packing.is_some_and(|p| p.utilization > 0.5));
    // The method panel and the statistics are there, by their labels.
    harness.get_by_label("LSCM");
    harness.get_by_label("Flipped triangles");
    snapshot(&mut harness, "startup");
}

#[test]
fn clicking_a_method_changes_uvs_and_statistics() {
    let mut harness = harness();
    let before = harness.state().outcome.clone().unwrap();
    harness.get_by_label("Tutte (uniform)").click();
    settle(&mut harness);
    let app = harness.state();
    assert_eq!(app.settings.method, Method::Tutte);
    let after = app.outcome.as_ref().unwrap();
    assert_ne!(before.layout.corner_uvs, after.layout.corner_uvs);
    let ratio =
        |o: &uvlab::unwrap::pipeline::Outcome| o.report.measure(Measure::ConformalRatio).mean;
    assert!(
        ratio(after) > ratio(&before),
        "Tutte is less conformal than LSCM: {} vs {}",
        ratio(after),
        ratio(&before)
    );
    snapshot(&mut harness, "method_tutte");
}

#[test]
fn undo_restores_the_method() {
    let mut harness = harness();
    harness.get_by_label("Harmonic (cotan)").click();
    // The undoer keeps a state once it has been stable for a moment.
    harness.run_steps(8);
    settle(&mut harness);
    harness.state_mut().send(Command::Undo);
    harness.run_steps(2);
    settle(&mut harness);
    assert_eq!(harness.state().settings.method, Method::Lscm);
}

#[test]
fn each_shading_mode() {
    let mut harness = harness();
    let mut previous: Option<Vec<[u8; 4]>> = None;
    for shading in [
        Shading::Grid,
        Shading::Circles,
        Shading::Charts,
        Shading::Plain,
    ] {
        harness.get_by_label(shading.label()).click();
        harness.run_steps(3);
        assert_eq!(harness.state().look.shading, shading);
        // The 3D view's pixels change with the mode (not only the button's highlight): the
        // mug covers a small part of the view, and from grid to circles 15k pixels change.
        let (view, _, _) = harness.state().view_rects.unwrap();
        let pixels = view_pixels(&mut harness, view);
        if let Some(before) = &previous {
            let changed = pixels.iter().zip(before).filter(|(a, b)| a != b).count();
            assert!(
                changed > 5000,
                "{shading:?} redraws the mesh: {changed} of {} pixels changed",
                pixels.len()
            );
        }
        previous = Some(pixels);
        snapshot(
            &mut harness,
            &format!("shading_{}", shading.label().to_lowercase()),
        );
    }
}

/// The rendered pixels inside `rect` (in points; the harness draws one pixel per point).
fn view_pixels(
    harness: &mut egui_kittest::Harness<'static, uvlab::app::UvlabApp>,
    rect: egui::Rect,
) -> Vec<[u8; 4]> {
    let image = harness.render().expect("the window renders");
    let (x0, y0) = (rect.min.x.max(0.0) as u32, rect.min.y.max(0.0) as u32);
    let (x1, y1) = (
        (rect.max.x as u32).min(image.width()),
        (rect.max.y as u32).min(image.height()),
    );
    (y0..y1)
        .flat_map(|y| (x0..x1).map(move |x| (x, y)))
        .map(|(x, y)| image.get_pixel(x, y).0)
        .collect()
}

#[test]
fn heatmap_with_its_legend() {
    let mut harness = harness();
    harness
        .state_mut()
        .send(Command::SetMeasure(Measure::AreaRatio));
    harness.run_steps(3);
    let legend = harness.state().legend.expect("a heatmap has a legend");
    assert!(
        legend.kind == uvlab::render::heat_scale::ScaleKind::DivergingLog,
        "area ratio is drawn on a diverging log scale"
    );
    assert!(legend.low < 1.0 && legend.high > 1.0);
    snapshot(&mut harness, "heatmap_area_ratio");
    harness
        .state_mut()
        .send(Command::SetMeasure(Measure::ConformalRatio));
    harness.run_steps(3);
    let legend = harness.state().legend.unwrap();
    assert_eq!(legend.low, 1.0, "a sequential scale starts at the ideal");
    snapshot(&mut harness, "heatmap_conformal_ratio");
}

#[test]
fn uv_panel_zoomed_by_the_wheel() {
    let mut harness = harness();
    let before = harness.state().uv_camera;
    // The UV panel is the right half of the window below the menu.
    let over_uv = egui::pos2(support::WINDOW[0] * 0.8, support::WINDOW[1] * 0.5);
    harness.hover_at(over_uv);
    for _ in 0..4 {
        harness.event(egui::Event::MouseWheel {
            unit: egui::MouseWheelUnit::Point,
            delta: egui::vec2(0.0, 120.0),
            modifiers: egui::Modifiers::NONE,
            phase: egui::TouchPhase::Move,
            source: egui::MouseWheelSource::Unknown,
        });
        harness.run_steps(2);
    }
    harness.run_steps(10);
    let after = harness.state().uv_camera;
    assert!(
        after.half_height < 0.7 * before.half_height,
        "the wheel zooms the UV panel in: {} → {}",
        before.half_height,
        after.half_height
    );
    snapshot(&mut harness, "uv_zoomed");
}

#[test]
fn a_bad_file_keeps_the_open_document() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("broken.obj");
    std::fs::write(&bad, "v 0 0 0\nv 1 0 0\nf 1 2 9\n").unwrap();
    let mut harness = harness();
    harness.state_mut().open(&bad);
    harness.run_steps(2);
    let app = harness.state();
    assert!(app.document.name.contains("mug"), "the mug is still open");
    let error = app.error.as_deref().expect("the error is shown");
    assert!(error.contains("broken.obj"), "{error}");
    assert!(app.outcome.is_some());
}

#[test]
fn tool_shortcuts() {
    let mut harness = harness();
    harness.key_press(egui::Key::S);
    harness.run_steps(2);
    assert_eq!(harness.state().tool, uvlab::app::tools::Tool::Seams);
    harness.key_press(egui::Key::P);
    harness.run_steps(2);
    assert_eq!(harness.state().tool, uvlab::app::tools::Tool::Pins);
}

/// Mean brightness of pixels (RGB mean).
fn brightness(pixels: &[[u8; 4]]) -> f64 {
    let sum: f64 = pixels
        .iter()
        .map(|p| (p[0] as f64 + p[1] as f64 + p[2] as f64) / 3.0)
        .sum();
    sum / pixels.len().max(1) as f64
}

/// The pixels of `after` where `before` shows the mesh (not the views' dark backdrop), in
/// both images.
fn mesh_pixels(before: &[[u8; 4]], after: &[[u8; 4]]) -> (Vec<[u8; 4]>, Vec<[u8; 4]>) {
    before
        .iter()
        .zip(after)
        .filter(|(b, _)| b[0] > 45 || b[1] > 45 || b[2] > 50)
        .map(|(b, a)| (*b, *a))
        .unzip()
}

/// A brush on the histogram's top bins keeps the triangles in them lit and dims the rest, in
/// the 3D view and in the UV panel alike; clearing it gives the views back.
#[test]
fn histogram_brush_lights_its_triangles_in_both_views() {
    let mut harness = harness();
    harness
        .state_mut()
        .send(Command::SetMeasure(Measure::ConformalRatio));
    harness.run_steps(3);
    let (surface, uv, _) = harness.state().view_rects.expect("the views are drawn");
    let before = [
        view_pixels(&mut harness, surface),
        view_pixels(&mut harness, uv),
    ];
    harness.state_mut().send(Command::Brush(Some((30, 41))));
    harness.run_steps(3);
    let app = harness.state();
    let brushing = app.brushing.as_ref().expect("the heatmap has a histogram");
    let brushed = brushing.brushed_faces();
    let count = brushed.iter().filter(|&&b| b).count();
    assert!(
        count > 0 && count < brushed.len() / 2,
        "the top bins hold some of the triangles: {count} of {}",
        brushed.len()
    );
    let after = [
        view_pixels(&mut harness, surface),
        view_pixels(&mut harness, uv),
    ];
    // Most of the mesh lies outside the top bins: most of its pixels turn much darker.
    for (k, view) in ["3D", "UV"].iter().enumerate() {
        let (b, a) = mesh_pixels(&before[k], &after[k]);
        let dimmed = b
            .iter()
            .zip(&a)
            .filter(|(b, a)| brightness(&[**a]) < 0.6 * brightness(&[**b]))
            .count();
        assert!(
            dimmed > b.len() / 2,
            "the {view} view dims what the brush leaves out: {dimmed} of {} pixels",
            b.len()
        );
    }
    // The side panel scrolled down to the histogram, as a wheel over it would.
    harness.hover_at(egui::pos2(150.0, 400.0));
    for _ in 0..6 {
        harness.event(egui::Event::MouseWheel {
            unit: egui::MouseWheelUnit::Point,
            delta: egui::vec2(0.0, -120.0),
            modifiers: egui::Modifiers::NONE,
            phase: egui::TouchPhase::Move,
            source: egui::MouseWheelSource::Unknown,
        });
        harness.run_steps(1);
    }
    harness.run_steps(2);
    snapshot(&mut harness, "histogram_brushed");
    harness.state_mut().send(Command::Brush(None));
    harness.run_steps(3);
    let cleared = view_pixels(&mut harness, surface);
    assert_eq!(cleared, before[0], "a cleared brush gives the 3D view back");
}

/// Tissot's indicatrices over both views, coloured by the measure; off again, the views are
/// what they were.
#[test]
fn tissot_ellipses_over_both_views() {
    let mut harness = harness();
    let (surface, uv, _) = harness.state().view_rects.expect("the views are drawn");
    let before = [
        view_pixels(&mut harness, surface),
        view_pixels(&mut harness, uv),
    ];
    let options = uvlab::distortion::tissot::TissotOptions::default();
    harness.state_mut().send(Command::SetTissot(Some(options)));
    harness.run_steps(3);
    for (k, rect) in [surface, uv].into_iter().enumerate() {
        let after = view_pixels(&mut harness, rect);
        let changed = before[k].iter().zip(&after).filter(|(b, a)| b != a).count();
        assert!(
            changed > after.len() / 20,
            "view {k}: {changed} of {} pixels under ellipses",
            after.len()
        );
    }
    snapshot(&mut harness, "tissot_ellipses");
    harness.state_mut().send(Command::SetTissot(None));
    harness.run_steps(3);
    assert_eq!(view_pixels(&mut harness, uv), before[1]);
}

/// SLIM keeps its iterates: the scrub shows the first in both views (its chart's UVs, its own
/// heatmap), plays on from it, and "Final" gives back the result exactly.
#[test]
fn scrubbing_the_iterations_shows_each_and_gives_the_result_back() {
    let mut harness = harness();
    harness.state_mut().send(Command::SetMethod(Method::Slim));
    settle(&mut harness);
    let kept = harness.state().history.entries.len();
    assert!(kept >= 5, "SLIM keeps its iterates: {kept}");
    let result = support::shown_uvs(&harness);
    let (_, uv, _) = harness.state().view_rects.expect("the views are drawn");
    let before = view_pixels(&mut harness, uv);
    harness.state_mut().send(Command::ScrubTo(Some(0), false));
    harness.run_steps(3);
    let first = support::shown_uvs(&harness);
    let moved = first.iter().zip(&result).filter(|(a, b)| a != b).count();
    assert!(
        moved > first.len() / 4,
        "the first iterate differs: {moved} corners"
    );
    assert_ne!(
        view_pixels(&mut harness, uv),
        before,
        "the UV panel shows it"
    );
    snapshot(&mut harness, "scrub_first_iterate");
    harness.state_mut().send(Command::ScrubTo(Some(0), true));
    for _ in 0..6 {
        std::thread::sleep(std::time::Duration::from_millis(130));
        harness.run_steps(1);
    }
    let index = harness.state().scrub.as_ref().map(|s| s.index);
    assert!(index.is_some_and(|i| i >= 2), "playing steps on: {index:?}");
    harness.state_mut().send(Command::ScrubTo(None, false));
    harness.run_steps(3);
    assert_eq!(
        support::shown_uvs(&harness),
        result,
        "the result is back, exactly"
    );
    assert_eq!(view_pixels(&mut harness, uv), before);
}

/// Compare: the layout kept as A beside the current one (B). Against itself, A has B's
/// colours face for face and a difference of 0 (a grey view); against SLIM, one colour range
/// for both, each with its own summary, a coloured difference, and both in the table.
#[test]
fn compare_view_shares_one_range_and_shows_the_difference() {
    let mut harness = harness();
    harness
        .state_mut()
        .send(Command::SetMeasure(Measure::ConformalRatio));
    harness.run_steps(3);
    harness.state_mut().send(Command::KeepAsA);
    harness.run_steps(3);
    let comparison = harness.state().comparison.as_ref().expect("comparing");
    let compared = comparison.compared.as_ref().expect("compared");
    assert_eq!(compared.colors[0], compared.colors[1]);
    assert!(compared.ratios.iter().all(|d| d.is_nan() || *d == 0.0));
    let rects = comparison.rects.expect("A's row is drawn");
    // Hue shows as a gap between red and blue; grey shading and the caption have none.
    let hued = |pixels: &[[u8; 4]]| {
        let hued = pixels
            .iter()
            .filter(|p| (p[0] as i32 - p[2] as i32).abs() > 24)
            .count();
        hued as f64 / pixels.len() as f64
    };
    let difference = view_pixels(&mut harness, rects[2]);
    assert_eq!(
        hued(&difference),
        0.0,
        "a layout against itself: no difference"
    );

    harness.state_mut().send(Command::SetMethod(Method::Slim));
    settle(&mut harness);
    let app = harness.state();
    let comparison = app.comparison.as_ref().expect("still comparing");
    assert_eq!(comparison.names, ["LSCM".to_string(), "SLIM".to_string()]);
    let compared = comparison.compared.as_ref().expect("compared");
    let [a, b] = compared.scales;
    assert_eq!((a.low, a.high, a.kind), (b.low, b.high, b.kind));
    for k in 0..=20 {
        let value = a.low + (a.high - a.low) * 1.1 * k as f64 / 20.0;
        assert_eq!(a.color(value), b.color(value), "one colour for {value}");
    }
    assert_eq!(app.legend.map(|l| (l.low, l.high)), Some((b.low, b.high)));
    let mean =
        |o: &uvlab::unwrap::pipeline::Outcome| o.report.measure(Measure::ConformalRatio).mean;
    let outcome = app.outcome.as_ref().unwrap();
    assert!((a.summary.mean - mean(&comparison.a)).abs() < 1e-9 * mean(&comparison.a));
    assert!((b.summary.mean - mean(outcome)).abs() < 1e-9 * mean(outcome));
    assert!(
        b.summary.mean > a.summary.mean,
        "SLIM is less conformal than LSCM"
    );
    let changed = compared.ratios.iter().filter(|d| d.abs() > 1e-3).count();
    assert!(
        changed > compared.ratios.len() / 2,
        "{changed} faces differ"
    );
    harness.get_by_label("B: SLIM");
    harness.get_by_label("95th percentile");
    let difference = view_pixels(&mut harness, rects[2]);
    assert!(hued(&difference) > 0.05, "the difference is coloured");
    snapshot(&mut harness, "compare_view");

    harness.state_mut().send(Command::StopComparing);
    harness.run_steps(3);
    let app = harness.state();
    assert!(app.comparison.is_none());
    let alone = app.legend.expect("a heatmap");
    assert!(
        alone.high != b.high || alone.low != b.low,
        "B alone has its own range again"
    );
}

/// The "Hull fill" slider sets the fill below which Segment cuts charts for packing: at 0 the
/// knight's charts stay as the merge left them; at the default some are cut, and the packed
/// layout uses more of the square (on the mug, whose body sets the packing's scale, a cut
/// handle piece changes nothing).
#[test]
fn the_hull_fill_slider_sets_the_cuts_for_packing() {
    let mut harness = harness();
    assert!(harness.query_all_by_label("Hull fill").next().is_some());
    harness
        .state_mut()
        .open(&uvlab::fixtures::shared_mesh_path("decimated-knight.obj"));
    settle(&mut harness);
    let segment = |harness: &mut egui_kittest::Harness<'static, uvlab::app::UvlabApp>,
                   fill: f64| {
        harness.state_mut().send(Command::SetHullFill(fill));
        harness.state_mut().send(Command::SegmentCharts);
        settle(harness);
        let app = harness.state();
        let uvlab::unwrap::SeamChoice::Charts(segmentation) = &app.settings.seams else {
            panic!("Segment sets charts mode");
        };
        assert_eq!(segmentation.min_hull_fill, fill);
        let outcome = app.outcome.as_ref().unwrap();
        assert_eq!(outcome.report.flipped_triangles, 0);
        assert!(outcome.overlapping_pairs.is_empty());
        (
            outcome.layout.chart_count,
            outcome.packing.unwrap().utilization,
        )
    };
    let (whole, whole_use) = segment(&mut harness, 0.0);
    let (cut, cut_use) = segment(&mut harness, 0.75);
    assert!(cut > whole, "{cut} charts against {whole}");
    assert!(cut_use > whole_use, "{cut_use} against {whole_use}");
}
