//! The side panel's teaching controls: Tissot's indicatrices (how many, how large) and the
//! comparison of two layouts (keep A, the table of both summaries, stop).

use super::{Command, UvlabApp};
use crate::distortion::tissot::{MAX_SAMPLES, TissotOptions};

/// A checkbox for Tissot's indicatrices and, when on, their count and size.
pub fn tissot_controls(ui: &mut egui::Ui, app: &mut UvlabApp) {
    let mut on = app.look.tissot.is_some();
    let tip = "The image of a small circle under the map, on evenly spread triangles: in UV the \
               image of a circle on the surface, in 3D the preimage of a circle in the texture. \
               Axes σ1 and σ2; a circle where the map is conformal, the circle's area where it \
               is equiareal. Filled in the colour of the measure.";
    if ui
        .checkbox(&mut on, "Tissot's indicatrices")
        .on_hover_text(tip)
        .changed()
    {
        let options = on.then(|| app.look.tissot.unwrap_or_default());
        app.send(Command::SetTissot(options));
    }
    let Some(mut options) = app.look.tissot else {
        return;
    };
    let count = ui.add(
        egui::Slider::new(&mut options.samples, 10..=MAX_SAMPLES)
            .logarithmic(true)
            .text("ellipses"),
    );
    let size = ui.add(egui::Slider::new(&mut options.size, 0.05..=1.0).text("size"));
    if count.changed() || size.changed() {
        app.send(Command::SetTissot(Some(TissotOptions { ..options })));
    }
}

/// Keep the layout as A; when comparing, the table of A's and B's summaries.
pub fn compare_controls(ui: &mut egui::Ui, app: &mut UvlabApp) {
    ui.horizontal_wrapped(|ui| {
        let keep = Command::KeepAsA;
        let label = if app.comparison.is_some() {
            "Keep this layout as A".to_string()
        } else {
            keep.label()
        };
        let button = ui.add_enabled(app.outcome.is_some(), egui::Button::new(label));
        if button.on_hover_text(keep.tooltip()).clicked() {
            app.send(keep);
        }
        if app.comparison.is_some() && ui.button(Command::StopComparing.label()).clicked() {
            app.send(Command::StopComparing);
        }
    });
    let (Some(comparison), Some(b)) = (&app.comparison, &app.outcome) else {
        return;
    };
    let Some(compared) = &comparison.compared else {
        ui.label("A and B are layouts of different meshes.");
        return;
    };
    let times = app
        .show_timings
        .then_some([comparison.a.timings.total, b.timings.total]);
    let rows = crate::render::comparison::summary_rows(
        [&comparison.a, b],
        &comparison.names,
        &compared.scales,
        app.look.measure,
        times,
    );
    egui::Grid::new("compare table")
        .num_columns(3)
        .striped(true)
        .show(ui, |ui| {
            for (i, row) in rows.iter().enumerate() {
                for cell in row {
                    if i == 0 {
                        ui.strong(cell);
                    } else {
                        ui.label(cell);
                    }
                }
                ui.end_row();
            }
        });
}
