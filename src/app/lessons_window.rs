//! The Lessons menu's window: a lesson's text, its figures to open one by one (each replaces
//! the document with the figure's mesh, method and measure), and for the cuts lesson a slider
//! over the number of cuts with the plot of distortion against seam length.

use egui_plot::{Line, Plot, PlotPoints, Points};

use super::{Command, UvlabApp};
use crate::distortion::Measure;
use crate::lessons::{self, Lesson, Make};
use crate::mesh::SurfaceWithAttributes;
use crate::render::Shading;

/// The open lesson and the figure shown.
pub struct LessonState {
    pub lesson: Lesson,
    pub figure: usize,
    /// For the cuts lesson: (seam length, mean symmetric Dirichlet) of every figure.
    pub curve: Vec<[f64; 2]>,
    /// The map projection whose layout is shown, until a method's layout replaces it.
    pub projection_shown: Option<&'static str>,
}

impl UvlabApp {
    /// Opens lesson `name` on its first figure.
    pub(super) fn open_lesson(&mut self, name: &str) {
        let Some(lesson) = lessons::lesson(name) else {
            self.status = format!("There is no lesson \"{name}\".");
            return;
        };
        // The cuts lesson's curve: every figure solved once (small meshes, well under 1 s).
        let curve = if lesson.name == "cuts" {
            lesson
                .figures
                .iter()
                .filter_map(|f| f.compute().ok())
                .map(|o| {
                    let mean = o.report.measure(Measure::SymmetricDirichlet).mean;
                    [o.seam_length, mean]
                })
                .collect()
        } else {
            Vec::new()
        };
        self.lesson = Some(LessonState {
            lesson,
            figure: 0,
            curve,
            projection_shown: None,
        });
        self.show_figure(0);
    }

    /// Replaces the document with figure `index` of the open lesson, its method (or its
    /// projection's layout) and its measure on the heatmap.
    pub(super) fn show_figure(&mut self, index: usize) {
        let Some(state) = &mut self.lesson else {
            return;
        };
        let Some(figure) = state.lesson.figures.get(index).cloned() else {
            return;
        };
        state.figure = index;
        state.projection_shown = None;
        let name = format!("{}: {}", state.lesson.title, figure.caption);
        let surface = SurfaceWithAttributes {
            mesh: (*figure.mesh).clone(),
            corner_uvs: None,
            corner_normals: None,
            warnings: Vec::new(),
        };
        self.replace_document(super::Document::new(name, None, surface));
        self.look.shading = Shading::Heatmap;
        self.look.measure = figure.measure;
        match &figure.make {
            Make::Method(settings) => {
                self.settings = settings.clone();
                self.saved_settings = Some(settings.clone());
            }
            Make::Projection(projection) => {
                // No method computes a projection: its layout is shown as it is, and a method
                // chosen next unwraps the cap anew.
                self.outcome = figure.compute().ok();
                if let Some(state) = &mut self.lesson {
                    state.projection_shown = Some(projection.name());
                }
                self.requested = Some(self.settings.clone());
                self.status = format!("{} projection (pick a method to unwrap)", projection.name());
            }
        }
        self.scene_stale = true;
    }
}

/// The lesson window, while a lesson is open.
pub fn lesson_window(ctx: &egui::Context, app: &mut UvlabApp) {
    let Some(state) = &app.lesson else { return };
    let mut open = true;
    let mut chosen = None;
    let title = format!("Lesson: {}", state.lesson.title);
    egui::Window::new(title)
        .open(&mut open)
        .default_width(380.0)
        // Low in the 3D view, where it hides the least of the figure.
        .pivot(egui::Align2::LEFT_BOTTOM)
        .default_pos(egui::pos2(345.0, ctx.content_rect().bottom() - 40.0))
        .show(ctx, |ui| {
            ui.label(state.lesson.text);
            ui.separator();
            if state.curve.is_empty() {
                for (k, figure) in state.lesson.figures.iter().enumerate() {
                    if ui
                        .selectable_label(state.figure == k, &figure.caption)
                        .clicked()
                    {
                        chosen = Some(k);
                    }
                }
            } else {
                chosen = cuts_controls(ui, state);
            }
        });
    if let Some(k) = chosen.filter(|&k| k != state.figure) {
        app.send(Command::ShowFigure(k));
    }
    if !open {
        app.lesson = None;
    }
}

/// The cuts lesson: how many cuts, and the curve of distortion against seam length with the
/// figure shown marked.
fn cuts_controls(ui: &mut egui::Ui, state: &LessonState) -> Option<usize> {
    let mut cuts = state.figure + 1;
    let slider = egui::Slider::new(&mut cuts, 1..=state.lesson.figures.len()).text("cuts");
    let changed = ui.add(slider).changed();
    ui.label(&state.lesson.figures[state.figure].caption);
    let shown = state.curve.get(state.figure).copied();
    Plot::new("distortion against seams")
        .height(160.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .x_axis_label("seam length")
        .y_axis_label("mean symmetric Dirichlet")
        .show(ui, |plot| {
            plot.line(Line::new("lunes", PlotPoints::from(state.curve.clone())));
            if let Some(point) = shown {
                plot.points(
                    Points::new("shown", vec![point])
                        .radius(5.0)
                        .color(egui::Color32::from_rgb(255, 200, 80)),
                );
            }
        });
    changed.then_some(cuts - 1)
}

/// The Lessons menu: one entry per lesson.
pub fn lessons_menu(ui: &mut egui::Ui, app: &mut UvlabApp) {
    for name in lessons::NAMES {
        let title = lessons::title(name);
        if ui.button(title).clicked() {
            app.send(Command::OpenLesson(name));
        }
    }
}
