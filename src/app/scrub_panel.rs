//! Scrubbing the iterations of an iterative method (SLIM, ARAP, ABF++): the energy of each kept
//! iterate as a plot on a log scale, a slider over the kept iterates that shows the one it is
//! on in both views (its chart takes the iterate's UVs, fitted into the box the chart has in
//! the result, and the heatmap is measured anew), and play/pause. The result comes back when
//! the slider reaches the end, on "Final", or with the next solve.

use std::time::{Duration, Instant};

use egui_plot::{Line, Plot, PlotPoints, VLine};

use super::{Command, UvlabApp};
use crate::distortion::TriangleMap;
use crate::mesh::UvLayout;
use crate::render::heat_scale::format_value;

/// Time between iterates while playing.
const PLAY_STEP: Duration = Duration::from_millis(120);

/// The iterate shown instead of the result, and what to put back.
#[derive(Clone, Debug)]
pub struct Scrub {
    /// Index into the history's kept iterates.
    pub index: usize,
    pub playing: bool,
    last_step: Instant,
    /// The result's layout and maps, put back when the scrub ends.
    final_layout: UvLayout,
    final_maps: Vec<TriangleMap>,
}

impl UvlabApp {
    /// Shows kept iterate `index` in both views, or (`None`) the result again.
    pub(super) fn show_iterate(&mut self, index: Option<usize>, playing: bool) {
        let Some(outcome) = &mut self.outcome else {
            return;
        };
        if let Some(scrub) = self.scrub.take() {
            outcome.layout = scrub.final_layout;
            outcome.maps = scrub.final_maps;
        }
        self.scene_stale = true;
        let Some(index) = index else { return };
        let Some(entry) = self.history.entries.get(index) else {
            return;
        };
        let Some(shape) = self.history.shape_of(entry.chart) else {
            return;
        };
        let face_count = outcome.layout.face_chart.len();
        if shape.faces.iter().any(|&f| f as usize >= face_count) {
            return;
        }
        let final_layout = outcome.layout.clone();
        let final_maps = outcome.maps.clone();
        super::solving::place_in_box(
            &mut outcome.layout,
            &shape.faces,
            &shape.corner_uvs(&entry.uvs),
        );
        outcome.maps = crate::distortion::triangle_maps(&self.document.mesh, &outcome.layout);
        self.status = format!(
            "Iteration {} of chart {} (energy {:.6})",
            entry.iteration, entry.chart, entry.energy
        );
        self.scrub = Some(Scrub {
            index,
            playing,
            last_step: Instant::now(),
            final_layout,
            final_maps,
        });
    }

    /// While playing, the next iterate once its time has come; the result after the last.
    pub(super) fn advance_scrub(&mut self, ctx: &egui::Context) {
        let Some(scrub) = &self.scrub else { return };
        if !scrub.playing {
            return;
        }
        if scrub.last_step.elapsed() < PLAY_STEP {
            ctx.request_repaint_after(PLAY_STEP);
            return;
        }
        let next = scrub.index + 1;
        let more = next < self.history.entries.len();
        self.show_iterate(more.then_some(next), true);
        ctx.request_repaint_after(PLAY_STEP);
    }
}

/// The energy plot, the slider and play/pause, when the last run kept iterates.
pub fn scrub_section(ui: &mut egui::Ui, app: &mut UvlabApp) {
    let history = app.history.clone();
    let entries = &history.entries;
    if entries.len() < 2 || app.iterating.is_some() {
        return;
    }
    let shown = app.scrub.as_ref().map(|s| s.index);
    let playing = app.scrub.as_ref().is_some_and(|s| s.playing);
    let last = entries.len() - 1;
    // One curve per chart, log10 of the energy against the iteration.
    let mut curves: Vec<(usize, Vec<[f64; 2]>)> = Vec::new();
    for e in entries.iter().filter(|e| e.energy > 0.0) {
        let point = [e.iteration as f64, e.energy.log10()];
        match curves.last_mut() {
            Some((chart, points)) if *chart == e.chart => points.push(point),
            _ => curves.push((e.chart, vec![point])),
        }
    }
    let marker = shown.map(|i| &entries[i]);
    Plot::new("energy per iteration")
        .height(110.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .y_axis_formatter(|mark, _| format_value(10f64.powf(mark.value)))
        .x_axis_label("iteration")
        .show(ui, |plot| {
            for (chart, points) in curves.iter().take(12) {
                plot.line(Line::new(
                    format!("chart {chart}"),
                    PlotPoints::from(points.clone()),
                ));
            }
            if let Some(e) = marker {
                plot.vline(VLine::new("shown", e.iteration as f64).color(egui::Color32::WHITE));
            }
        });
    let mut index = shown.unwrap_or(last);
    ui.horizontal(|ui| {
        let label = if playing { "Pause" } else { "Play" };
        if ui.button(label).clicked() {
            let from = if playing || index < last { index } else { 0 };
            app.send(Command::ScrubTo(Some(from), !playing));
        }
        let slider = egui::Slider::new(&mut index, 0..=last).text("iterate");
        if ui.add(slider).changed() {
            app.send(Command::ScrubTo((index < last).then_some(index), false));
        }
        if shown.is_some() && ui.button("Final").clicked() {
            app.send(Command::ScrubTo(None, false));
        }
    });
    let e = &entries[index];
    ui.small(format!(
        "Iteration {} of chart {}: energy {:.6} (log scale above; {} of {} iterates kept).",
        e.iteration,
        e.chart,
        e.energy,
        entries.len(),
        history.seen
    ));
}
