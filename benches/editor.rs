//! The editor's live path: from a method change to the new heatmap's vertices (solve, packing,
//! distortion, overlaps, colours), and the time to draw one frame of the 3D view on whatever
//! adapter the headless renderer picks (the software rasterizer on a machine without a GPU).

mod common;

use std::sync::atomic::AtomicBool;

use criterion::{Criterion, criterion_group, criterion_main};
use eframe::egui_wgpu::wgpu;
use uvlab::distortion::Measure;
use uvlab::mesh::{Topology, TriMesh};
use uvlab::render::headless::Headless;
use uvlab::render::scene::{self, FaceMarks, HeatRange, HeatScale};
use uvlab::render::{GpuMesh, OrbitCamera, Shading, Style, Target, View, Viewport};
use uvlab::unwrap::Method;
use uvlab::unwrap::pipeline::{self, Outcome, Settings};

fn heatmap_vertices(mesh: &TriMesh, topology: &Topology, outcome: &Outcome) -> Vec<scene::Vertex> {
    let values = scene::face_values(&outcome.maps, Measure::ConformalRatio);
    let weights: Vec<f64> = outcome.maps.iter().map(|m| m.area).collect();
    let scale = HeatScale::new(Measure::ConformalRatio, &values, &weights, HeatRange::Auto);
    let colors: Vec<[f32; 3]> = values.iter().map(|&v| scale.color(v)).collect();
    let marks = FaceMarks::new(mesh.face_count(), &outcome.maps, &outcome.overlapping_pairs);
    scene::build_vertices(mesh, topology, &outcome.layout, &colors, &marks)
}

fn method_change(c: &mut Criterion) {
    let mut group = c.benchmark_group("method change to heatmap");
    group.sample_size(10);
    for name in ["camelhead.obj", "armadillo.obj"] {
        let mesh = common::shared_mesh(name);
        let topology = Topology::build(&mesh);
        let settings = Settings {
            method: Method::Harmonic,
            ..Default::default()
        };
        group.bench_function(format!("{name}, harmonic, cut, packed"), |b| {
            b.iter(|| {
                let outcome =
                    pipeline::compute(&mesh, &topology, &settings, &AtomicBool::new(false))
                        .unwrap();
                heatmap_vertices(&mesh, &topology, &outcome)
            })
        });
    }
    group.finish();
}

fn frame(c: &mut Criterion) {
    let Ok(headless) = Headless::new() else {
        eprintln!("no graphics adapter: frame bench skipped");
        return;
    };
    let mesh = common::shared_mesh("armadillo.obj");
    let topology = Topology::build(&mesh);
    let outcome = pipeline::compute(
        &mesh,
        &topology,
        &Settings::default(),
        &AtomicBool::new(false),
    )
    .unwrap();
    let vertices = heatmap_vertices(&mesh, &topology, &outcome);
    let gpu_mesh = GpuMesh::new(&headless.device, &vertices);
    let target = Target::new(&headless.device, 1280, 800);
    let (min, max) = mesh.bounding_box().unwrap();
    let view = View::Surface(OrbitCamera::framing(min.as_vec3(), max.as_vec3()));
    let style = Style {
        shading: Shading::Heatmap,
        ..Default::default()
    };
    let mut group = c.benchmark_group(format!("frame on {}", headless.adapter_info));
    group.sample_size(20);
    group.bench_function("armadillo 86k faces, 3D heatmap, 1280x800", |b| {
        b.iter(|| {
            let mut encoder = headless.device.create_command_encoder(&Default::default());
            headless.renderer.draw(
                &headless.device,
                &mut encoder,
                &target,
                Viewport::whole(&target),
                true,
                &gpu_mesh,
                &view,
                &style,
            );
            let submission = headless.queue.submit([encoder.finish()]);
            headless
                .device
                .poll(wgpu::PollType::Wait {
                    submission_index: Some(submission),
                    timeout: None,
                })
                .unwrap();
        })
    });
    group.bench_function("armadillo vertex buffer build (CPU)", |b| {
        b.iter(|| heatmap_vertices(&mesh, &topology, &outcome))
    });
    group.finish();
}

criterion_group!(benches, method_change, frame);
criterion_main!(benches);
