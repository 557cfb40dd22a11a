//! The panels around the views: menus, the method panel with its statistics and colour legend,
//! the status bar, and the dialogs (errors, unsaved work, shortcuts).

use super::tools::Tool;
use super::{Command, Confirm, UvlabApp};
use crate::distortion::Measure;
use crate::param::{BoundaryShape, BoundarySpacing};
use crate::render::Shading;
use crate::render::scene::HeatScale;
use crate::unwrap::Method;
use crate::unwrap::SeamChoice;

/// A menu entry that sends `command`, with its shortcut shown.
fn command_button(ui: &mut egui::Ui, app: &mut UvlabApp, command: Command) {
    let mut button = egui::Button::new(command.label());
    if let Some(shortcut) = command.shortcut() {
        button = button.shortcut_text(ui.ctx().format_shortcut(&shortcut));
    }
    if ui.add(button).clicked() {
        app.send(command);
    }
}

pub fn menu_bar(ui: &mut egui::Ui, app: &mut UvlabApp) {
    egui::MenuBar::new().ui(ui, |ui| {
        ui.menu_button("File", |ui| {
            command_button(ui, app, Command::Open);
            ui.menu_button("Open recent", |ui| {
                if app.recent.is_empty() {
                    ui.label("No recent files");
                }
                for path in app.recent.clone() {
                    command_button(ui, app, Command::OpenPath(path));
                }
            });
            command_button(ui, app, Command::Save);
            command_button(ui, app, Command::SaveAs);
            command_button(ui, app, Command::ExportLayoutPng);
            ui.separator();
            command_button(ui, app, Command::OpenSession);
            command_button(ui, app, Command::SaveSession);
            ui.separator();
            command_button(ui, app, Command::Quit);
        });
        ui.menu_button("Edit", |ui| {
            command_button(ui, app, Command::Undo);
            command_button(ui, app, Command::Redo);
        });
        ui.menu_button("View", |ui| {
            command_button(ui, app, Command::FrameAll);
            command_button(ui, app, Command::ToggleWireframe);
            command_button(ui, app, Command::ResetSplit);
            ui.separator();
            for shading in Shading::ALL {
                command_button(ui, app, Command::SetShading(shading));
            }
        });
        ui.menu_button("Help", |ui| {
            if ui.button("Keyboard shortcuts").clicked() {
                app.show_help = true;
            }
        });
    });
}

pub fn status_bar(ui: &mut egui::Ui, app: &mut UvlabApp) {
    ui.horizontal(|ui| {
        if app.is_solving() {
            ui.add(egui::Spinner::new());
            ui.label("Solving…");
        }
        ui.label(&app.status);
        ui.weak(app.tool.hint());
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            let dirty = if app.is_dirty() { " (unsaved)" } else { "" };
            ui.label(format!(
                "{}{dirty}: {} vertices, {} faces",
                app.document.name,
                app.document.mesh.vertex_count(),
                app.document.mesh.face_count()
            ));
        });
    });
}

pub fn method_panel(ui: &mut egui::Ui, app: &mut UvlabApp) {
    ui.heading("Tools");
    ui.horizontal(|ui| {
        for tool in [Tool::Navigate, Tool::Seams, Tool::Pins] {
            let command = Command::SetTool(tool);
            let hint = command
                .shortcut()
                .map(|s| format!(" ({})", ui.ctx().format_shortcut(&s)))
                .unwrap_or_default();
            let tip = tool.hint();
            if ui
                .selectable_label(app.tool == tool, tool.label())
                .on_hover_text(format!("{tip}{hint}"))
                .clicked()
            {
                app.send(command);
            }
        }
    });
    ui.horizontal_wrapped(|ui| {
        if ui
            .button("Cut to disks")
            .on_hover_text("Only the cuts needed to flatten")
            .clicked()
        {
            app.send(Command::CutToDisk);
        }
        if ui
            .button("Segment")
            .on_hover_text("Automatic charts")
            .clicked()
        {
            app.send(Command::SegmentCharts);
        }
        if ui.button("Clear seams").clicked() {
            app.send(Command::ClearSeams);
        }
    });
    ui.horizontal(|ui| {
        ui.add(
            egui::Slider::new(&mut app.sharp_angle, 10.0..=120.0)
                .suffix("°")
                .text("Angle"),
        );
        if ui
            .button("Sharp edges")
            .on_hover_text("Seams on every edge sharper than the angle")
            .clicked()
        {
            app.send(Command::SeamsFromSharp(app.sharp_angle));
        }
    });
    ui.horizontal(|ui| {
        ui.label(format!("{} pins", app.settings.pins.len()));
        if ui.button("Clear pins").clicked() {
            app.send(Command::ClearPins);
        }
    });
    ui.separator();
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
            ui.selectable_value(&mut app.settings.boundary, BoundaryShape::Circle, "Circle");
            ui.selectable_value(&mut app.settings.boundary, BoundaryShape::Square, "Square");
        });
        ui.horizontal(|ui| {
            ui.label("Spacing");
            ui.selectable_value(
                &mut app.settings.spacing,
                BoundarySpacing::ArcLength,
                "Arc length",
            );
            ui.selectable_value(
                &mut app.settings.spacing,
                BoundarySpacing::Uniform,
                "Uniform",
            );
        });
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
    let mut packed = app.settings.pack.is_some();
    if ui
        .checkbox(&mut packed, "Pack into the unit square")
        .changed()
    {
        app.settings.pack = packed.then(Default::default);
    }

    ui.separator();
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
        ui.add(
            egui::Slider::new(&mut app.look.pattern_scale, 1.0..=128.0)
                .logarithmic(true)
                .text("Pattern scale"),
        );
        ui.horizontal(|ui| {
            ui.label("Colours");
            let [a, b] = &mut app.look.pattern_colors;
            ui.color_edit_button_srgb(a);
            ui.color_edit_button_srgb(b);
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
    let mut fixed = app.look.fixed_range.is_some();
    if ui
        .checkbox(&mut fixed, "Fixed colour range (shared by all methods)")
        .changed()
    {
        app.look.fixed_range = if fixed {
            app.legend.map(|l| (l.low, l.high)).or(Some((1.0, 2.0)))
        } else {
            None
        };
        app.scene_stale = true;
    }
    if let Some((low, high)) = &mut app.look.fixed_range {
        ui.horizontal(|ui| {
            let a = ui.add(egui::DragValue::new(low).speed(0.01).prefix("from "));
            let b = ui.add(egui::DragValue::new(high).speed(0.01).prefix("to "));
            if a.changed() || b.changed() {
                app.scene_stale = true;
            }
        });
    }
    ui.horizontal_wrapped(|ui| {
        let o = &mut app.look.overlays;
        ui.checkbox(&mut o.wireframe, "Wireframe");
        ui.checkbox(&mut o.seams, "Seams");
        ui.checkbox(&mut o.boundaries, "Boundaries");
        ui.checkbox(&mut o.flipped, "Flipped");
        ui.checkbox(&mut o.overlaps, "Overlaps");
    });
    if let Some(legend) = app.legend {
        legend_bar(ui, &legend);
    }

    ui.separator();
    ui.heading("Statistics");
    statistics(ui, app);
}

/// The heatmap's colour bar with five ticks.
fn legend_bar(ui: &mut egui::Ui, scale: &HeatScale) {
    ui.label(format!(
        "{}{}",
        scale.measure.name(),
        if scale.diverging_log {
            " (log scale)"
        } else {
            ""
        }
    ));
    let width = ui.available_width().min(260.0);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(width, 16.0), egui::Sense::hover());
    let steps = 64;
    for i in 0..steps {
        let t = (i as f32 + 0.5) / steps as f32;
        let [r, g, b] = scale.color_at(t);
        let color = egui::Rgba::from_rgb(r, g, b);
        let x0 = rect.left() + rect.width() * i as f32 / steps as f32;
        let x1 = rect.left() + rect.width() * (i + 1) as f32 / steps as f32;
        ui.painter().rect_filled(
            egui::Rect::from_min_max(
                egui::pos2(x0, rect.top()),
                egui::pos2(x1 + 0.5, rect.bottom()),
            ),
            0.0,
            egui::Color32::from(color),
        );
    }
    ui.horizontal(|ui| {
        ui.spacing_mut().item_spacing.x = 0.0;
        let tick_width = width / 5.0;
        for k in 0..5 {
            let value = scale.value_at(k as f64 / 4.0);
            ui.add_sized(
                [tick_width, 14.0],
                egui::Label::new(egui::RichText::new(format!("{value:.3}")).small()),
            );
        }
    });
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
        row(
            "Utilization",
            outcome
                .packing
                .map_or("not packed".into(), |p| format!("{:.3}", p.utilization)),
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
        .num_columns(3)
        .striped(true)
        .show(ui, |ui| {
            ui.strong("Measure");
            ui.strong("Mean");
            ui.strong("Max");
            ui.end_row();
            for (measure, summary) in &report.measures {
                ui.label(measure.name());
                ui.label(format!("{:.4}", summary.mean));
                ui.label(format!("{:.4}", summary.max));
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

pub fn dialogs(ctx: &egui::Context, app: &mut UvlabApp) {
    if let Some(error) = app.error.clone() {
        let mut open = true;
        egui::Window::new("Error")
            .collapsible(false)
            .open(&mut open)
            .show(ctx, |ui| {
                ui.label(error);
                if ui.button("OK").clicked() {
                    app.error = None;
                }
            });
        if !open {
            app.error = None;
        }
    }
    if let Some(Confirm { then }) = &app.confirm {
        let then = then.clone();
        let modal = egui::Modal::new(egui::Id::unique("unsaved")).show(ctx, |ui| {
            ui.heading("Unsaved changes");
            ui.label("The layout has changed since it was last saved.");
            ui.horizontal(|ui| {
                if ui.button("Discard and continue").clicked() {
                    app.confirm = None;
                    app.saved_settings = Some(app.settings.clone());
                    app.send(then.clone());
                }
                if ui.button("Cancel").clicked() {
                    app.confirm = None;
                }
            });
        });
        if modal.should_close() {
            app.confirm = None;
        }
    }
    if app.confirm_overwrite {
        let name = app
            .document
            .path
            .as_deref()
            .map(|p| crate::io::normalized_path(p).display().to_string())
            .unwrap_or_default();
        egui::Modal::new(egui::Id::unique("overwrite")).show(ctx, |ui| {
            ui.heading("Save over the opened mesh?");
            ui.label(format!(
                "This writes the layout into {name}. The first time, the original is kept \
                 beside it as a .orig copy."
            ));
            ui.horizontal(|ui| {
                if ui.button("Overwrite").clicked() {
                    app.send(Command::SaveOverSource);
                }
                if ui.button("Save as…").clicked() {
                    app.confirm_overwrite = false;
                    app.send(Command::SaveAs);
                }
                if ui.button("Cancel").clicked() {
                    app.confirm_overwrite = false;
                }
            });
        });
    }
    if let Some(path) = app.recovery_offered().map(|p| p.to_path_buf()) {
        let when = std::fs::metadata(&path)
            .and_then(|m| m.modified())
            .ok()
            .and_then(|t| t.elapsed().ok())
            .map(|d| match d.as_secs() / 60 {
                0 => " less than a minute ago".to_string(),
                1 => " a minute ago".to_string(),
                m => format!(" {m} minutes ago"),
            })
            .unwrap_or_default();
        let mesh = app
            .recovery_mesh_name()
            .unwrap_or_else(|| "an unknown mesh".into());
        egui::Modal::new(egui::Id::unique("recovery")).show(ctx, |ui| {
            ui.heading("Restore unsaved work?");
            ui.label(format!(
                "uvlab did not close cleanly. Its work on {mesh} was saved{when} in {}.",
                crate::io::normalized_path(&path).display()
            ));
            ui.horizontal(|ui| {
                if ui.button("Restore").clicked() {
                    app.answer_recovery(true);
                }
                if ui.button("Discard").clicked() {
                    app.answer_recovery(false);
                }
            });
        });
    }
    if app.show_help {
        let mut open = true;
        egui::Window::new("Keyboard shortcuts")
            .open(&mut open)
            .show(ctx, |ui| {
                egui::Grid::new("shortcuts").show(ui, |ui| {
                    for command in Command::with_shortcuts() {
                        if let Some(shortcut) = command.shortcut() {
                            ui.label(command.label());
                            ui.label(ctx.format_shortcut(&shortcut));
                            ui.end_row();
                        }
                    }
                    ui.label("Orbit / pan / zoom (3D)");
                    ui.label("drag / right-drag or shift-drag / scroll");
                    ui.end_row();
                    ui.label("Pan / zoom (UV)");
                    ui.label("drag / scroll");
                    ui.end_row();
                });
            });
        app.show_help = open;
    }
}
