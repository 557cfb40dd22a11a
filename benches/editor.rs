//! The editor's live path: from a method change to the new heatmap's vertices (solve, packing,
//! distortion, overlaps, colours), and the time to draw one frame of the 3D view on whatever
//! adapter the headless renderer picks (the software rasterizer on a machine without a GPU).

use uvlab::fixtures;

use criterion::{Criterion, criterion_group, criterion_main};
use eframe::egui_wgpu::wgpu;
use uvlab::distortion::Measure;
use uvlab::mesh::{Topology, TriMesh};
use uvlab::render::headless::Headless;
use uvlab::render::scene::{self, FaceMarks, HeatRange};
use uvlab::render::{
    GpuMesh, OrbitCamera, Shading, Style, Target, UvCamera, View, Viewport, coarse,
};
use uvlab::unwrap::Method;
use uvlab::unwrap::Settings;
use uvlab::unwrap::pipeline::{self, Outcome, Progress};

fn heatmap_vertices(mesh: &TriMesh, topology: &Topology, outcome: &Outcome) -> Vec<scene::Vertex> {
    let (colors, _) = scene::face_colors(
        &outcome.maps,
        &outcome.layout,
        Shading::Heatmap,
        Measure::ConformalRatio,
        HeatRange::Auto,
    );
    let marks = FaceMarks::new(mesh.face_count(), &outcome.maps, &outcome.overlapping_pairs);
    scene::build_vertices(mesh, topology, &outcome.layout, &colors, &marks)
}

fn method_change(c: &mut Criterion) {
    let mut group = c.benchmark_group("method change to heatmap");
    group.sample_size(10);
    for name in ["camelhead.obj", "armadillo.obj"] {
        let mesh = fixtures::shared_mesh(name);
        let topology = Topology::build(&mesh);
        let settings = Settings {
            method: Method::Harmonic,
            ..Default::default()
        };
        group.bench_function(format!("{name}, harmonic, cut, packed"), |b| {
            b.iter(|| {
                let outcome =
                    pipeline::compute(&mesh, &topology, &settings, &Progress::none()).unwrap();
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
    let mesh = fixtures::shared_mesh("armadillo.obj");
    let topology = Topology::build(&mesh);
    let outcome =
        pipeline::compute(&mesh, &topology, &Settings::default(), &Progress::none()).unwrap();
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
            let views = [(Viewport::whole(&target), view)];
            draw_and_wait(&headless, &target, &views, &gpu_mesh, &style)
        })
    });
    group.bench_function("armadillo vertex buffer build (CPU)", |b| {
        b.iter(|| heatmap_vertices(&mesh, &topology, &outcome))
    });
    group.finish();
}

/// Draws `views` into `target` and waits for the GPU to finish.
fn draw_and_wait(
    headless: &Headless,
    target: &Target,
    views: &[(Viewport, View)],
    mesh: &GpuMesh,
    style: &Style,
) {
    let mut encoder = headless.device.create_command_encoder(&Default::default());
    for (i, &(viewport, view)) in views.iter().enumerate() {
        headless.renderer.draw(
            &headless.device,
            &mut encoder,
            target,
            viewport,
            i == 0,
            mesh,
            &view,
            style,
        );
    }
    submit_and_wait(headless, encoder);
}

fn submit_and_wait(headless: &Headless, encoder: wgpu::CommandEncoder) {
    let submission = headless.queue.submit([encoder.finish()]);
    headless
        .device
        .poll(wgpu::PollType::Wait {
            submission_index: Some(submission),
            timeout: None,
        })
        .unwrap();
}

/// One frame of both views (3D and UV) of armadillo subdivided twice (1,383,712 faces, 4.15M
/// corners in several vertex buffers): issue 14 asks for frames within 100 ms on the
/// software renderer.
fn frame_large(c: &mut Criterion) {
    let Ok(headless) = Headless::new() else {
        eprintln!("no graphics adapter: frame bench skipped");
        return;
    };
    let once = fixtures::subdivided(&fixtures::shared_mesh("armadillo.obj"));
    let mesh = fixtures::subdivided(&once);
    let topology = Topology::build(&mesh);
    let outcome =
        pipeline::compute(&mesh, &topology, &Settings::default(), &Progress::none()).unwrap();
    let vertices = heatmap_vertices(&mesh, &topology, &outcome);
    let gpu_mesh = GpuMesh::new(&headless.device, &vertices);
    let target = Target::new(&headless.device, 1280, 800);
    let (min, max) = mesh.bounding_box().unwrap();
    let surface = View::Surface(OrbitCamera::framing(min.as_vec3(), max.as_vec3()));
    let (left, right) = (
        Viewport {
            x: 0,
            y: 0,
            width: 640,
            height: 800,
        },
        Viewport {
            x: 640,
            y: 0,
            width: 640,
            height: 800,
        },
    );
    let (lo, hi) = outcome.layout.uv_bounds();
    let uv = View::Uv(UvCamera::framing(lo, hi, right.aspect()));
    let style = Style {
        shading: Shading::Heatmap,
        ..Default::default()
    };
    let mut group = c.benchmark_group(format!("frame on {}", headless.adapter_info));
    group.sample_size(10);
    group.bench_function(
        "armadillo subdivided twice, 1.38M faces, 3D + UV, 1280x800",
        |b| {
            b.iter(|| {
                let views = [(left, surface), (right, uv)];
                draw_and_wait(&headless, &target, &views, &gpu_mesh, &style)
            })
        },
    );
    // What the editor draws instead: the coarse stand-in while a view changes, then the full
    // mesh a part per frame (app::viewport).
    let coarse_vertices =
        coarse::coarse_vertices(&vertices, &mesh.triangles, &outcome.layout.face_chart);
    eprintln!("coarse stand-in: {} faces", coarse_vertices.len() / 3);
    let coarse_mesh = GpuMesh::new(&headless.device, &coarse_vertices);
    let view_target = Target::new(&headless.device, 640, 800);
    let whole = Viewport::whole(&view_target);
    group.bench_function("coarse stand-in built, 1.38M faces", |b| {
        b.iter(|| coarse::coarse_vertices(&vertices, &mesh.triangles, &outcome.layout.face_chart))
    });
    let mut yaw = 0.0;
    group.bench_function("3D view while the camera turns: coarse, 640x800", |b| {
        b.iter(|| {
            let View::Surface(mut camera) = surface else {
                unreachable!()
            };
            yaw += 0.05;
            camera.yaw += yaw;
            let views = [(whole, View::Surface(camera))];
            draw_and_wait(&headless, &view_target, &views, &coarse_mesh, &style)
        })
    });
    group.bench_function("UV view while it pans: coarse, 640x800", |b| {
        b.iter(|| {
            let views = [(whole, uv)];
            draw_and_wait(&headless, &view_target, &views, &coarse_mesh, &style)
        })
    });
    let mut part = 0;
    // As many as app::viewport::REFINE_FACES_PER_FRAME.
    group.bench_function("one part of the full mesh, 150k faces, 3D, 640x800", |b| {
        b.iter(|| {
            let faces = gpu_mesh.face_count();
            let start = (part * 150_000) % faces;
            part += 1;
            let mut encoder = headless.device.create_command_encoder(&Default::default());
            headless.renderer.draw_part(
                &headless.device,
                &mut encoder,
                &view_target,
                &gpu_mesh,
                start..(start + 150_000).min(faces),
                start > 0,
                &surface,
                &style,
            );
            submit_and_wait(&headless, encoder);
        })
    });
    group.finish();
}

/// The teaching views on a 102,080-face sphere cap (LSCM, heatmap, both views 640×800 each),
/// drawn as the editor draws them (`render::marks`): the mesh once into each view's base,
/// Tissot's indicatrices over a copy of it, and the marks (the histogram brush, the hovered
/// face) over that into the texture shown. Timed: a brush changed (faces found, bits
/// uploaded, both views marked), Tissot's 300 indicatrices remade (built, uploaded, drawn over
/// the bases, both views marked), a hover moved to another face, and the mesh drawn again
/// (when the layout or a camera changes).
/// Issue 12 asks for a frame within 33 ms on the software renderer.
fn teaching_frame(c: &mut Criterion) {
    use uvlab::distortion::histogram::Histogram;
    use uvlab::distortion::tissot::TissotOptions;
    use uvlab::render::marks::{FaceBits, Marks};
    use uvlab::render::tissot_geometry;
    let Ok(headless) = Headless::new() else {
        eprintln!("no graphics adapter: teaching frame bench skipped");
        return;
    };
    let device = &headless.device;
    let mesh = fixtures::sphere_cap(160, 320, 70.0);
    let topology = Topology::build(&mesh);
    let settings = Settings {
        method: Method::Lscm,
        ..Default::default()
    };
    let outcome = pipeline::compute(&mesh, &topology, &settings, &Progress::none()).unwrap();
    let vertices = heatmap_vertices(&mesh, &topology, &outcome);
    let gpu_mesh = GpuMesh::new(device, &vertices);
    let (min, max) = mesh.bounding_box().unwrap();
    let surface = View::Surface(OrbitCamera::framing(min.as_vec3(), max.as_vec3()));
    let (lo, hi) = outcome.layout.uv_bounds();
    let uv = View::Uv(UvCamera::framing(lo, hi, 640.0 / 800.0));
    // Per view: its base, the base with the overlay, the texture shown, and what it shows.
    let views = [surface, uv].map(|view| {
        let targets = [0, 1, 2].map(|_| Target::new(device, 640, 800));
        (targets, view)
    });
    let measure = Measure::ConformalRatio;
    let values = scene::face_values(&outcome.maps, measure);
    let areas: Vec<f64> = outcome.maps.iter().map(|m| m.area).collect();
    let scale = scene::HeatScale::new(measure, &values, &areas, HeatRange::Auto);
    let histogram = Histogram::new(&values, &areas, scale.low, scale.high, 40, scale.is_log());
    let options = TissotOptions::default();
    let tissot_meshes = || {
        tissot_geometry::for_outcome(&mesh, &outcome, measure, HeatRange::Auto, options)
            .map(|v| GpuMesh::new(device, &v))
    };
    let tissot = tissot_meshes();
    let style = Style {
        shading: Shading::Heatmap,
        ..Default::default()
    };
    let draw_bases = || {
        let mut encoder = device.create_command_encoder(&Default::default());
        for ([base, _, _], view) in &views {
            let whole = Viewport::whole(base);
            headless.renderer.draw(
                device,
                &mut encoder,
                base,
                whole,
                true,
                &gpu_mesh,
                view,
                &style,
            );
        }
        submit_and_wait(&headless, encoder);
    };
    let overlay = |tissot: &[GpuMesh; 2]| {
        let mut encoder = device.create_command_encoder(&Default::default());
        for (([base, over, _], view), overlay) in views.iter().zip([&tissot[1], &tissot[0]]) {
            headless
                .renderer
                .overlay_onto(device, &mut encoder, base, over, overlay, view);
        }
        submit_and_wait(&headless, encoder);
    };
    let mark = |brushed: Option<&FaceBits>, highlight: Option<u32>| {
        let mut encoder = device.create_command_encoder(&Default::default());
        for ([_, over, shown], _) in &views {
            let marks = Marks { brushed, highlight };
            headless
                .renderer
                .composite(device, &mut encoder, over, shown, &marks);
        }
        submit_and_wait(&headless, encoder);
    };
    draw_bases();
    overlay(&tissot);
    let brushed_bits = |first: usize| -> Vec<bool> {
        let mut on = vec![false; values.len()];
        for f in histogram.faces_in(&values, first, 41) {
            on[f as usize] = true;
        }
        on
    };
    let mut bits = FaceBits::new(device, &brushed_bits(30));
    let mut group = c.benchmark_group(format!("teaching views on {}", headless.adapter_info));
    group.sample_size(20);
    let mut first = 20;
    group.bench_function(
        "brush changed to frame, 102k faces, 3D + UV with Tissot",
        |b| {
            b.iter(|| {
                first = 20 + (first + 3) % 15;
                bits.update(device, &headless.queue, &brushed_bits(first));
                mark(Some(&bits), None);
            })
        },
    );
    group.bench_function("Tissot remade to frame, 300 ellipses, 102k faces", |b| {
        b.iter(|| {
            overlay(&tissot_meshes());
            mark(Some(&bits), None);
        })
    });
    let mut face = 0;
    group.bench_function("hovered face changed to frame, 102k faces", |b| {
        b.iter(|| {
            face = (face + 7919) % values.len() as u32;
            mark(Some(&bits), Some(face))
        })
    });
    group.bench_function(
        "mesh drawn again, both views with their marks, 102k faces (baseline)",
        |b| {
            b.iter(|| {
                draw_bases();
                overlay(&tissot);
                mark(Some(&bits), None);
            })
        },
    );
    group.bench_function(
        "Tissot's geometry built (CPU): faces sampled, 300 ellipses",
        |b| {
            b.iter(|| {
                tissot_geometry::for_outcome(&mesh, &outcome, measure, HeatRange::Auto, options)
            })
        },
    );
    group.bench_function("brush changed: faces found, bits uploaded (CPU)", |b| {
        b.iter(|| bits.update(device, &headless.queue, &brushed_bits(30)))
    });
    group.bench_function("histogram of the measure, 102k faces (CPU)", |b| {
        b.iter(|| Histogram::new(&values, &areas, scale.low, scale.high, 40, scale.is_log()))
    });
    group.finish();
}

/// Picking on 86k faces: the BVH build (once per mesh or layout) and one ray (per pointer move).
fn picking(c: &mut Criterion) {
    use uvlab::mesh::bvh::TriangleBvh;
    let mesh = fixtures::shared_mesh("armadillo.obj");
    let mut group = c.benchmark_group("picking, armadillo 86k faces");
    group.bench_function("BVH build", |b| b.iter(|| TriangleBvh::from_mesh(&mesh)));
    let bvh = TriangleBvh::from_mesh(&mesh);
    let (min, max) = mesh.bounding_box().unwrap();
    let camera = OrbitCamera::framing(min.as_vec3(), max.as_vec3());
    // Rays through a 16 × 16 grid of pixels of a 1280 × 800 view, cycled.
    let rays: Vec<_> = (0..256)
        .map(|k| {
            let (x, y) = ((k % 16) as f32 * 80.0 + 40.0, (k / 16) as f32 * 50.0 + 25.0);
            let (o, d) = camera.ray(x, y, 1280.0, 800.0);
            (o.as_dvec3(), d.as_dvec3())
        })
        .collect();
    let mut next = 0;
    group.bench_function("one ray", |b| {
        b.iter(|| {
            next = (next + 1) % rays.len();
            bvh.ray_hit(rays[next].0, rays[next].1)
        })
    });
    group.finish();
}

/// One frame of a pin drag on the armadillo cut open (one 86k-face chart): the
/// back-substitution, and the vertex buffer rebuilt for the new UVs.
fn pin_drag_frame(c: &mut Criterion) {
    use glam::DVec2;
    use uvlab::param::lscm::{LscmOrdering, LscmSolver};
    let (mesh, topology) = fixtures::armadillo_cut();
    let boundary = &topology.boundary_loops[0];
    let pins = [boundary[0], boundary[boundary.len() / 2]];
    let solver = LscmSolver::new(&mesh, &topology, &pins, LscmOrdering::default()).unwrap();
    let mut group = c.benchmark_group("pin drag, armadillo cut 86k faces");
    group.sample_size(20);
    let mut step = 0.0;
    group.bench_function("back-substitution", |b| {
        b.iter(|| {
            step += 1e-3;
            solver.solve(&[DVec2::ZERO, DVec2::new(1.0 + step, 0.2)])
        })
    });
    let uvs = solver.solve(&[DVec2::ZERO, DVec2::new(1.0, 0.2)]);
    let layout = uvlab::mesh::UvLayout::single_chart(&mesh, &uvs);
    let colors = vec![[0.5f32; 3]; mesh.face_count()];
    let marks = FaceMarks::default();
    // What the app does each frame of a drag: solve, write the chart's corner UVs into the
    // layout and into the kept vertices (the buffer upload is the GPU's, not measured here).
    let mut vertices = scene::build_vertices(&mesh, &topology, &layout, &colors, &marks);
    let mut layout = layout.clone();
    group.bench_function("back-substitution + corner UVs + vertex UVs", |b| {
        b.iter(|| {
            step += 1e-3;
            let uvs = solver.solve(&[DVec2::ZERO, DVec2::new(1.0 + step, 0.2)]);
            for (f, t) in mesh.triangles.iter().enumerate() {
                for k in 0..3 {
                    let uv = uvs[t[k] as usize];
                    layout.corner_uvs[3 * f + k] = uv;
                    vertices[3 * f + k].uv = uv.as_vec2().to_array();
                }
            }
        })
    });
    group.finish();
}

criterion_group!(
    benches,
    method_change,
    frame,
    frame_large,
    teaching_frame,
    picking,
    pin_drag_frame
);
criterion_main!(benches);
