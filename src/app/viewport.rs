//! A view drawn offscreen by the renderer and shown as an egui image; the app reads the
//! pointer from the response it returns (navigation and tools live in the app).

use crate::render::marks::{FaceBits, Marks};
use crate::render::{GpuMesh, Renderer, Style, Target, View, Viewport};
use eframe::egui_wgpu::{self, wgpu};

/// GPU resources, created on the first frame from eframe's wgpu state.
pub(super) struct Gpu {
    pub render_state: egui_wgpu::RenderState,
    pub renderer: Renderer,
    pub mesh: GpuMesh,
    /// The coarse stand-in of a large mesh (`render::coarse`), drawn while a view changes.
    pub coarse: Option<GpuMesh>,
    /// Tissot's indicatrices, the UV set and the surface set, when they are shown.
    pub tissot: Option<[GpuMesh; 2]>,
    /// The faces in the histogram brush, one bit each.
    pub brushed: Option<FaceBits>,
    /// Changes when the brush does.
    pub marks_generation: u64,
    /// Changes when Tissot's indicatrices do.
    pub overlay_generation: u64,
    pub surface_view: OffscreenView,
    pub uv_view: OffscreenView,
}

impl Gpu {
    pub fn new(render_state: egui_wgpu::RenderState) -> Self {
        let device = &render_state.device;
        Self {
            renderer: Renderer::new(device),
            mesh: GpuMesh::new(device, &[]),
            coarse: None,
            tissot: None,
            brushed: None,
            marks_generation: 0,
            overlay_generation: 0,
            surface_view: Default::default(),
            uv_view: Default::default(),
            render_state,
        }
    }
}

/// What both views draw from: the device, the pipelines and the mesh's vertices, with the
/// generation that says when they changed; and the marks drawn over the finished views.
#[derive(Clone, Copy)]
pub struct Scene<'a> {
    pub render_state: &'a egui_wgpu::RenderState,
    pub renderer: &'a Renderer,
    pub mesh: &'a GpuMesh,
    /// A coarse stand-in for a large mesh ([`crate::render::coarse`]), drawn while the view
    /// changes.
    pub coarse: Option<&'a GpuMesh>,
    pub generation: u64,
    /// Tissot's indicatrices drawn over the views: the UV set, then the surface set.
    pub tissot: Option<&'a [GpuMesh; 2]>,
    /// The faces in the histogram brush, when one is on.
    pub brushed: Option<&'a FaceBits>,
    /// The hovered face, lit in both views.
    pub highlight: Option<u32>,
    /// Changes when the brush does.
    pub marks_generation: u64,
    /// Changes when Tissot's indicatrices do.
    pub overlay_generation: u64,
}

impl<'a> Scene<'a> {
    /// The overlay `view` shows: the UV set of Tissot's indicatrices, or the surface set.
    fn overlay_for(&self, view: &View) -> Option<&'a GpuMesh> {
        let [uv, surface] = self.tissot?;
        Some(if matches!(view, View::Surface(_)) {
            surface
        } else {
            uv
        })
    }
}

/// Faces of the full mesh drawn per frame while a coarse view is refined: 60–80 ms on a
/// software rasterizer (`cargo bench --bench editor`).
pub const REFINE_FACES_PER_FRAME: u32 = 150_000;

/// What a view's base texture shows: view, style, scene generation, size.
type Shown = (View, Style, u64, [u32; 2]);

/// What the shown texture adds to the overlaid one: its version, the lit face and the marks'
/// generation.
type Marked = (u64, Option<u32>, u64);

/// What the overlaid texture adds to the base: the base's version and the overlay's
/// generation.
type Overlaid = (u64, u64);

/// One view's textures, redrawn only when what they show changed (`render::marks`): the base
/// (the mesh, drawn when the view, the style or the mesh change), the base with Tissot's
/// indicatrices over it (made again when they change), and the texture shown, which adds the
/// brush and the hovered face (made again when only those change).
///
/// A large mesh is drawn coarse at first, each time the view changes, and the full mesh is
/// then drawn into a second base a part per frame while the view stays as it is; when it is
/// whole, the two bases swap. So no frame draws more than a part of a large mesh, and a
/// camera that moves sees the coarse mesh at once.
#[derive(Default)]
pub struct OffscreenView {
    base: Option<Target>,
    /// The base with the overlay: used when there is one.
    over: Option<Target>,
    shown: Option<Target>,
    texture: Option<egui::TextureId>,
    drawn: Option<Shown>,
    /// Counts the bases made (drawn, or refined whole).
    base_version: u64,
    overlaid: Option<Overlaid>,
    /// Counts the overlaid textures made.
    over_version: u64,
    marked: Option<Marked>,
    /// The full mesh being drawn, and the faces drawn so far.
    refining: Option<(Target, u32)>,
    /// The base shown before the last refinement, to draw the next one in.
    spare: Option<Target>,
}

/// What the user did in a view this frame.
pub struct ViewInput {
    pub response: egui::Response,
    /// Pointer position in pixels of the view's texture, when hovered.
    pub hover_pixel: Option<egui::Vec2>,
    pub size_pixels: [u32; 2],
}

impl OffscreenView {
    /// Allocates the rest of `ui`, redraws the textures if needed and shows them.
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        scene: &Scene<'_>,
        view: View,
        style: &Style,
        label: &str,
    ) -> ViewInput {
        let (rect, response) =
            ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
        // Named for screen readers and tests, but no tooltip: one that pops up on every pause
        // covers the view (the status bar says what the buttons do).
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, label));
        let pixels_per_point = ui.ctx().pixels_per_point();
        let size = [
            (rect.width() * pixels_per_point).round().max(1.0) as u32,
            (rect.height() * pixels_per_point).round().max(1.0) as u32,
        ];
        self.ensure_targets(scene.render_state, size);
        let state = (view, *style, scene.generation, size);
        if self.drawn.as_ref() != Some(&state) {
            self.draw_changed(scene, view, style);
            self.drawn = Some(state);
        } else if self.refining.is_some() {
            self.refine(scene, view, style);
        }
        let overlaid = (self.base_version, scene.overlay_generation);
        if self.overlaid != Some(overlaid) {
            self.draw_overlay(scene, &view);
            self.overlaid = Some(overlaid);
            self.over_version += 1;
        }
        let marked = (self.over_version, scene.highlight, scene.marks_generation);
        if self.marked != Some(marked) {
            self.draw_marks(scene, &view);
            self.marked = Some(marked);
        }
        if self.refining.is_some() {
            ui.ctx().request_repaint();
        }
        if let Some(id) = self.texture {
            ui.painter().image(
                id,
                rect,
                egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                egui::Color32::WHITE,
            );
        }
        let hover_pixel = response.hover_pos().map(|p| to_texel(p, rect, size));
        ViewInput {
            response,
            hover_pixel,
            size_pixels: size,
        }
    }

    /// Draws the base of a view that changed: whole, or coarse with the full mesh to follow.
    fn draw_changed(&mut self, scene: &Scene<'_>, view: View, style: &Style) {
        let device = &scene.render_state.device;
        let base = self.base.as_ref().expect("made by ensure_targets");
        let mesh = scene.coarse.unwrap_or(scene.mesh);
        let mut encoder = device.create_command_encoder(&Default::default());
        let whole = Viewport::whole(base);
        scene
            .renderer
            .draw(device, &mut encoder, base, whole, true, mesh, &view, style);
        scene.render_state.queue.submit([encoder.finish()]);
        self.base_version += 1;
        self.refining = scene.coarse.is_some().then(|| {
            // A texture of the last refinement is reused when it has the right size.
            let spare = self.refining.take().map(|(t, _)| t).or(self.spare.take());
            let spare = spare.filter(|t| [t.width, t.height] == [base.width, base.height]);
            (
                spare.unwrap_or_else(|| Target::new(device, base.width, base.height)),
                0,
            )
        });
    }

    /// Draws the next part of the full mesh into the refining base, and makes it the base
    /// when it is whole.
    fn refine(&mut self, scene: &Scene<'_>, view: View, style: &Style) {
        let Some((target, drawn)) = self.refining.take() else {
            return;
        };
        let device = &scene.render_state.device;
        let end = (drawn + REFINE_FACES_PER_FRAME).min(scene.mesh.face_count());
        let mut encoder = device.create_command_encoder(&Default::default());
        scene.renderer.draw_part(
            device,
            &mut encoder,
            &target,
            scene.mesh,
            drawn..end,
            drawn > 0,
            &view,
            style,
        );
        scene.render_state.queue.submit([encoder.finish()]);
        if end < scene.mesh.face_count() {
            self.refining = Some((target, end));
            return;
        }
        // Whole: it becomes the base, and the coarse one the spare.
        self.spare = self.base.replace(target);
        self.base_version += 1;
    }

    /// Makes the overlaid texture, when the scene has an overlay for `view`.
    fn draw_overlay(&mut self, scene: &Scene<'_>, view: &View) {
        let (Some(base), Some(over), Some(overlay)) =
            (&self.base, &self.over, scene.overlay_for(view))
        else {
            return;
        };
        let device = &scene.render_state.device;
        let mut encoder = device.create_command_encoder(&Default::default());
        scene
            .renderer
            .overlay_onto(device, &mut encoder, base, over, overlay, view);
        scene.render_state.queue.submit([encoder.finish()]);
    }

    /// Makes the shown texture: the overlaid one (or the base) with the marks over it.
    fn draw_marks(&mut self, scene: &Scene<'_>, view: &View) {
        let source = if scene.overlay_for(view).is_some() {
            &self.over
        } else {
            &self.base
        };
        let (Some(source), Some(shown)) = (source, &self.shown) else {
            return;
        };
        let device = &scene.render_state.device;
        let mut encoder = device.create_command_encoder(&Default::default());
        let marks = Marks {
            brushed: scene.brushed,
            highlight: scene.highlight,
        };
        scene
            .renderer
            .composite(device, &mut encoder, source, shown, &marks);
        scene.render_state.queue.submit([encoder.finish()]);
    }

    /// The base and the shown texture (registered with egui) of `size` pixels, made anew when
    /// the size changes.
    fn ensure_targets(&mut self, render_state: &egui_wgpu::RenderState, size: [u32; 2]) {
        let device = &render_state.device;
        if self
            .shown
            .as_ref()
            .is_some_and(|t| [t.width, t.height] == size)
        {
            return;
        }
        let shown = Target::new(device, size[0], size[1]);
        let mut egui_renderer = render_state.renderer.write();
        match self.texture {
            Some(id) => egui_renderer.update_egui_texture_from_wgpu_texture(
                device,
                &shown.view,
                wgpu::FilterMode::Nearest,
                id,
            ),
            None => {
                self.texture = Some(egui_renderer.register_native_texture(
                    device,
                    &shown.view,
                    wgpu::FilterMode::Nearest,
                ))
            }
        }
        self.shown = Some(shown);
        self.base = Some(Target::new(device, size[0], size[1]));
        self.over = Some(Target::new(device, size[0], size[1]));
        self.drawn = None;
        self.overlaid = None;
        self.marked = None;
    }
}

/// The texel of a view's texture under `point`, for a texture of `size` pixels shown in `rect`
/// (the image is stretched over the rect, which need not be a whole number of pixels).
pub fn to_texel(point: egui::Pos2, rect: egui::Rect, size: [u32; 2]) -> egui::Vec2 {
    let t = (point - rect.min) / rect.size().max(egui::vec2(1.0, 1.0));
    egui::vec2(t.x * size[0] as f32, t.y * size[1] as f32)
}

/// The point of `rect` that shows `texel` (the inverse of [`to_texel`]).
pub fn from_texel(texel: egui::Vec2, rect: egui::Rect, size: [u32; 2]) -> egui::Pos2 {
    let t = egui::vec2(
        texel.x / size[0].max(1) as f32,
        texel.y / size[1].max(1) as f32,
    );
    rect.min + t * rect.size()
}
