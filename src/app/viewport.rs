//! A view drawn offscreen by the renderer and shown as an egui image; the app reads the
//! pointer from the response it returns (navigation and tools live in the app).

use crate::render::{GpuMesh, Renderer, Style, Target, View, Viewport};
use eframe::egui_wgpu::{self, wgpu};

/// What both views draw from: the device, the pipelines and the mesh's vertices, with the
/// generation that says when they changed.
#[derive(Clone, Copy)]
pub struct Scene<'a> {
    pub render_state: &'a egui_wgpu::RenderState,
    pub renderer: &'a Renderer,
    pub mesh: &'a GpuMesh,
    /// A coarse stand-in for a large mesh ([`crate::render::coarse`]), drawn while the view
    /// changes.
    pub coarse: Option<&'a GpuMesh>,
    /// Tissot's indicatrices drawn over the views: the UV set, then the surface set.
    pub tissot: Option<&'a [GpuMesh; 2]>,
    pub generation: u64,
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

    /// Records drawing the overlay of `view` (if any) over `target`, in a pass of its own.
    fn draw_overlay(&self, encoder: &mut wgpu::CommandEncoder, target: &Target, view: &View) {
        if let Some(overlay) = self.overlay_for(view) {
            let device = &self.render_state.device;
            let whole = Viewport::whole(target);
            self.renderer
                .draw_overlay(device, encoder, target, whole, overlay, view);
        }
    }
}

/// Faces of the full mesh drawn per frame while a coarse view is refined: 60–80 ms on a
/// software rasterizer (`cargo bench --bench editor`).
pub const REFINE_FACES_PER_FRAME: u32 = 150_000;

/// What a view's texture shows: view, style, scene generation, size.
type Shown = (View, Style, u64, [u32; 2]);

/// One view's texture, redrawn only when what it shows changed.
///
/// A large mesh is drawn coarse at first, each time the view changes, and the full mesh is
/// then drawn into a second texture a part per frame while the view stays as it is; when it
/// is whole, the two textures swap. So no frame draws more than a part of a large mesh, and a
/// camera that moves sees the coarse mesh at once.
#[derive(Default)]
pub struct OffscreenView {
    target: Option<Target>,
    texture: Option<egui::TextureId>,
    drawn: Option<Shown>,
    /// The full mesh being drawn, and the faces drawn so far.
    refining: Option<(Target, u32)>,
    /// The texture shown before the last refinement, to draw the next one in.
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
    /// Allocates the rest of `ui`, redraws the texture if needed and shows it.
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        scene: &Scene<'_>,
        view: View,
        style: &Style,
        label: &str,
    ) -> ViewInput {
        let Scene {
            render_state,
            generation: scene_generation,
            ..
        } = *scene;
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
        self.ensure_target(render_state, size);
        let state = (view, *style, scene_generation, size);
        if self.drawn.as_ref() != Some(&state) {
            self.draw_changed(scene, view, style);
            self.drawn = Some(state);
        } else if self.refining.is_some() {
            self.refine(render_state, scene, view, style);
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

    /// Draws a view that changed: whole, or coarse with the full mesh to follow.
    fn draw_changed(&mut self, scene: &Scene<'_>, view: View, style: &Style) {
        let device = &scene.render_state.device;
        let target = self.target.as_ref().expect("made by ensure_target");
        let mesh = scene.coarse.unwrap_or(scene.mesh);
        let mut encoder = device.create_command_encoder(&Default::default());
        let whole = Viewport::whole(target);
        scene.renderer.draw_with_overlay(
            device,
            &mut encoder,
            target,
            whole,
            true,
            mesh,
            &view,
            style,
            scene.overlay_for(&view),
        );
        scene.render_state.queue.submit([encoder.finish()]);
        self.refining = scene.coarse.is_some().then(|| {
            // A texture of the last refinement is reused when it has the right size.
            let spare = self.refining.take().map(|(t, _)| t).or(self.spare.take());
            let spare = spare.filter(|t| [t.width, t.height] == [target.width, target.height]);
            (
                spare.unwrap_or_else(|| Target::new(device, target.width, target.height)),
                0,
            )
        });
    }

    /// Draws the next part of the full mesh into the refining texture, and shows it when it
    /// is whole.
    fn refine(
        &mut self,
        render_state: &egui_wgpu::RenderState,
        scene: &Scene<'_>,
        view: View,
        style: &Style,
    ) {
        let Some((target, drawn)) = self.refining.take() else {
            return;
        };
        let device = &render_state.device;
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
        if end == scene.mesh.face_count() {
            scene.draw_overlay(&mut encoder, &target, &view);
        }
        render_state.queue.submit([encoder.finish()]);
        if end < scene.mesh.face_count() {
            self.refining = Some((target, end));
            return;
        }
        // Whole: it becomes the shown texture, and the coarse one the spare.
        let shown = std::mem::replace(self.target.as_mut().expect("shown"), target);
        if let Some(id) = self.texture {
            render_state
                .renderer
                .write()
                .update_egui_texture_from_wgpu_texture(
                    device,
                    &self.target.as_ref().expect("just set").view,
                    wgpu::FilterMode::Nearest,
                    id,
                );
        }
        self.spare = Some(shown);
    }

    /// A texture of `size` pixels registered with egui, made anew when the size changes.
    fn ensure_target(&mut self, render_state: &egui_wgpu::RenderState, size: [u32; 2]) {
        let device = &render_state.device;
        if self
            .target
            .as_ref()
            .is_none_or(|t| [t.width, t.height] != size)
        {
            let target = Target::new(device, size[0], size[1]);
            let mut egui_renderer = render_state.renderer.write();
            match self.texture {
                Some(id) => egui_renderer.update_egui_texture_from_wgpu_texture(
                    device,
                    &target.view,
                    wgpu::FilterMode::Nearest,
                    id,
                ),
                None => {
                    self.texture = Some(egui_renderer.register_native_texture(
                        device,
                        &target.view,
                        wgpu::FilterMode::Nearest,
                    ))
                }
            }
            self.target = Some(target);
            self.drawn = None;
        }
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
