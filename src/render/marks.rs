//! Marks drawn over a finished view: the overlay (Tissot's indicatrices), then the faces
//! outside a histogram brush dimmed and the hovered face lit.
//!
//! Drawing the mesh is the expensive part of a frame on a software rasterizer (about 40 ms
//! for 100k faces in one view on llvmpipe, nearly all of it per triangle: a view a hundredth
//! the size costs two thirds as much). These marks change far more often than the mesh: a
//! brush with every pointer move over the histogram, the hovered face with every move over a
//! view. So the mesh is drawn once into a base target, which keeps each pixel's face number
//! and depth beside its colour. The overlay is drawn over a copy of the base, depth-tested
//! against its depth, when the overlay or the base change; and the marks are a pass over the
//! pixels of that (or of the base, with no overlay) into the target shown
//! (`shaders/composite.wgsl`), reading the face's bit in a buffer of one bit per face. The
//! overlay's pixels have no face, so the marks leave them as they are.

use eframe::egui_wgpu::wgpu;
use wgpu::util::DeviceExt as _;

use super::{GpuMesh, Renderer, Target, View, Viewport};

/// One bit per face on the GPU: whether the face is in the histogram brush.
pub struct FaceBits {
    buffer: wgpu::Buffer,
    words: usize,
}

impl FaceBits {
    pub fn new(device: &wgpu::Device, on: &[bool]) -> Self {
        let words = pack(on);
        let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("uvlab face bits"),
            contents: bytemuck::cast_slice(&words),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        });
        Self {
            buffer,
            words: words.len(),
        }
    }

    /// Writes the bits in place (same face count), or makes a new buffer.
    pub fn update(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, on: &[bool]) {
        let words = pack(on);
        if words.len() == self.words {
            queue.write_buffer(&self.buffer, 0, bytemuck::cast_slice(&words));
        } else {
            *self = Self::new(device, on);
        }
    }
}

/// 32 faces a word, face `f` at bit `f % 32` of word `f / 32`; at least one word (a storage
/// buffer may not be empty).
fn pack(on: &[bool]) -> Vec<u32> {
    let mut words = vec![0u32; on.len().div_ceil(32).max(1)];
    for (f, _) in on.iter().enumerate().filter(|(_, on)| **on) {
        words[f / 32] |= 1 << (f % 32);
    }
    words
}

/// What is drawn over a finished view.
#[derive(Clone, Copy, Default)]
pub struct Marks<'a> {
    /// The histogram brush: faces whose bit is off are dimmed.
    pub brushed: Option<&'a FaceBits>,
    /// A face to light (hovered in either view).
    pub highlight: Option<u32>,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct CompositeUniforms {
    marks: [u32; 4],
}

/// The composite pass's pipeline, its bind group layout, and the bit buffer bound when no
/// brush is on.
pub struct CompositePipeline {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    no_brush: wgpu::Buffer,
}

impl CompositePipeline {
    /// The pipeline writing `targets` (colour and face numbers, as the mesh's) with `depth`.
    pub(super) fn new(
        device: &wgpu::Device,
        targets: &[Option<wgpu::ColorTargetState>],
        depth: Option<wgpu::DepthStencilState>,
    ) -> Self {
        let entry = |binding, visibility, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility,
            ty,
            count: None,
        };
        let texture = |sample_type| wgpu::BindingType::Texture {
            sample_type,
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        };
        let fragment = wgpu::ShaderStages::FRAGMENT;
        let buffer = |ty| wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: false,
            min_binding_size: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("uvlab composite"),
            entries: &[
                entry(0, fragment, buffer(wgpu::BufferBindingType::Uniform)),
                entry(
                    1,
                    fragment,
                    texture(wgpu::TextureSampleType::Float { filterable: false }),
                ),
                entry(2, fragment, texture(wgpu::TextureSampleType::Uint)),
                entry(
                    3,
                    fragment,
                    buffer(wgpu::BufferBindingType::Storage { read_only: true }),
                ),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("uvlab composite"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("composite.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../../shaders/composite.wgsl").into()),
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("uvlab composite"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                buffers: &[],
                compilation_options: Default::default(),
            },
            primitive: Default::default(),
            depth_stencil: depth,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_main"),
                targets,
                compilation_options: Default::default(),
            }),
            multiview_mask: None,
            cache: None,
        });
        let no_brush = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("uvlab no brush"),
            contents: bytemuck::bytes_of(&0u32),
            usage: wgpu::BufferUsages::STORAGE,
        });
        Self {
            pipeline,
            layout,
            no_brush,
        }
    }
}

impl Renderer {
    /// Records drawing `over` (a copy of `base`, a finished view of the same size) with
    /// `overlay` (triangles in their own colours: Tissot's indicatrices, as `view` shows them)
    /// over it, depth-tested against the base's depth.
    pub fn overlay_onto(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        base: &Target,
        over: &Target,
        overlay: &GpuMesh,
        view: &View,
    ) {
        for (from, to) in [
            (&base.color, &over.color),
            (&base.faces, &over.faces),
            (&base.depth, &over.depth),
        ] {
            encoder.copy_texture_to_texture(from.as_image_copy(), to.as_image_copy(), from.size());
        }
        let whole = Viewport::whole(over);
        let group = self.overlay_group(device, view, whole);
        let (color, depth) = (wgpu::LoadOp::Load, wgpu::LoadOp::Load);
        let mut pass = super::begin_view_pass(encoder, over, whole, color, depth, true);
        self.draw_overlay_in(&mut pass, overlay, &group);
    }

    /// Records drawing `base` (a finished view, of the same size) with `marks` over it into
    /// `shown`.
    pub fn composite(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        base: &Target,
        shown: &Target,
        marks: &Marks,
    ) {
        let composite = &self.composite;
        let uniforms = CompositeUniforms {
            marks: [
                marks.brushed.is_some() as u32,
                marks.highlight.map_or(0, |f| f.saturating_add(1)),
                0,
                0,
            ],
        };
        let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("uvlab composite"),
            contents: bytemuck::bytes_of(&uniforms),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let bits = marks.brushed.map_or(&composite.no_brush, |b| &b.buffer);
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("uvlab composite"),
            layout: &composite.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&base.view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&base.face_view),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: bits.as_entire_binding(),
                },
            ],
        });
        let whole = Viewport::whole(shown);
        let clear = wgpu::LoadOp::Clear(wgpu::Color::BLACK);
        let mut pass = super::begin_view_pass(
            encoder,
            shown,
            whole,
            clear,
            wgpu::LoadOp::Clear(1.0),
            false,
        );
        pass.set_pipeline(&composite.pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.draw(0..3, 0..1);
    }
}

#[cfg(test)]
mod tests {
    use super::pack;

    #[test]
    fn each_face_has_its_own_bit() {
        let on: Vec<bool> = (0..70).map(|f| f % 3 == 0 || f == 69).collect();
        let words = pack(&on);
        assert_eq!(words.len(), 3);
        for (f, &expected) in on.iter().enumerate() {
            assert_eq!((words[f / 32] >> (f % 32)) & 1 == 1, expected, "face {f}");
        }
        // No faces still make one word: a storage buffer may not be empty.
        assert_eq!(pack(&[]), vec![0]);
    }
}
