//! The side panel's teaching controls: Tissot's indicatrices (how many, how large).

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
