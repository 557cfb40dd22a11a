//! Rendering without a window: a wgpu device of its own, frames read back into images.
//!
//! The adapter is chosen for reproducible pixels: a software rasterizer (lavapipe, llvmpipe)
//! when one is installed, as egui_kittest does, so the same input gives the same PNG bytes on
//! any machine with the same driver; a hardware adapter only when no software one exists.

use eframe::egui_wgpu::wgpu;

use super::{GpuMesh, Renderer, Style, Target, View, Viewport};

#[derive(Debug, thiserror::Error)]
pub enum HeadlessError {
    #[error(
        "no graphics adapter found; install a Vulkan driver (on Debian or Ubuntu: \
         apt-get install mesa-vulkan-drivers libvulkan1) and try again"
    )]
    NoAdapter,
    #[error("cannot open the graphics device: {0}")]
    Device(String),
    #[error("reading the frame back failed: {0}")]
    Readback(String),
}

/// A device, its queue and the renderer's pipelines.
pub struct Headless {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub renderer: Renderer,
    /// The adapter's name and backend, for reports.
    pub adapter_info: String,
}

impl Headless {
    pub fn new() -> Result<Self, HeadlessError> {
        // The primary backends (Vulkan, Metal, DX12) first: starting GL makes EGL print
        // warnings on machines without a display, so GL is tried only when nothing else is
        // there.
        let instance_for = |backends| {
            let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
            descriptor.backends = backends;
            wgpu::Instance::new(descriptor)
        };
        let mut instance = instance_for(wgpu::Backends::PRIMARY);
        let mut adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
        if adapters.is_empty() {
            instance = instance_for(wgpu::Backends::all());
            adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
        }
        // Software first, then discrete, then the rest; ties by name, for a stable choice.
        adapters.sort_by_key(|a| {
            let info = a.get_info();
            let kind = match info.device_type {
                wgpu::DeviceType::Cpu => 0,
                wgpu::DeviceType::DiscreteGpu => 1,
                wgpu::DeviceType::IntegratedGpu => 2,
                _ => 3,
            };
            let backend = match info.backend {
                wgpu::Backend::Vulkan => 0,
                wgpu::Backend::Metal | wgpu::Backend::Dx12 => 1,
                _ => 2,
            };
            (kind, backend, info.name)
        });
        let adapter = adapters
            .into_iter()
            .next()
            .ok_or(HeadlessError::NoAdapter)?;
        let info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("uvlab headless"),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| HeadlessError::Device(e.to_string()))?;
        Ok(Self {
            renderer: Renderer::new(&device),
            device,
            queue,
            adapter_info: format!("{} ({:?})", info.name, info.backend),
        })
    }

    /// Draws `views` (each with its viewport) into a new `width` × `height` target and reads
    /// it back.
    pub fn render(
        &self,
        mesh: &GpuMesh,
        width: u32,
        height: u32,
        views: &[(Viewport, View)],
        style: &Style,
    ) -> Result<image::RgbaImage, HeadlessError> {
        self.render_painted(mesh, width, height, views, style, &[], |_| {})
    }

    /// [`Headless::render`] with `overlays[i]` (when there is one) drawn over view `i`, then
    /// `paint` over the views with egui shapes (a legend, labels), at one point per pixel,
    /// before the frame is read back.
    #[allow(clippy::too_many_arguments)]
    pub fn render_painted(
        &self,
        mesh: &GpuMesh,
        width: u32,
        height: u32,
        views: &[(Viewport, View)],
        style: &Style,
        overlays: &[Option<&GpuMesh>],
        paint: impl FnMut(&egui::Painter),
    ) -> Result<image::RgbaImage, HeadlessError> {
        let target = Target::new(&self.device, width, height);
        let mut encoder = self.device.create_command_encoder(&Default::default());
        for (i, (viewport, view)) in views.iter().enumerate() {
            let overlay = overlays.get(i).copied().flatten();
            self.renderer.draw_with_overlay(
                &self.device,
                &mut encoder,
                &target,
                *viewport,
                i == 0,
                mesh,
                view,
                style,
                overlay,
            );
        }
        self.paint_shapes(&mut encoder, &target, paint);
        self.queue.submit([encoder.finish()]);
        read_back(&self.device, &self.queue, &target.color)
    }

    /// Runs one egui pass that paints with `paint` on the whole target, and records drawing
    /// its shapes over what the target holds (egui's own wgpu renderer, as in the app).
    fn paint_shapes(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &Target,
        mut paint: impl FnMut(&egui::Painter),
    ) {
        let (width, height) = (target.color.width(), target.color.height());
        let context = egui::Context::default();
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(width as f32, height as f32),
            )),
            ..Default::default()
        };
        let mut output = context.run_pass(input, |ctx| {
            paint(&ctx.layer_painter(egui::LayerId::background()));
        });
        // The font atlas comes as texture deltas, which must be taken (or cleared) before
        // the output is dropped.
        let mut textures = std::mem::take(&mut output.textures_delta);
        if output.shapes.is_empty() {
            textures.clear();
            return;
        }
        let primitives = context.tessellate(std::mem::take(&mut output.shapes), 1.0);
        let mut egui_renderer = eframe::egui_wgpu::Renderer::new(
            &self.device,
            super::TARGET_FORMAT,
            Default::default(),
        );
        for (id, deltas) in &textures.set {
            for delta in deltas {
                egui_renderer.update_texture(&self.device, &self.queue, *id, delta);
            }
        }
        textures.clear();
        let screen = eframe::egui_wgpu::ScreenDescriptor {
            size_in_pixels: [width, height],
            pixels_per_point: 1.0,
        };
        let uploads =
            egui_renderer.update_buffers(&self.device, &self.queue, encoder, &primitives, &screen);
        self.queue.submit(uploads);
        let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("uvlab shapes"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &target.view,
                resolve_target: None,
                depth_slice: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            occlusion_query_set: None,
            timestamp_writes: None,
            multiview_mask: None,
        });
        egui_renderer.render(&mut pass.forget_lifetime(), &primitives, &screen);
    }
}

/// Copies an `Rgba8Unorm` texture into an image.
pub fn read_back(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<image::RgbaImage, HeadlessError> {
    let (width, height) = (texture.width(), texture.height());
    let unpadded = 4 * width as usize;
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT as usize;
    let padded = unpadded.div_ceil(align) * align;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("uvlab readback"),
        size: (padded * height as usize) as u64,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded as u32),
                rows_per_image: None,
            },
        },
        texture.size(),
    );
    let submission = queue.submit([encoder.finish()]);
    let (sender, receiver) = std::sync::mpsc::channel();
    buffer
        .slice(..)
        .map_async(wgpu::MapMode::Read, move |r| drop(sender.send(r)));
    device
        .poll(wgpu::PollType::Wait {
            submission_index: Some(submission),
            timeout: Some(std::time::Duration::from_secs(60)),
        })
        .map_err(|e| HeadlessError::Readback(e.to_string()))?;
    receiver
        .recv()
        .map_err(|e| HeadlessError::Readback(e.to_string()))?
        .map_err(|e| HeadlessError::Readback(e.to_string()))?;
    let data = buffer
        .slice(..)
        .get_mapped_range()
        .map_err(|e| HeadlessError::Readback(e.to_string()))?;
    let pixels: Vec<u8> = data
        .chunks_exact(padded)
        .flat_map(|row| &row[..unpadded])
        .copied()
        .collect();
    image::RgbaImage::from_raw(width, height, pixels)
        .ok_or_else(|| HeadlessError::Readback("wrong buffer size".into()))
}
