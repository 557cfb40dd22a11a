//! Packing bench: 1,000 charts of varied size and shape into the unit square (issue target:
//! under 100 ms).

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{DVec2, DVec3};
use uvlab::mesh::{TriMesh, UvLayout};
use uvlab::pack::{PackOptions, pack};

/// Deterministic pseudo-random numbers in [0, 1) (a 64-bit LCG; no seeding from the clock).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `count` flat charts, each a 4×4 grid of quads bent into an arc, stretched and turned at
/// random, with areas spread over two orders of magnitude. 3D and UV coincide up to a turn.
fn synthetic_charts(count: usize) -> (TriMesh, UvLayout) {
    let mut rng = Lcg(7);
    let mut mesh = TriMesh::default();
    let mut corner_uvs = Vec::new();
    let mut face_chart = Vec::new();
    let n = 4;
    for chart in 0..count {
        let size = 0.1 + rng.next() * rng.next() * 1.5;
        let aspect = 0.3 + rng.next() * 2.5;
        let bend = rng.next() * 1.5;
        let angle = rng.next() * std::f64::consts::TAU;
        let (sin, cos) = angle.sin_cos();
        let base = mesh.positions.len() as u32;
        let mut uvs = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                let (s, t) = (i as f64 / n as f64, j as f64 / n as f64);
                // Bending along an arc makes the outline non-convex, as real charts are.
                let p = DVec2::new(
                    s * size * aspect,
                    t * size + bend * size * (s - 0.5).powi(2),
                );
                let turned = DVec2::new(cos * p.x - sin * p.y, sin * p.x + cos * p.y);
                mesh.positions.push(DVec3::new(p.x, p.y, chart as f64));
                uvs.push(turned);
            }
        }
        for j in 0..n {
            for i in 0..n {
                let v = |i: usize, j: usize| base + (j * (n + 1) + i) as u32;
                for tri in [
                    [v(i, j), v(i + 1, j), v(i + 1, j + 1)],
                    [v(i, j), v(i + 1, j + 1), v(i, j + 1)],
                ] {
                    mesh.triangles.push(tri);
                    corner_uvs.extend(tri.map(|w| uvs[(w - base) as usize]));
                    face_chart.push(chart as u32);
                }
            }
        }
    }
    let layout = UvLayout {
        corner_uvs,
        face_chart,
        chart_count: count,
    };
    (mesh, layout)
}

fn packing(c: &mut Criterion) {
    let (mesh, layout) = synthetic_charts(1000);
    let mut group = c.benchmark_group("pack");
    group.sample_size(10);
    group.bench_function("1000 synthetic charts, 1024² texture", |b| {
        b.iter(|| {
            let mut packed = layout.clone();
            pack(&mesh, &mut packed, PackOptions::default())
        })
    });
    let mut packed = layout.clone();
    let report = pack(&mesh, &mut packed, PackOptions::default());
    eprintln!(
        "1000 synthetic charts: utilization {:.3}",
        report.utilization
    );
    group.finish();
}

criterion_group!(benches, packing);
criterion_main!(benches);
