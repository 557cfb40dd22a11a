//! The editor test helper (after rerun's `re_ui::testing`): window size, renderer, snapshot
//! thresholds and settling, in one place for every GUI test.
#![allow(dead_code)]

use egui_kittest::{Harness, SnapshotOptions};
use uvlab::app::{Document, UvlabApp};

/// A few pixels may differ between CPUs (the software rasterizer's vector width), but fewer
/// than the smallest change that matters: one digit of the statistics panel changed from 0 to
/// 1 moves 15 pixels (measured). On the machine the snapshots were made on, 0 differ.
pub const MAX_FAILED_PIXELS: usize = 8;

pub const WINDOW: [f32; 2] = [1280.0, 760.0];

/// The app on the built-in mug, with no recovery file, settled.
pub fn harness() -> Harness<'static, UvlabApp> {
    harness_with(None)
}

/// The app keeping its recovery file at `recovery` (and offering one found there).
pub fn harness_with(recovery: Option<std::path::PathBuf>) -> Harness<'static, UvlabApp> {
    let mut harness = Harness::builder()
        .with_size(WINDOW)
        .with_pixels_per_point(1.0)
        .with_render_cursor(false)
        .wgpu()
        .build_eframe(move |cc| {
            let mut app =
                UvlabApp::new(&cc.egui_ctx, Document::default_mesh()).with_recovery(recovery);
            // Timings differ from run to run: they stay out of snapshots.
            app.show_timings = false;
            app
        });
    settle(&mut harness);
    harness
}

/// Lets the solver finish and the window catch up with its result.
pub fn settle(harness: &mut Harness<'static, UvlabApp>) {
    harness.run_steps(2);
    harness.state_mut().wait_for_solve();
    harness.run_steps(3);
    assert!(!harness.state().is_solving());
}

pub fn snapshot(harness: &mut Harness<'static, UvlabApp>, name: &str) {
    let options = SnapshotOptions::new()
        .threshold(0.6)
        .max_failed_pixels(MAX_FAILED_PIXELS);
    harness.snapshot_options(name, &options);
}

/// A primary-button drag through `points` (in points), a frame per step, as a hand would.
pub fn drag(harness: &mut Harness<'static, UvlabApp>, points: &[egui::Pos2]) {
    harness.hover_at(points[0]);
    harness.run_steps(1);
    harness.drag_at(points[0]);
    harness.run_steps(1);
    for &p in &points[1..] {
        harness.hover_at(p);
        harness.run_steps(1);
    }
    harness.drop_at(*points.last().unwrap());
    harness.run_steps(1);
}

/// The corner UVs of the layout on screen.
pub fn shown_uvs(harness: &Harness<'static, UvlabApp>) -> Vec<glam::DVec2> {
    harness
        .state()
        .outcome
        .as_ref()
        .unwrap()
        .layout
        .corner_uvs
        .clone()
}

/// Lets the undoer take the current state as a step of its own (it keeps a state once it has
/// been stable for a second; a harness step is a quarter of one), with the solve finished.
pub fn let_undo_keep(harness: &mut Harness<'static, UvlabApp>) {
    harness.run_steps(6);
    settle(harness);
}

/// Ctrl+Z shows `before` again and Ctrl+Shift+Z `after` (the layout shown now), each solve
/// waited for.
pub fn assert_undo_redo(
    harness: &mut Harness<'static, UvlabApp>,
    before: &[glam::DVec2],
    after: &[glam::DVec2],
) {
    let_undo_keep(harness);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    settle(harness);
    assert_eq!(shown_uvs(harness), before, "undo");
    let redo = egui::Modifiers::COMMAND | egui::Modifiers::SHIFT;
    harness.key_press_modifiers(redo, egui::Key::Z);
    settle(harness);
    assert_eq!(shown_uvs(harness), after, "redo");
}

/// The mug's charts, largest first (the body, then the handle).
pub fn charts_by_size(harness: &Harness<'static, UvlabApp>) -> Vec<u32> {
    let layout = &harness.state().outcome.as_ref().unwrap().layout;
    let mut sizes = vec![0usize; layout.chart_count];
    for &c in &layout.face_chart {
        sizes[c as usize] += 1;
    }
    let mut charts: Vec<u32> = (0..layout.chart_count as u32).collect();
    charts.sort_by_key(|&c| std::cmp::Reverse(sizes[c as usize]));
    charts
}

/// A click at `at` (in points) with `modifiers` held, a frame per step.
pub fn click(harness: &mut Harness<'static, UvlabApp>, at: egui::Pos2, modifiers: egui::Modifiers) {
    harness.hover_at(at);
    harness.run_steps(1);
    harness.event(egui::Event::ModifiersChanged(modifiers));
    for pressed in [true, false] {
        harness.event(egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers,
        });
        harness.run_steps(1);
    }
    harness.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    harness.run_steps(1);
}
