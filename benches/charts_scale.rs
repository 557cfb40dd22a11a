//! Charts mode at scale: `--seams charts --pack` on armadillo (86k faces), and on armadillo
//! subdivided once (346k) and twice (1.38M faces, the mesh of issue 14), through the pipeline
//! from a prepared mesh. It shows how the cost grows with the faces (issue 14's aim: 1.4M
//! faces in ≤ 30 s and ≤ 2 GB, growing no worse than n log n). The process's peak memory
//! (`VmHWM`) is printed at the end; it is the 1.38M mesh's.
//!
//! Slow: ten samples of the largest mesh take several minutes. Run one size with
//! `cargo bench --bench charts_scale -- 1383712`.

use criterion::{Criterion, criterion_group, criterion_main};
use uvlab::mesh::SurfaceWithAttributes;
use uvlab::unwrap::pipeline::{self, Progress};
use uvlab::unwrap::{SeamChoice, Settings};

fn peak_memory() -> String {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|status| {
            let line = status.lines().find(|l| l.starts_with("VmHWM"))?;
            Some(
                line.split_whitespace()
                    .skip(1)
                    .collect::<Vec<_>>()
                    .join(" "),
            )
        })
        .unwrap_or_else(|| "unknown".to_string())
}

fn charts_at_scale(c: &mut Criterion) {
    let settings = Settings {
        seams: SeamChoice::Charts(Default::default()),
        ..Default::default()
    };
    let mut group = c.benchmark_group("charts mode, armadillo subdivided");
    group.sample_size(10);
    let mut mesh = uvlab::fixtures::shared_mesh("armadillo.obj");
    for level in 0..3 {
        if level > 0 {
            mesh = uvlab::fixtures::subdivided(&mesh);
        }
        let surface = SurfaceWithAttributes {
            mesh: mesh.clone(),
            corner_uvs: None,
            corner_normals: None,
            warnings: Vec::new(),
        };
        let (surface, topology) = pipeline::prepare(surface);
        let faces = surface.mesh.face_count();
        group.bench_function(format!("{faces}"), |b| {
            b.iter(|| {
                pipeline::compute(&surface.mesh, &topology, &settings, &Progress::none())
                    .expect("armadillo unwraps in charts")
            })
        });
    }
    group.finish();
    eprintln!("peak memory (VmHWM): {}", peak_memory());
}

criterion_group!(benches, charts_at_scale);
criterion_main!(benches);
