//! The side panel: tools, method and its options, display, legend and statistics. Every change
//! goes out as a [`Command`]; the panel reads the app but never writes its state.

use super::menus::{command_button, slider_row};
use super::tools::Tool;
use super::{Command, UvlabApp};
use crate::choice::Choice;
use crate::distortion::Measure;
use crate::param::slim::SlimEnergy;
use crate::param::{BoundaryShape, BoundarySpacing};
use crate::render::Shading;
use crate::render::heat_scale::format_value;
use crate::render::legend;
use crate::render::scene::HeatScale;
use crate::unwrap::settings::MAX_ITERATIONS;
use crate::unwrap::{Method, SeamChoice};

pub fn method_panel(ui: &mut egui::Ui, app: &mut UvlabApp) {
    tools_section(ui, app);
    ui.separator();
    method_section(ui, app);
    ui.separator();
    display_section(ui, app);
    super::teaching_panel::tissot_controls(ui, app);
    super::teaching_panel::compare_controls(ui, app);
    if app.legend.is_some() {
        ui.separator();
        ui.heading("Histogram");
        super::histogram_panel::histogram_section(ui, app);
    }
    ui.separator();
    ui.heading("Statistics");
    statistics(ui, app);
}

fn tools_section(ui: &mut egui::Ui, app: &mut UvlabApp) {
    ui.heading("Tools");
    ui.horizontal(|ui| {
        for tool in [Tool::Navigate, Tool::Seams, Tool::Pins] {
            let command = Command::SetTool(tool);
            let hint = app
                .keymap
                .shortcut(&command)
                .map(|s| format!(" ({})", ui.ctx().format_shortcut(&s)))
                .unwrap_or_default();
            if ui
                .selectable_label(app.tool == tool, tool.label())
                .on_hover_text(format!("{}{hint}", tool.hint()))
                .clicked()
            {
                app.send(command);
            }
        }
    });
    ui.horizontal_wrapped(|ui| {
        for command in [
            Command::CutToDisk,
            Command::SegmentCharts,
            Command::ClearSeams,
        ] {
            let tip = command.tooltip();
            if ui
                .button(command.short_label())
                .on_hover_text(tip)
                .clicked()
            {
                app.send(command);
            }
        }
    });
    ui.horizontal(|ui| {
        let mut angle = app.sharp_angle;
        let slider = egui::Slider::new(&mut angle, 10.0..=120.0)
            .suffix("°")
            .text("Angle");
        if ui.add(slider).changed() {
            app.send(Command::SetSharpAngle(angle));
        }
        let command = Command::SeamsFromSharp(app.sharp_angle);
        if ui
            .button("Sharp edges")
            .on_hover_text(command.tooltip())
            .clicked()
        {
            app.send(command);
        }
    });
    let tip = "Segment's distortion budget: the layout's mean symmetric Dirichlet (1 is no \
               stretch). Lower cuts more charts, higher fewer; press Segment to apply.";
    if let Some(b) = slider_row(ui, app.distortion_budget, 1.002..=1.3, 3, "Budget", tip) {
        app.send(Command::SetDistortionBudget(b));
    }
    let tip = "Segment cuts a chart in two for packing when it covers less than this of its \
               convex hull and its halves cover theirs better (0: never). Compact charts use \
               more of the square, for a little more seam; press Segment to apply.";
    if let Some(f) = slider_row(ui, app.hull_fill, 0.0..=1.0, 2, "Hull fill", tip) {
        app.send(Command::SetHullFill(f));
    }
    ui.horizontal(|ui| {
        ui.label(format!("{} pins", app.settings.pins.len()));
        command_button(ui, app, Command::ClearPins);
    });
}

fn method_section(ui: &mut egui::Ui, app: &mut UvlabApp) {
    ui.heading("Method");
    for method in Method::ALL {
        if ui
            .selectable_label(app.settings.method == method, method.label())
            .clicked()
        {
            app.send(Command::SetMethod(method));
        }
    }
    if app.settings.method.has_fixed_boundary() {
        ui.horizontal(|ui| {
            ui.label("Boundary");
            for (shape, label) in [
                (BoundaryShape::Circle, "Circle"),
                (BoundaryShape::Square, "Square"),
            ] {
                if ui
                    .selectable_label(app.settings.boundary == shape, label)
                    .clicked()
                {
                    app.send(Command::SetBoundary(shape));
                }
            }
        });
        ui.horizontal(|ui| {
            ui.label("Spacing");
            for (spacing, label) in [
                (BoundarySpacing::ArcLength, "Arc length"),
                (BoundarySpacing::Uniform, "Uniform"),
            ] {
                if ui
                    .selectable_label(app.settings.spacing == spacing, label)
                    .clicked()
                {
                    app.send(Command::SetSpacing(spacing));
                }
            }
        });
    }
    if app.settings.method.is_iterative() {
        iterative_options(ui, app);
    }
    ui.label(match &app.settings.seams {
        SeamChoice::None => "Seams: none".to_string(),
        SeamChoice::Auto => "Seams: only the cuts needed".to_string(),
        SeamChoice::Charts(_) => "Seams: segmentation into charts".to_string(),
        SeamChoice::Sharp { angle } => format!("Seams: sharp edges over {angle:.0}°"),
        SeamChoice::Edges { edges } => {
            format!("Seams: {} edges by hand, then what is needed", edges.len())
        }
    });
    if !app.settings.kept.is_empty() {
        ui.label(format!(
            "{} faces kept as edited (unwrap, stitch, straighten); the method solves the rest. \
             Select them and press U to unwrap them again.",
            app.settings.kept.len()
        ));
    }
    let mut packed = app.settings.pack.is_some();
    if ui
        .checkbox(&mut packed, "Pack into the unit square")
        .changed()
    {
        app.send(Command::SetPacking(packed));
    }
}

/// Iterations, SLIM's energy or ARAP's rigidity, and while it runs, where it is and Stop.
fn iterative_options(ui: &mut egui::Ui, app: &mut UvlabApp) {
    let method = app.settings.method;
    let mut options = app.settings.iterative;
    let mut iterations = options.iterations_for(method);
    let mut changed = ui
        .horizontal(|ui| {
            ui.label("Iterations");
            ui.add(egui::DragValue::new(&mut iterations).range(1..=MAX_ITERATIONS))
                .changed()
        })
        .inner;
    if changed {
        options.iterations = Some(iterations);
    }
    match method {
        Method::Slim => {
            egui::ComboBox::from_label("Energy")
                .selected_text(options.energy.label())
                .show_ui(ui, |ui| {
                    for &energy in SlimEnergy::ALL {
                        changed |= ui
                            .selectable_value(&mut options.energy, energy, energy.label())
                            .changed();
                    }
                });
        }
        Method::Arap => {
            let slider = egui::Slider::new(&mut options.rigidity, 0.0..=1.0).text("Rigidity");
            changed |= ui
                .add(slider)
                .on_hover_text("0: as similar as possible (conformal); 1: as rigid as possible")
                .changed();
        }
        _ => {}
    }
    if changed {
        app.send(Command::SetIterative(options));
    }
    if let Some(progress) = app.iterating {
        ui.horizontal_wrapped(|ui| {
            ui.label(progress.describe());
            command_button(ui, app, Command::StopIterating);
        });
    } else if let Some(last) = app.history.entries.last() {
        ui.weak(format!(
            "{} iterates kept, energy {:.4}",
            app.history.entries.len(),
            last.energy
        ))
        .on_hover_text(format!(
            "The last run's iterates: {} kept of {} (within 256 MiB)",
            app.history.entries.len(),
            app.history.seen
        ));
    }
    super::scrub_panel::scrub_section(ui, app);
}

fn display_section(ui: &mut egui::Ui, app: &mut UvlabApp) {
    ui.heading("Display");
    ui.horizontal_wrapped(|ui| {
        for shading in Shading::ALL {
            if ui
                .selectable_label(app.look.shading == shading, shading.label())
                .clicked()
            {
                app.send(Command::SetShading(shading));
            }
        }
    });
    if !app.look.shading.uses_face_colors() && app.look.shading != Shading::Plain {
        let mut scale = app.look.pattern_scale;
        let slider = egui::Slider::new(&mut scale, 1.0..=128.0)
            .logarithmic(true)
            .text("Pattern scale");
        if ui.add(slider).changed() {
            app.send(Command::SetPatternScale(scale));
        }
        ui.horizontal(|ui| {
            ui.label("Colours");
            let mut colors = app.look.pattern_colors;
            let [a, b] = &mut colors;
            let changed =
                ui.color_edit_button_srgb(a).changed() | ui.color_edit_button_srgb(b).changed();
            if changed {
                app.send(Command::SetPatternColors(colors));
            }
        });
    }
    egui::ComboBox::from_label("Measure")
        .selected_text(app.look.measure.name())
        .show_ui(ui, |ui| {
            for measure in Measure::ALL {
                if ui
                    .selectable_label(app.look.measure == measure, measure.name())
                    .clicked()
                {
                    app.send(Command::SetMeasure(measure));
                }
            }
        });
    range_controls(ui, app);
    let mut overlays = app.look.overlays;
    let changed = ui
        .horizontal_wrapped(|ui| {
            let o = &mut overlays;
            ui.checkbox(&mut o.wireframe, "Wireframe").changed()
                | ui.checkbox(&mut o.seams, "Seams").changed()
                | ui.checkbox(&mut o.boundaries, "Boundaries").changed()
                | ui.checkbox(&mut o.flipped, "Flipped").changed()
                | ui.checkbox(&mut o.overlaps, "Overlaps").changed()
        })
        .inner;
    if changed {
        app.send(Command::SetOverlays(overlays));
    }
    if let Some(legend) = app.legend {
        legend_bar(ui, app, &legend);
    }
}

/// The fixed colour range: a checkbox, then its two ends.
fn range_controls(ui: &mut egui::Ui, app: &mut UvlabApp) {
    let mut fixed = app.look.fixed_range.is_some();
    if ui
        .checkbox(&mut fixed, "Fixed colour range (shared by all methods)")
        .changed()
    {
        let range = fixed.then(|| app.legend.map(|l| (l.low, l.high)).unwrap_or((1.0, 2.0)));
        app.send(Command::SetFixedRange(range));
    }
    if let Some((mut low, mut high)) = app.look.fixed_range {
        ui.horizontal(|ui| {
            let a = ui.add(egui::DragValue::new(&mut low).speed(0.01).prefix("from "));
            let b = ui.add(egui::DragValue::new(&mut high).speed(0.01).prefix("to "));
            if a.changed() || b.changed() {
                app.send(Command::SetFixedRange(Some((low, high))));
            }
        });
    }
}

/// The heatmap's legend, with the value of the triangle under the pointer.
fn legend_bar(ui: &mut egui::Ui, app: &UvlabApp, scale: &HeatScale) {
    // Painted first, then its height taken: the lines wrap to the panel's width.
    let width = ui.available_width().min(340.0);
    let rect = egui::Rect::from_min_size(ui.cursor().min, egui::vec2(width, 1000.0));
    let pointer = app
        .hovered_value(scale.measure)
        .map_or(legend::Pointer::Away, legend::Pointer::Over);
    let text = ui.visuals().text_color();
    let height = legend::paint(ui.painter(), rect, scale, pointer, text);
    ui.allocate_space(egui::vec2(width, height));
}

fn statistics(ui: &mut egui::Ui, app: &UvlabApp) {
    if let Some(error) = &app.solve_error {
        ui.colored_label(ui.visuals().error_fg_color, error);
    }
    let Some(outcome) = &app.outcome else {
        ui.label("Unwrapping…");
        return;
    };
    let report = &outcome.report;
    egui::Grid::new("summary").num_columns(2).show(ui, |ui| {
        let mut row = |label: &str, value: String| {
            ui.label(label);
            ui.label(value);
            ui.end_row();
        };
        row("Chart count", outcome.layout.chart_count.to_string());
        row("Flipped triangles", report.flipped_triangles.to_string());
        row(
            "Overlapping pairs",
            outcome.overlapping_pairs.len().to_string(),
        );
        let unpacked = if app.settings.pack.is_some() && !app.settings.moves.is_empty() {
            "placed by hand"
        } else {
            "not packed"
        };
        row(
            "Utilization",
            outcome
                .packing
                .map_or(unpacked.into(), |p| format!("{:.3}", p.utilization)),
        );
        row("Seam length", format!("{:.3}", outcome.seam_length));
        if app.show_timings {
            row("Solve", format!("{:.1} ms", outcome.timings.solve));
            row("Whole unwrap", format!("{:.1} ms", outcome.timings.total));
            if let Some(latency) = app.last_latency_ms {
                row("Change to result", format!("{latency:.0} ms"));
            }
        }
    });
    ui.add_space(4.0);
    egui::Grid::new("measures")
        .num_columns(5)
        .striped(true)
        .show(ui, |ui| {
            for heading in ["Measure", "Mean", "Median", "95th pct", "Max"] {
                ui.strong(heading);
            }
            ui.end_row();
            for (measure, s) in &report.measures {
                ui.label(measure.name());
                for value in [s.mean, s.median, s.p95, s.max] {
                    ui.label(format_value(value));
                }
                ui.end_row();
            }
        });
    for warning in &app.document.warnings {
        ui.colored_label(ui.visuals().warn_fg_color, warning);
    }
    for finding in app.document.report.findings().iter().take(6) {
        ui.colored_label(ui.visuals().warn_fg_color, finding);
    }
    for note in outcome.notes.iter().take(6) {
        ui.small(note);
    }
}
