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

/// The utilization no packer can pass with `options`' margins, whatever the charts' shapes:
/// charts a margin apart keep disjoint their neighbourhoods of radius `r` = margin / 2, which
/// must fit in the square. A chart of area A and outline P at scale s has a neighbourhood of
/// at least A s² + P s r: for a polygon it is A s² + P s r + r² (π + Σ (θ/2 − tan θ/2)) over
/// its reflex corners' turns θ (while r is below its features); on these charts that sum
/// is −0.31 at its lowest (a script over the same 1,000 outlines), so the r² term is
/// positive. The largest s meeting that gives Σ A s².
fn utilization_bound(mesh: &TriMesh, layout: &UvLayout, options: PackOptions) -> f64 {
    let r = 0.5 * options.margin_texels / options.texture_size as f64;
    let mut sides: Vec<([u32; 2], u32)> = Vec::new();
    let mut area = 0.0;
    for (f, t) in mesh.triangles.iter().enumerate() {
        let [a, b, c] = t.map(|v| mesh.positions[v as usize]);
        area += 0.5 * (b - a).cross(c - a).length();
        for k in 0..3 {
            let (u, v) = (t[k], t[(k + 1) % 3]);
            sides.push(([u.min(v), u.max(v)], layout.face_chart[f]));
        }
    }
    sides.sort_unstable();
    // A side on one face only is on its chart's outline.
    let mut outline = 0.0;
    for run in sides.chunk_by(|a, b| a == b) {
        if run.len() == 1 {
            let [u, v] = run[0].0;
            outline += mesh.positions[u as usize].distance(mesh.positions[v as usize]);
        }
    }
    // area s² + outline r s = 1.
    let (a, b) = (area, outline * r);
    let s = (-b + (b * b + 4.0 * a).sqrt()) / (2.0 * a);
    area * s * s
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
        "1000 synthetic charts: utilization {:.3}; no packer can pass {:.3} with these margins",
        report.utilization,
        utilization_bound(&mesh, &layout, PackOptions::default())
    );
    group.finish();
}

criterion_group!(benches, packing);
criterion_main!(benches);
