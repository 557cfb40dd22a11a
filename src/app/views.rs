//! The 3D view and the UV panel side by side: their layout (a split that keeps its share
//! through a resize), navigation, hover picking, and the pointer handed to the active tool.

use super::viewport::ViewInput;
use super::{UvlabApp, tools, viewport};
use crate::render::scene;
use crate::render::{Style, UvCamera, View};

/// This frame's modifiers and scroll, read once for both views.
#[derive(Clone, Copy)]
struct PointerState {
    pixels_per_point: f32,
    shift: bool,
    command: bool,
    scroll: f32,
}

impl UvlabApp {
    pub(super) fn show_views(&mut self, ui: &mut egui::Ui) {
        if self.gpu.is_none() {
            ui.centered_and_justified(|ui| ui.label("The renderer is not available."));
            return;
        }
        self.refresh_picking();
        // (Read outside the input lock: the context's own getters take it too.)
        let pixels_per_point = ui.ctx().pixels_per_point();
        let pointer = ui.input(|i| PointerState {
            pixels_per_point,
            shift: i.modifiers.shift,
            command: i.modifiers.command,
            scroll: i.smooth_scroll_delta.y,
        });
        let compared = self.show_compared_row(ui);
        let (surface, uv) = self.lay_out_views(ui);
        self.label_current(ui, &surface);
        for input in compared.iter().chain([&surface]) {
            self.navigate_surface(input, pointer);
        }
        let mut hover = self.hover_on_surface(&surface);
        let mut pointer_uv = self.navigate_uv(&uv, pointer, &mut hover);
        // While a pin is dragged, the pointer may leave the UV panel: keep following it.
        if self.pin_drag.is_some()
            && let Some(p) = ui.input(|i| i.pointer.interact_pos())
        {
            let texel = viewport::to_texel(p, uv.response.rect, uv.size_pixels);
            let [w, h] = uv.size_pixels.map(|v| v as f32);
            pointer_uv = Some(self.uv_camera.uv_at(texel.x, texel.y, w, h).as_dvec2());
        }
        self.track_press(ui, hover, &uv);
        // A transform follows the pointer outside the UV panel too.
        let latest = ui.input(|i| i.pointer.latest_pos());
        self.islands.pointer_over_uv = latest.is_some_and(|p| uv.response.rect.contains(p));
        self.islands.pointer = if self.islands.transform.is_some() {
            latest.map(|p| {
                let texel = viewport::to_texel(p, uv.response.rect, uv.size_pixels);
                let [w, h] = uv.size_pixels.map(|v| v as f32);
                self.uv_camera.uv_at(texel.x, texel.y, w, h).as_dvec2()
            })
        } else {
            pointer_uv
        };
        for (input, in_uv) in [(&surface, false), (&uv, true)] {
            match self.tool {
                tools::Tool::Navigate => self.select_tool(input, in_uv, hover, pointer.shift),
                tools::Tool::Seams => self.seam_tool(&input.response, hover, pointer.command),
                tools::Tool::Pins => self.pin_tool(&input.response, in_uv, hover, pointer_uv),
            }
        }
        self.hover = hover;
        self.view_rects = Some((surface.response.rect, uv.response.rect, uv.size_pixels));
        self.draw_pins(ui, &surface, &uv);
        self.draw_box(ui);
        self.draw_lasso(ui);
    }

    /// Picking structures follow the document and the layout on screen (not during a pin
    /// drag: nothing is picked then, and a rebuild per frame would cost more than the solve).
    fn refresh_picking(&mut self) {
        if self.picking.is_none() {
            self.picking = Some(tools::Picking::new(
                &self.document.mesh,
                &self.document.topology,
            ));
        }
        if let (Some(picking), Some(outcome)) = (&mut self.picking, &self.outcome)
            && picking.uv_generation != self.scene_generation
            && self.pin_drag.is_none()
        {
            picking.uv = crate::mesh::bvh::TriangleBvh::from_layout(&outcome.layout);
            picking.uv_generation = self.scene_generation;
        }
    }

    /// The UV panel's width this frame, its allowed range, and whether it is imposed (after a
    /// resize or a reset the panel takes its share of the new width; between resizes the
    /// user's divider drags set the share).
    fn uv_panel_width(&mut self, views_width: f32) -> (f32, f32, f32, bool) {
        if self.reset_split {
            self.uv_fraction = 0.5;
        }
        let imposed = (views_width - self.views_width).abs() > 0.5 || self.reset_split;
        self.reset_split = false;
        let least = 120.0f32.min(views_width * 0.3);
        let most = (views_width - 120.0).max(121.0);
        let width = (self.uv_fraction * views_width).clamp(least, most);
        (width, least, most, imposed)
    }

    /// Draws both views (the UV panel on the right) and returns what the pointer did in each.
    fn lay_out_views(&mut self, ui: &mut egui::Ui) -> (ViewInput, ViewInput) {
        let style = Style {
            highlight_edge: match (self.tool, self.hover.edge) {
                (tools::Tool::Seams, Some(edge)) => {
                    Some(scene::edge_sides(&self.document.topology, edge))
                }
                _ => None,
            },
            ..self.style()
        };
        let views_width = ui.available_width();
        let (uv_width, least, most, imposed) = self.uv_panel_width(views_width);
        // Until the user pans or zooms it, the UV view keeps the whole layout framed; not
        // while a pin is dragged or islands transformed, or the panel would move under the
        // pointer.
        let bounds = self.outcome.as_ref().map(|o| o.layout.uv_bounds());
        let uv_auto =
            self.uv_auto_frame && self.pin_drag.is_none() && self.islands.transform.is_none();
        let mut uv_camera = self.uv_camera;
        let (generation, camera) = (self.scene_generation, self.camera);
        let (brush_shown, highlight) = (self.brush_shown(), self.hover.face);
        let gpu = self.gpu.as_mut().expect("checked by show_views");
        let scene = viewport::Scene {
            render_state: &gpu.render_state,
            renderer: &gpu.renderer,
            mesh: &gpu.mesh,
            coarse: gpu.coarse.as_ref(),
            tissot: gpu.tissot.as_ref(),
            generation,
            brushed: gpu.brushed.as_ref().filter(|_| brush_shown),
            highlight,
            marks_generation: gpu.marks_generation,
            overlay_generation: gpu.overlay_generation,
        };
        let (uv_view, surface_view) = (&mut gpu.uv_view, &mut gpu.surface_view);
        let mut uv_panel = egui::Panel::right("uv panel")
            .resizable(true)
            .default_size(uv_width)
            .size_range(least..=most);
        if imposed {
            uv_panel = uv_panel.exact_size(uv_width);
        }
        let uv_shown = uv_panel.show(ui, |ui| {
            let size = ui.available_size();
            if uv_auto && let Some((lo, hi)) = bounds {
                uv_camera = UvCamera::framing(lo, hi, size.x / size.y.max(1.0));
            }
            uv_view.show(ui, &scene, View::Uv(uv_camera), &style, "UV layout")
        });
        let surface = egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                surface_view.show(ui, &scene, View::Surface(camera), &style, "3D view")
            })
            .inner;
        if !imposed && views_width > 300.0 {
            self.uv_fraction = (uv_shown.response.rect.width() / views_width).clamp(0.1, 0.9);
        }
        self.views_width = views_width;
        self.uv_camera = uv_camera;
        (surface, uv_shown.inner)
    }

    /// 3D navigation: with a tool, the primary button belongs to the tool and the secondary
    /// one orbits.
    fn navigate_surface(&mut self, input: &ViewInput, pointer: PointerState) {
        let response = &input.response;
        let tool_active = self.tool != tools::Tool::Navigate;
        let h = input.size_pixels[1] as f32;
        let drag = response.drag_delta() * pointer.pixels_per_point;
        let primary = response.dragged_by(egui::PointerButton::Primary);
        let secondary = response.dragged_by(egui::PointerButton::Secondary);
        let middle = response.dragged_by(egui::PointerButton::Middle);
        if middle || (!tool_active && (secondary || (pointer.shift && primary))) {
            self.camera.pan(drag.x, drag.y, h);
        } else if (!tool_active && primary) || (tool_active && secondary) {
            self.camera.orbit(drag.x, drag.y);
        }
        if response.hovered() && pointer.scroll != 0.0 {
            self.camera.zoom((pointer.scroll * 0.004).exp());
        }
    }

    /// The triangle, edge and vertex under the pointer in the 3D view.
    fn hover_on_surface(&self, input: &ViewInput) -> tools::Hover {
        let [w, h] = input.size_pixels.map(|v| v as f32);
        let (Some(p), Some(picking)) = (input.hover_pixel, &self.picking) else {
            return tools::Hover::default();
        };
        let (origin, direction) = self.camera.ray(p.x, p.y, w, h);
        let hit = picking
            .surface
            .ray_hit(origin.as_dvec3(), direction.as_dvec3());
        tools::Hover::from_hit(&self.document.mesh, &self.document.topology, hit)
    }

    /// UV navigation; sets `hover` from the UV panel when the pointer is over it, and returns
    /// the UV under the pointer.
    fn navigate_uv(
        &mut self,
        input: &ViewInput,
        pointer: PointerState,
        hover: &mut tools::Hover,
    ) -> Option<glam::DVec2> {
        let response = &input.response;
        let [w, h] = input.size_pixels.map(|v| v as f32);
        let drag = response.drag_delta() * pointer.pixels_per_point;
        let primary = response.dragged_by(egui::PointerButton::Primary);
        let selecting = self.islands.box_armed || self.islands.transform.is_some();
        let lasso = self.islands.lasso.is_some();
        if (primary && self.tool == tools::Tool::Navigate && !selecting)
            || (response.dragged_by(egui::PointerButton::Secondary) && !lasso)
            || response.dragged_by(egui::PointerButton::Middle)
        {
            self.uv_camera.pan(drag.x, drag.y, h);
            self.uv_auto_frame = false;
        }
        let p = input.hover_pixel?;
        let uv = self.uv_camera.uv_at(p.x, p.y, w, h);
        if pointer.scroll != 0.0 {
            self.uv_camera.zoom_at((pointer.scroll * 0.004).exp(), uv);
            self.uv_auto_frame = false;
        }
        if let Some(picking) = &self.picking {
            let hit = picking.uv.uv_hit(uv.as_dvec2());
            *hover = tools::Hover::from_hit(&self.document.mesh, &self.document.topology, hit);
        }
        Some(uv.as_dvec2())
    }

    /// What was under the pointer when the button went down: a drag starts there, though
    /// egui reports it a few pixels later. A press within a few points of a pin grabs it.
    fn track_press(&mut self, ui: &egui::Ui, hover: tools::Hover, uv: &ViewInput) {
        let press = ui.input(|i| {
            i.pointer
                .primary_pressed()
                .then(|| i.pointer.press_origin())
                .flatten()
        });
        let Some(origin) = press else { return };
        self.press_hover = hover;
        self.press_pin = self
            .settings
            .pins
            .iter()
            .filter_map(|p| Some((p.vertex, self.uv_to_screen(p.uv)?.distance(origin))))
            .filter(|&(_, d)| d <= 8.0 && uv.response.rect.contains(origin))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(v, _)| v);
    }
}
