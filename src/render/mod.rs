//! The renderer: the mesh in 3D and in UV space, offscreen, with wgpu.
//!
//! Everything is drawn into an `Rgba8Unorm` texture with its own depth buffer (DESIGN.md,
//! Rendering): the app shows it as an egui image, `uvlab render` reads it back into a PNG, and
//! the snapshot tests see exactly what the window shows. The renderer takes plain buffers
//! ([`scene::Vertex`]) and knows nothing of the app.

pub mod camera;
pub mod coarse;
pub mod colormap;
pub mod comparison;
pub mod headless;
pub mod heat_scale;
pub mod legend;
pub mod marks;
pub mod scene;
pub mod tissot_geometry;

use eframe::egui_wgpu::wgpu;
use glam::Mat4;
use wgpu::util::DeviceExt as _;

pub use camera::{OrbitCamera, UvCamera};
pub use scene::Vertex;

pub const TARGET_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Each pixel's face number plus one (0: background), for the marks drawn over a view.
const FACE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;

/// How faces are coloured.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Shading {
    /// Checkerboard in UV space.
    #[default]
    Checker,
    /// Grid lines in UV space.
    Grid,
    /// Circles in UV space (they stay round under a conformal map).
    Circles,
    /// Per-face distortion heatmap.
    Heatmap,
    /// One colour per chart.
    Charts,
    /// Grey.
    Plain,
}

impl crate::choice::Choice for Shading {
    const ALL: &'static [Self] = &Shading::ALL;
    const WHAT: &'static str = "shading";
    fn name(self) -> &'static str {
        match self {
            Shading::Checker => "checker",
            Shading::Grid => "grid",
            Shading::Circles => "circles",
            Shading::Heatmap => "heatmap",
            Shading::Charts => "charts",
            Shading::Plain => "plain",
        }
    }
}
crate::choice_text!(Shading);

impl Shading {
    pub const ALL: [Shading; 6] = [
        Shading::Checker,
        Shading::Grid,
        Shading::Circles,
        Shading::Heatmap,
        Shading::Charts,
        Shading::Plain,
    ];

    pub fn label(self) -> &'static str {
        match self {
            Shading::Checker => "Checker",
            Shading::Grid => "Grid",
            Shading::Circles => "Circles",
            Shading::Heatmap => "Heatmap",
            Shading::Charts => "Charts",
            Shading::Plain => "Plain",
        }
    }

    /// Whether the per-vertex colour (heatmap or chart colours) is what the shader shows.
    pub fn uses_face_colors(self) -> bool {
        matches!(self, Shading::Heatmap | Shading::Charts)
    }

    fn shader_mode(self) -> u32 {
        match self {
            Shading::Checker => 0,
            Shading::Grid => 1,
            Shading::Circles => 2,
            Shading::Heatmap | Shading::Charts => 3,
            Shading::Plain => 4,
        }
    }
}

/// Which overlays are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Overlays {
    pub wireframe: bool,
    pub seams: bool,
    pub boundaries: bool,
    pub flipped: bool,
    pub overlaps: bool,
}

impl Overlays {
    /// No lines and no marks: a picture of the colours alone.
    pub const NONE: Self = Self {
        wireframe: false,
        seams: false,
        boundaries: false,
        flipped: false,
        overlaps: false,
    };
}

impl Default for Overlays {
    fn default() -> Self {
        Self {
            wireframe: false,
            seams: true,
            boundaries: true,
            flipped: true,
            overlaps: true,
        }
    }
}

impl Overlays {
    fn bits(self) -> u32 {
        (self.wireframe as u32)
            | (self.seams as u32) << 1
            | (self.boundaries as u32) << 2
            | (self.flipped as u32) << 3
            | (self.overlaps as u32) << 4
    }
}

/// Everything about the look of a frame that is not geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Style {
    pub shading: Shading,
    pub overlays: Overlays,
    /// Pattern cells per UV unit.
    pub pattern_scale: f32,
    /// The pattern's two colours, sRGB 0–255.
    pub pattern_colors: [[u8; 3]; 2],
    /// Line width in pixels.
    pub line_width: f32,
    /// An edge to highlight, as (face, corner opposite the edge) for each of its sides
    /// (`u32::MAX` where there is no second side).
    pub highlight_edge: Option<[u32; 4]>,
}

impl Default for Style {
    fn default() -> Self {
        Self {
            shading: Shading::Checker,
            overlays: Overlays::default(),
            pattern_scale: 16.0,
            pattern_colors: [[235, 235, 235], [60, 60, 70]],
            line_width: 1.5,
            highlight_edge: None,
        }
    }
}

/// The mesh's vertices on the GPU, in buffers no larger than the device allows (256 MB by
/// default: a 1.4M-face mesh's corners take 282 MB), each a whole number of triangles.
pub struct GpuMesh {
    chunks: Vec<(wgpu::Buffer, u32)>,
    vertex_count: u32,
}

impl GpuMesh {
    pub fn new(device: &wgpu::Device, vertices: &[Vertex]) -> Self {
        Self::in_chunks_of(device, vertices, Self::vertices_per_chunk(device))
    }

    /// [`Self::new`] with at most `per_chunk` vertices (a multiple of 3) per buffer; the
    /// tests draw a small mesh in many buffers with it.
    pub fn in_chunks_of(device: &wgpu::Device, vertices: &[Vertex], per_chunk: usize) -> Self {
        assert!(
            per_chunk > 0 && per_chunk.is_multiple_of(3),
            "whole triangles per buffer"
        );
        // An empty buffer is not allowed: keep one (degenerate) vertex and draw none.
        let dummy = [Vertex::default()];
        let contents: &[Vertex] = if vertices.is_empty() {
            &dummy
        } else {
            vertices
        };
        let chunks = contents
            .chunks(per_chunk)
            .map(|chunk| {
                let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("uvlab mesh vertices"),
                    contents: bytemuck::cast_slice(chunk),
                    usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                });
                (buffer, chunk.len() as u32)
            })
            .collect();
        Self {
            chunks,
            vertex_count: vertices.len() as u32,
        }
    }

    /// Faces drawn (three vertices each).
    pub fn face_count(&self) -> u32 {
        self.vertex_count / 3
    }

    /// Vertices in one buffer: as many whole triangles as the device's largest buffer holds.
    fn vertices_per_chunk(device: &wgpu::Device) -> usize {
        let limit = device.limits().max_buffer_size as usize / std::mem::size_of::<Vertex>();
        (limit / 3 * 3).max(3)
    }

    /// Replaces the vertices; same count writes in place, otherwise new buffers.
    pub fn update(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, vertices: &[Vertex]) {
        if vertices.len() as u32 == self.vertex_count && !vertices.is_empty() {
            let per_chunk = self.chunks[0].1 as usize;
            for ((buffer, _), chunk) in self.chunks.iter().zip(vertices.chunks(per_chunk)) {
                queue.write_buffer(buffer, 0, bytemuck::cast_slice(chunk));
            }
        } else {
            *self = Self::new(device, vertices);
        }
    }
}

/// An offscreen colour texture with its depth buffer and the face number of each pixel.
pub struct Target {
    pub color: wgpu::Texture,
    pub view: wgpu::TextureView,
    depth: wgpu::Texture,
    depth_view: wgpu::TextureView,
    faces: wgpu::Texture,
    face_view: wgpu::TextureView,
    pub width: u32,
    pub height: u32,
}

impl Target {
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let (width, height) = (width.max(1), height.max(1));
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let color = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("uvlab view colour"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: TARGET_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let attachment = |label, format| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                // Read by the composite pass (`marks`): the face numbers bound, the depth
                // copied.
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING
                    | wgpu::TextureUsages::COPY_SRC
                    | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            })
        };
        let depth = attachment("uvlab view depth", DEPTH_FORMAT);
        let faces = attachment("uvlab view faces", FACE_FORMAT);
        Self {
            view: color.create_view(&Default::default()),
            depth_view: depth.create_view(&Default::default()),
            face_view: faces.create_view(&Default::default()),
            depth,
            faces,
            color,
            width,
            height,
        }
    }
}

/// A rectangle of the target, in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viewport {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

impl Viewport {
    pub fn whole(target: &Target) -> Self {
        Self {
            x: 0,
            y: 0,
            width: target.width,
            height: target.height,
        }
    }

    pub fn aspect(&self) -> f32 {
        self.width.max(1) as f32 / self.height.max(1) as f32
    }
}

/// What one view shows: the 3D surface from a camera, or the UV layout.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum View {
    Surface(OrbitCamera),
    Uv(UvCamera),
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct MeshUniforms {
    view_proj: [[f32; 4]; 4],
    checker_a: [f32; 4],
    checker_b: [f32; 4],
    params: [f32; 4],
    modes: [u32; 4],
    highlight_edge: [u32; 4],
    light: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct BackdropUniforms {
    clip_to_uv: [[f32; 4]; 4],
    params: [f32; 4],
}

/// Pipelines and their layouts; one per device.
pub struct Renderer {
    mesh_pipeline: wgpu::RenderPipeline,
    overlay_pipeline: wgpu::RenderPipeline,
    backdrop_pipeline: wgpu::RenderPipeline,
    uniform_layout: wgpu::BindGroupLayout,
    composite: marks::CompositePipeline,
}

fn srgb8_to_linear(c: [u8; 3]) -> [f32; 4] {
    let [r, g, b] = c.map(|v| colormap::srgb_to_linear(v as f32 / 255.0));
    [r, g, b, 1.0]
}

impl Renderer {
    pub fn new(device: &wgpu::Device) -> Self {
        let uniform_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("uvlab uniforms"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("uvlab pipeline layout"),
            bind_group_layouts: &[Some(&uniform_layout)],
            immediate_size: 0,
        });
        let mesh_shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("mesh.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../../shaders/mesh.wgsl").into()),
        });
        let backdrop_shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("backdrop.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../../shaders/backdrop.wgsl").into()),
        });
        let depth = |write: bool, compare| {
            Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(write),
                depth_compare: Some(compare),
                stencil: Default::default(),
                bias: Default::default(),
            })
        };
        let target = [
            Some(wgpu::ColorTargetState {
                format: TARGET_FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            }),
            Some(wgpu::ColorTargetState {
                format: FACE_FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            }),
        ];
        // The backdrop writes no face number: its pixels keep the cleared 0.
        let mut backdrop_target = target.clone();
        backdrop_target[1] = Some(wgpu::ColorTargetState {
            write_mask: wgpu::ColorWrites::empty(),
            ..target[1].clone().expect("set above")
        });
        let mesh_pipeline_with = |label, fragment_entry| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &mesh_shader,
                    entry_point: Some("vs_main"),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<Vertex>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &wgpu::vertex_attr_array![
                            0 => Float32x3, 1 => Float32x2, 2 => Float32x3,
                            3 => Float32x4, 4 => Uint32, 5 => Uint32, 6 => Uint32x3
                        ],
                    })],
                    compilation_options: Default::default(),
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    // Both sides are drawn: open meshes show their inside, charts may flip.
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: depth(true, wgpu::CompareFunction::LessEqual),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &mesh_shader,
                    entry_point: Some(fragment_entry),
                    targets: &target,
                    compilation_options: Default::default(),
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let mesh_pipeline = mesh_pipeline_with("uvlab mesh", "fs_main");
        // Overlays are drawn with a light fragment shader of their own.
        let overlay_pipeline = mesh_pipeline_with("uvlab overlay", "fs_overlay");
        let backdrop_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("uvlab backdrop"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &backdrop_shader,
                entry_point: Some("vs_main"),
                buffers: &[],
                compilation_options: Default::default(),
            },
            primitive: Default::default(),
            depth_stencil: depth(false, wgpu::CompareFunction::Always),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &backdrop_shader,
                entry_point: Some("fs_main"),
                targets: &backdrop_target,
                compilation_options: Default::default(),
            }),
            multiview_mask: None,
            cache: None,
        });
        Self {
            mesh_pipeline,
            overlay_pipeline,
            backdrop_pipeline,
            uniform_layout,
            composite: marks::CompositePipeline::new(
                device,
                &target,
                depth(false, wgpu::CompareFunction::Always),
            ),
        }
    }

    fn uniform_group(&self, device: &wgpu::Device, bytes: &[u8]) -> wgpu::BindGroup {
        let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("uvlab uniforms"),
            contents: bytes,
            usage: wgpu::BufferUsages::UNIFORM,
        });
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("uvlab uniforms"),
            layout: &self.uniform_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: buffer.as_entire_binding(),
            }],
        })
    }

    /// Records the drawing of `mesh` as `view` into `viewport` of `target`; `clear` clears the
    /// whole target first (the first view of a frame).
    #[allow(clippy::too_many_arguments)]
    pub fn draw(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        target: &Target,
        viewport: Viewport,
        clear: bool,
        mesh: &GpuMesh,
        view: &View,
        style: &Style,
    ) {
        self.draw_with_overlay(
            device, encoder, target, viewport, clear, mesh, view, style, None,
        );
    }

    /// [`Renderer::draw`], then `overlay` (triangles in their own colours: Tissot's
    /// indicatrices) over it in the same pass, depth-tested against the mesh (a pass of its
    /// own costs a software rasterizer a load and a store of the whole target).
    #[allow(clippy::too_many_arguments)]
    pub fn draw_with_overlay(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        target: &Target,
        viewport: Viewport,
        clear: bool,
        mesh: &GpuMesh,
        view: &View,
        style: &Style,
        overlay: Option<&GpuMesh>,
    ) {
        let start = if clear {
            PassStart::Clear
        } else {
            PassStart::NewView
        };
        let faces = 0..mesh.vertex_count / 3;
        self.draw_faces(
            device, encoder, target, viewport, start, mesh, faces, view, style, overlay,
        );
    }

    /// Records the drawing of the faces `faces` of `mesh` into the whole of `target`: the
    /// first part (`continuing` false) clears it, the next ones add to it, depth and all, so
    /// that a large mesh can be drawn over several frames.
    #[allow(clippy::too_many_arguments)]
    pub fn draw_part(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        target: &Target,
        mesh: &GpuMesh,
        faces: std::ops::Range<u32>,
        continuing: bool,
        view: &View,
        style: &Style,
    ) {
        let start = if continuing {
            PassStart::Continue
        } else {
            PassStart::Clear
        };
        let viewport = Viewport::whole(target);
        self.draw_faces(
            device, encoder, target, viewport, start, mesh, faces, view, style, None,
        );
    }

    /// Draws `overlay` in `pass` with its uniforms `group`.
    fn draw_overlay_in(
        &self,
        pass: &mut wgpu::RenderPass,
        overlay: &GpuMesh,
        group: &wgpu::BindGroup,
    ) {
        pass.set_pipeline(&self.overlay_pipeline);
        pass.set_bind_group(0, group, &[]);
        for (buffer, count) in &overlay.chunks {
            pass.set_vertex_buffer(0, buffer.slice(..));
            pass.draw(0..*count, 0..1);
        }
    }

    /// The uniforms an overlay is drawn with: its own colours, no edges, no marks.
    fn overlay_group(
        &self,
        device: &wgpu::Device,
        view: &View,
        viewport: Viewport,
    ) -> wgpu::BindGroup {
        let style = Style {
            shading: Shading::Heatmap,
            overlays: Overlays::NONE,
            ..Default::default()
        };
        let uniforms = mesh_uniforms(view, viewport.aspect(), &style);
        self.uniform_group(device, bytemuck::bytes_of(&uniforms))
    }

    #[allow(clippy::too_many_arguments)]
    fn draw_faces(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        target: &Target,
        viewport: Viewport,
        start: PassStart,
        mesh: &GpuMesh,
        faces: std::ops::Range<u32>,
        view: &View,
        style: &Style,
        overlay: Option<&GpuMesh>,
    ) {
        let aspect = viewport.aspect();
        let uniforms = mesh_uniforms(view, aspect, style);
        let mesh_group = self.uniform_group(device, bytemuck::bytes_of(&uniforms));
        let overlay_group = overlay
            .filter(|o| o.vertex_count > 0)
            .map(|_| self.overlay_group(device, view, viewport));
        let backdrop_group = if let (View::Uv(camera), false) = (view, start == PassStart::Continue)
        {
            let pixels_per_unit = viewport.height as f32 / (2.0 * camera.half_height);
            let spacing = grid_spacing(camera.half_height);
            let uniforms = BackdropUniforms {
                clip_to_uv: Mat4::inverse(&camera.view_proj(aspect)).to_cols_array_2d(),
                params: [spacing, pixels_per_unit, 0.0, 0.0],
            };
            Some(self.uniform_group(device, bytemuck::bytes_of(&uniforms)))
        } else {
            None
        };
        // Clear values are stored as given, not encoded: this is sRGB 28, 28, 31.
        let background = wgpu::Color {
            r: 0.11,
            g: 0.11,
            b: 0.12,
            a: 1.0,
        };
        let color_load = if start == PassStart::Clear {
            wgpu::LoadOp::Clear(background)
        } else {
            wgpu::LoadOp::Load
        };
        // Each view has its own depth: cleared whole (the views do not overlap).
        let depth_load = if start == PassStart::Continue {
            wgpu::LoadOp::Load
        } else {
            wgpu::LoadOp::Clear(1.0)
        };
        let mut pass = begin_view_pass(encoder, target, viewport, color_load, depth_load, true);
        if let Some(group) = &backdrop_group {
            pass.set_pipeline(&self.backdrop_pipeline);
            pass.set_bind_group(0, group, &[]);
            pass.draw(0..3, 0..1);
        }
        if mesh.vertex_count > 0 {
            pass.set_pipeline(&self.mesh_pipeline);
            pass.set_bind_group(0, &mesh_group, &[]);
            // Each buffer starts at a triangle, so `vertex_index % 3` still names the corner.
            let (first, end) = (3 * faces.start, 3 * faces.end.min(mesh.vertex_count / 3));
            let mut chunk_start = 0;
            for (buffer, count) in &mesh.chunks {
                let (lo, hi) = (first.max(chunk_start), end.min(chunk_start + count));
                if lo < hi {
                    pass.set_vertex_buffer(0, buffer.slice(..));
                    pass.draw(lo - chunk_start..hi - chunk_start, 0..1);
                }
                chunk_start += count;
            }
        }
        if let (Some(overlay), Some(group)) = (overlay, &overlay_group) {
            self.draw_overlay_in(&mut pass, overlay, group);
        }
    }
}

/// The mesh shader's uniforms for drawing as `view` with `style` at `aspect`.
fn mesh_uniforms(view: &View, aspect: f32, style: &Style) -> MeshUniforms {
    let (view_proj, uv_view, light) = match view {
        View::Surface(camera) => {
            let light = (camera.eye() - camera.target).normalize_or_zero();
            (camera.view_proj(aspect), 0.0, light)
        }
        View::Uv(camera) => (camera.view_proj(aspect), 1.0, glam::Vec3::Z),
    };
    MeshUniforms {
        view_proj: view_proj.to_cols_array_2d(),
        checker_a: srgb8_to_linear(style.pattern_colors[0]),
        checker_b: srgb8_to_linear(style.pattern_colors[1]),
        params: [style.pattern_scale, style.line_width, uv_view, 0.0],
        modes: [style.shading.shader_mode(), style.overlays.bits(), 0, 0],
        highlight_edge: style.highlight_edge.unwrap_or([u32::MAX; 4]),
        light: [light.x, light.y, light.z, 0.0],
    }
}

/// A pass on `target`'s colour, face numbers and depth, with `viewport` as its viewport and
/// scissor. Without `keep_faces_and_depth`, only the colour is stored at the end: the pass
/// makes a texture to be shown, whose face numbers and depth nobody reads (a store a pixel
/// spared on a software rasterizer).
fn begin_view_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    target: &Target,
    viewport: Viewport,
    color_load: wgpu::LoadOp<wgpu::Color>,
    depth_load: wgpu::LoadOp<f32>,
    keep_faces_and_depth: bool,
) -> wgpu::RenderPass<'e> {
    let store = if keep_faces_and_depth {
        wgpu::StoreOp::Store
    } else {
        wgpu::StoreOp::Discard
    };
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("uvlab view"),
        color_attachments: &[
            Some(wgpu::RenderPassColorAttachment {
                view: &target.view,
                resolve_target: None,
                depth_slice: None,
                ops: wgpu::Operations {
                    load: color_load,
                    store: wgpu::StoreOp::Store,
                },
            }),
            Some(wgpu::RenderPassColorAttachment {
                view: &target.face_view,
                resolve_target: None,
                depth_slice: None,
                ops: wgpu::Operations {
                    // The face numbers follow the colour: cleared (to the background, 0)
                    // with it, kept with it.
                    load: match color_load {
                        wgpu::LoadOp::Clear(_) => wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        _ => wgpu::LoadOp::Load,
                    },
                    store,
                },
            }),
        ],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: &target.depth_view,
            depth_ops: Some(wgpu::Operations {
                load: depth_load,
                store,
            }),
            stencil_ops: None,
        }),
        occlusion_query_set: None,
        timestamp_writes: None,
        multiview_mask: None,
    });
    pass.set_viewport(
        viewport.x as f32,
        viewport.y as f32,
        viewport.width as f32,
        viewport.height as f32,
        0.0,
        1.0,
    );
    pass.set_scissor_rect(viewport.x, viewport.y, viewport.width, viewport.height);
    pass
}

/// How a pass begins.
#[derive(Clone, Copy, PartialEq, Eq)]
enum PassStart {
    /// Colour and depth cleared: the first view of a frame, or the first part of a view.
    Clear,
    /// Colour kept (another view is beside it), depth cleared.
    NewView,
    /// Colour and depth kept: a later part of the same view.
    Continue,
}

/// A power-of-ten-ish grid spacing (1, 0.5, 0.25, 0.1, …) that keeps lines 30 or more pixels
/// apart at typical view sizes.
fn grid_spacing(half_height: f32) -> f32 {
    let mut spacing = 1.0;
    while spacing * 8.0 > 2.0 * half_height && spacing > 1e-4 {
        spacing *= 0.5;
    }
    spacing.min(0.25)
}
