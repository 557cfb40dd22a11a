//! A view drawn offscreen by the renderer and shown as an egui image, with its input: the 3D
//! viewport (orbit, pan, zoom) and the UV panel (pan, zoom), and CPU picking of the face under
//! the pointer in each.

use eframe::egui_wgpu::{self, wgpu};
use glam::{DVec2, DVec3, Vec3};

use crate::mesh::{TriMesh, UvLayout};
use crate::render::{GpuMesh, Renderer, Style, Target, View, Viewport};

/// One view's texture, redrawn only when what it shows changed.
#[derive(Default)]
pub struct OffscreenView {
    target: Option<Target>,
    texture: Option<egui::TextureId>,
    /// What the texture shows: view, style, scene generation, size.
    drawn: Option<(View, Style, u64, [u32; 2])>,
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
        render_state: &egui_wgpu::RenderState,
        renderer: &Renderer,
        mesh: &GpuMesh,
        scene_generation: u64,
        view: View,
        style: &Style,
        label: &str,
    ) -> ViewInput {
        let (rect, response) =
            ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
        let response = response.on_hover_text_at_pointer(label);
        let pixels_per_point = ui.ctx().pixels_per_point();
        let size = [
            (rect.width() * pixels_per_point).round().max(1.0) as u32,
            (rect.height() * pixels_per_point).round().max(1.0) as u32,
        ];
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
        let target = self.target.as_ref().expect("created above");
        let state = (view, *style, scene_generation, size);
        if self.drawn.as_ref() != Some(&state) {
            let mut encoder = device.create_command_encoder(&Default::default());
            renderer.draw(
                device,
                &mut encoder,
                target,
                Viewport::whole(target),
                true,
                mesh,
                &view,
                style,
            );
            render_state.queue.submit([encoder.finish()]);
            self.drawn = Some(state);
        }
        if let Some(id) = self.texture {
            ui.painter().image(
                id,
                rect,
                egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                egui::Color32::WHITE,
            );
        }
        let hover_pixel = response
            .hover_pos()
            .map(|p| (p - rect.min) * pixels_per_point);
        ViewInput {
            response,
            hover_pixel,
            size_pixels: size,
        }
    }
}

/// The face hit first by the ray, by brute force (a hover costs about a millisecond per
/// 100k faces).
pub fn pick_surface(mesh: &TriMesh, origin: Vec3, direction: Vec3) -> Option<u32> {
    let (o, d) = (origin.as_dvec3(), direction.as_dvec3());
    let mut best: Option<(f64, u32)> = None;
    for (f, tri) in mesh.triangles.iter().enumerate() {
        let [a, b, c]: [DVec3; 3] = tri.map(|v| mesh.positions[v as usize]);
        // Möller–Trumbore.
        let (e1, e2) = (b - a, c - a);
        let p = d.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-18 {
            continue;
        }
        let t0 = o - a;
        let u = t0.dot(p) / det;
        if !(0.0..=1.0).contains(&u) {
            continue;
        }
        let q = t0.cross(e1);
        let v = d.dot(q) / det;
        if v < 0.0 || u + v > 1.0 {
            continue;
        }
        let t = e2.dot(q) / det;
        if t > 0.0 && best.is_none_or(|(bt, _)| t < bt) {
            best = Some((t, f as u32));
        }
    }
    best.map(|(_, f)| f)
}

/// The face whose UV triangle contains `uv` (the last one drawn, as the view shows it).
pub fn pick_uv(layout: &UvLayout, uv: DVec2) -> Option<u32> {
    let mut hit = None;
    for (f, corners) in layout.corner_uvs.chunks_exact(3).enumerate() {
        let [a, b, c] = [corners[0], corners[1], corners[2]];
        let d1 = (b - a).perp_dot(uv - a);
        let d2 = (c - b).perp_dot(uv - b);
        let d3 = (a - c).perp_dot(uv - c);
        let negative = d1 < 0.0 || d2 < 0.0 || d3 < 0.0;
        let positive = d1 > 0.0 || d2 > 0.0 || d3 > 0.0;
        if !(negative && positive) {
            hit = Some(f as u32);
        }
    }
    hit
}
