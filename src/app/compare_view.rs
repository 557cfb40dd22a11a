//! The compare view: a layout kept as A, shown in a row above the views of the current one
//! (B), as its 3D view, its UV panel and the difference `ln(B / A)` of the current measure on
//! the surface. Both rows share one colour range ([`Compared`]); the side panel's table holds
//! both summaries. A stays as it was kept while the user changes the method, its options,
//! the seams or the pins: every new layout is compared with it as it arrives.

use super::viewport::{OffscreenView, Scene, ViewInput};
use super::{Look, UvlabApp};
use crate::mesh::{Topology, TriMesh};
use crate::render::comparison::Compared;
use crate::render::heat_scale::{HeatRange, HeatScale};
use crate::render::scene::{self, FaceMarks};
use crate::render::{GpuMesh, Overlays, Shading, Style, UvCamera, View};
use crate::unwrap::pipeline::Outcome;
use eframe::egui_wgpu::wgpu;
use std::sync::Arc;

/// A's row takes this share of the views' height.
const ROW_SHARE: f32 = 0.45;

/// The layout kept as A and what the views need to show it beside B.
pub struct Comparison {
    /// The layout kept as A, and the mesh it is a layout of.
    pub a: Outcome,
    mesh: Arc<TriMesh>,
    /// A's and B's labels (B's is the current method's, renewed with every layout).
    pub names: [String; 2],
    /// The last comparison of A with B, on the measure of the look.
    pub compared: Option<Compared>,
    /// Where A's 3D view, A's UV panel and the difference view were drawn last (points).
    pub rects: Option<[egui::Rect; 3]>,
    /// A's vertices and the difference's, on the GPU.
    meshes: Option<[GpuMesh; 2]>,
    views: [OffscreenView; 3],
    /// Counts the uploads of `meshes`, so the views redraw when they change.
    generation: u64,
}

impl Comparison {
    fn new(a: Outcome, mesh: Arc<TriMesh>, name: String) -> Self {
        Self {
            a,
            mesh,
            names: [name, String::new()],
            compared: None,
            rects: None,
            meshes: None,
            views: Default::default(),
            generation: 0,
        }
    }

    /// Whether A is a layout of `mesh`.
    fn is_of(&self, mesh: &TriMesh) -> bool {
        std::ptr::eq(&*self.mesh, mesh) || *self.mesh == *mesh
    }

    /// Compares A with `b` on the look's measure and puts A's and the difference's vertices on
    /// the GPU. Returns B's heatmap colours and scale on the shared range, when the look is a
    /// heatmap (other shadings colour B as they always do).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn refresh(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        (mesh, topology): (&TriMesh, &Topology),
        b: &Outcome,
        b_name: &str,
        look: &Look,
        range: HeatRange,
    ) -> Option<(Vec<[f32; 3]>, HeatScale)> {
        let a = &self.a;
        if a.maps.len() != b.maps.len() || !self.is_of(mesh) {
            return None;
        }
        let compared = Compared::new([&a.maps, &b.maps], look.measure, range);
        let heatmap = look.shading == Shading::Heatmap;
        let a_colors = if heatmap {
            compared.colors[0].clone()
        } else {
            scene::face_colors(&a.maps, &a.layout, look.shading, look.measure, range).0
        };
        let marks = FaceMarks::new(mesh.face_count(), &a.maps, &a.overlapping_pairs);
        let vertices = [&a_colors, &compared.difference_colors]
            .map(|colors| scene::build_vertices(mesh, topology, &a.layout, colors, &marks));
        match &mut self.meshes {
            Some(meshes) => {
                for (gpu_mesh, vertices) in meshes.iter_mut().zip(&vertices) {
                    gpu_mesh.update(device, queue, vertices);
                }
            }
            None => self.meshes = Some(vertices.map(|v| GpuMesh::new(device, &v))),
        }
        self.generation += 1;
        self.names[1] = b_name.to_string();
        let b_heatmap = heatmap.then(|| (compared.colors[1].clone(), compared.scales[1]));
        self.compared = Some(compared);
        b_heatmap
    }
}

impl UvlabApp {
    /// Keeps the layout shown as A (replacing an earlier A).
    pub(super) fn keep_as_a(&mut self) {
        let Some(outcome) = &self.outcome else {
            self.status = "Nothing to compare yet: the unwrap has not finished.".into();
            return;
        };
        let name = self.layout_name();
        let mesh = self.document.mesh.clone();
        self.comparison = Some(Comparison::new(outcome.clone(), mesh, name));
        self.status = "Kept as A: change the method, options, seams or pins to compare.".into();
    }

    /// What made the layout shown: a lesson's map projection, or the method.
    pub(super) fn layout_name(&self) -> String {
        match self.lesson.as_ref().and_then(|l| l.projection_shown) {
            Some(projection) => format!("{projection} projection"),
            None => self.settings.method.label().to_string(),
        }
    }

    /// Ends the comparison when the mesh it was made on is no longer the document's.
    pub(super) fn drop_comparison_of_other_mesh(&mut self) {
        if self
            .comparison
            .as_ref()
            .is_some_and(|c| !c.is_of(&self.document.mesh))
        {
            self.comparison = None;
        }
    }

    /// A's row (3D, UV, difference) above the views, when comparing; returns what the pointer
    /// did in its two 3D views (they orbit the one camera both rows share).
    pub(super) fn show_compared_row(&mut self, ui: &mut egui::Ui) -> Vec<ViewInput> {
        let style = self.style();
        let (Some(comparison), Some(gpu)) = (&mut self.comparison, &self.gpu) else {
            return Vec::new();
        };
        let Some([a_mesh, difference_mesh]) = &comparison.meshes else {
            return Vec::new();
        };
        let scene_of = |mesh| Scene {
            render_state: &gpu.render_state,
            renderer: &gpu.renderer,
            mesh,
            coarse: None,
            tissot: None,
            generation: comparison.generation,
            brushed: None,
            highlight: None,
            marks_generation: 0,
            overlay_generation: 0,
        };
        // The difference alone: no seam or boundary lines, whose colours would read as values.
        let plain = Style {
            shading: Shading::Heatmap,
            overlays: Overlays::NONE,
            ..style
        };
        let (lo, hi) = comparison.a.layout.uv_bounds();
        let surface = View::Surface(self.camera);
        let caption = comparison
            .compared
            .as_ref()
            .map(|c| c.difference_caption(self.look.measure))
            .unwrap_or_default();
        let labels = [
            format!("A: {} (kept)", comparison.names[0]),
            format!("A: {} (kept), UV", comparison.names[0]),
            caption,
        ];
        let height = (ui.available_height() * ROW_SHARE).max(40.0);
        let [a_surface, a_uv, difference] = &mut comparison.views;
        let inputs = egui::Panel::top("compared row")
            .exact_size(height)
            .resizable(false)
            .frame(egui::Frame::NONE.fill(ui.visuals().panel_fill))
            .show(ui, |ui| {
                ui.columns(3, |columns| {
                    let a_scene = scene_of(a_mesh);
                    let first =
                        a_surface.show(&mut columns[0], &a_scene, surface, &style, "A, 3D view");
                    let size = columns[1].available_size();
                    let uv = View::Uv(UvCamera::framing(lo, hi, size.x / size.y.max(1.0)));
                    let second = a_uv.show(&mut columns[1], &a_scene, uv, &style, "A, UV layout");
                    let d_scene = scene_of(difference_mesh);
                    let third =
                        difference.show(&mut columns[2], &d_scene, surface, &plain, "Difference");
                    [first, second, third]
                })
            })
            .inner;
        comparison.rects = Some([0, 1, 2].map(|k| inputs[k].response.rect));
        for (input, label) in inputs.iter().zip(&labels) {
            view_label(ui, input.response.rect, label);
        }
        let [first, _, third] = inputs;
        vec![first, third]
    }

    /// B's label over its 3D view, when comparing.
    pub(super) fn label_current(&self, ui: &egui::Ui, surface: &ViewInput) {
        if let Some(comparison) = &self.comparison {
            view_label(
                ui,
                surface.response.rect,
                &format!("B: {} (current)", comparison.names[1]),
            );
        }
    }
}

/// A caption in the top left corner of a view, on a dark band so it reads on any colour.
fn view_label(ui: &egui::Ui, rect: egui::Rect, text: &str) {
    let painter = ui.painter_at(rect);
    let font = egui::FontId::proportional(13.0);
    let galley = painter.layout_no_wrap(text.to_string(), font, egui::Color32::from_gray(235));
    let at = rect.min + egui::vec2(6.0, 4.0);
    let band = egui::Rect::from_min_size(at, galley.size()).expand(3.0);
    painter.rect_filled(band, 3.0, egui::Color32::from_black_alpha(150));
    painter.galley(at, galley, egui::Color32::from_gray(235));
}
