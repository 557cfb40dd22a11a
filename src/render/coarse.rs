//! A coarse stand-in for a large mesh, drawn while a view moves, so that a frame on a software
//! rasterizer stays within a tenth of a second: vertex clustering (Rossignac & Borrel 1993).
//!
//! A grid of cubes is laid over the surface, sized for about [`COARSE_FACES`] faces. The
//! corners of one chart in one cube (by the cube of their mesh vertex) merge into one vertex, at the mean of their positions and
//! UVs; a face whose corners fall into three different vertices survives, once, and keeps the
//! colour, flags and face number of the first face that made it. Charts are kept apart (a cube
//! on a seam holds one vertex per chart), so UVs stay continuous within each chart and the
//! pattern, the heatmap and the UV layout look as they do at full detail, only coarser.
//! Output depends only on the input, in its order: the same vertices every run.

use std::collections::{HashMap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};

use glam::DVec3;

use super::scene::Vertex;

/// Meshes with more faces than this are drawn coarse while a view moves.
pub const COARSE_ABOVE_FACES: usize = 200_000;
/// About how many faces the coarse mesh has.
pub const COARSE_FACES: usize = 60_000;

/// The coarse vertices (three per face) of `vertices` (three per face of `triangles`, whose
/// vertex numbers tell which corners are one point), with `face_chart` the chart of each face.
pub fn coarse_vertices(
    vertices: &[Vertex],
    triangles: &[[u32; 3]],
    face_chart: &[u32],
) -> Vec<Vertex> {
    let face_count = triangles.len().min(vertices.len() / 3);
    let position = |c: usize| DVec3::from(vertices[c].position.map(f64::from));
    let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    let mut area = 0.0;
    for f in 0..face_count {
        let [a, b, c] = [0, 1, 2].map(|k| position(3 * f + k));
        lo = lo.min(a).min(b).min(c);
        hi = hi.max(a).max(b).max(c);
        area += 0.5 * (b - a).cross(c - a).length();
    }
    if face_count == 0 || !area.is_finite() || area <= 0.0 {
        return vertices[..3 * face_count].to_vec();
    }
    // A surface of area A crosses about A / h² cubes of side h, and a mesh has about twice as
    // many faces as vertices.
    let side = (2.0 * area / COARSE_FACES as f64).sqrt();
    let cells = ((hi - lo) / side).ceil().max(DVec3::ONE);
    let cell_of = |p: DVec3| {
        let i = ((p - lo) / side).floor().clamp(DVec3::ZERO, cells - 1.0);
        (i.x as u64) | (i.y as u64) << 21 | (i.z as u64) << 42
    };

    // Each corner's coarse vertex: its cube and chart. The cube of a mesh vertex is looked up
    // once, and a cube's first chart has its vertex in a table: only cubes on a seam need the
    // map of further charts.
    let mut cube_number: FastMap<u64, u32> = FastMap::default();
    let mut cube_of_vertex: Vec<u32> = Vec::new();
    let mut first_chart: Vec<(u32, u32)> = Vec::new(); // per cube: (chart, coarse vertex)
    let mut further_charts: FastMap<(u32, u32), u32> = FastMap::default();
    let mut sums: Vec<(DVec3, glam::DVec2, u32)> = Vec::new();
    let mut corner_vertex = vec![0u32; 3 * face_count];
    for f in 0..face_count {
        let chart = face_chart.get(f).copied().unwrap_or(0);
        for k in 0..3 {
            let c = 3 * f + k;
            let p = position(c);
            let v = triangles[f][k] as usize;
            if v >= cube_of_vertex.len() {
                cube_of_vertex.resize(v + 1, u32::MAX);
            }
            if cube_of_vertex[v] == u32::MAX {
                let next = cube_number.len() as u32;
                cube_of_vertex[v] = *cube_number.entry(cell_of(p)).or_insert(next);
            }
            let cube = cube_of_vertex[v] as usize;
            if cube >= first_chart.len() {
                first_chart.resize(cube + 1, (u32::MAX, u32::MAX));
            }
            let next = sums.len() as u32;
            let coarse = match first_chart[cube] {
                (u32::MAX, _) => {
                    first_chart[cube] = (chart, next);
                    next
                }
                (first, vertex) if first == chart => vertex,
                _ => *further_charts.entry((cube as u32, chart)).or_insert(next),
            };
            if coarse == next {
                sums.push((DVec3::ZERO, glam::DVec2::ZERO, 0));
            }
            let uv = glam::DVec2::from(vertices[c].uv.map(f64::from));
            let sum = &mut sums[coarse as usize];
            *sum = (sum.0 + p, sum.1 + uv, sum.2 + 1);
            corner_vertex[c] = coarse;
        }
    }
    let means: Vec<(DVec3, glam::DVec2)> = sums
        .iter()
        .map(|&(p, uv, n)| (p / n as f64, uv / n as f64))
        .collect();

    let mut kept: FastSet<[u32; 3]> = FastSet::default();
    let mut out = Vec::new();
    for f in 0..face_count {
        let ids = [0, 1, 2].map(|k| corner_vertex[3 * f + k]);
        if ids[0] == ids[1] || ids[1] == ids[2] || ids[0] == ids[2] {
            continue;
        }
        let mut key = ids;
        key.sort_unstable();
        if !kept.insert(key) {
            continue;
        }
        let [a, b, c] = ids.map(|v| means[v as usize].0);
        let normal = (b - a)
            .cross(c - a)
            .normalize_or_zero()
            .as_vec3()
            .to_array();
        for (k, &v) in ids.iter().enumerate() {
            let (p, uv) = means[v as usize];
            out.push(Vertex {
                position: p.as_vec3().to_array(),
                uv: uv.as_vec2().to_array(),
                normal,
                ..vertices[3 * f + k]
            });
        }
    }
    out
}

/// A multiplicative hash: the keys are grid cells and small numbers, which need no defence
/// against chosen collisions, and SipHash would cost more than the clustering.
#[derive(Default)]
struct MultiplyHasher(u64);

impl Hasher for MultiplyHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }

    fn write_u32(&mut self, n: u32) {
        self.write_u64(n as u64);
    }

    fn write_u64(&mut self, n: u64) {
        self.0 = (self.0.rotate_left(5) ^ n).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
}

type FastMap<K, V> = HashMap<K, V, BuildHasherDefault<MultiplyHasher>>;
type FastSet<K> = HashSet<K, BuildHasherDefault<MultiplyHasher>>;

#[cfg(test)]
mod tests {
    use super::*;

    /// A flat grid of `n × n` squares in the unit square, UV = position, one chart.
    fn grid(n: usize) -> (Vec<Vertex>, Vec<[u32; 3]>) {
        let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
        let (mut vertices, mut triangles) = (Vec::new(), Vec::new());
        for j in 0..n {
            for i in 0..n {
                for tri in [
                    [(i, j), (i + 1, j), (i + 1, j + 1)],
                    [(i, j), (i + 1, j + 1), (i, j + 1)],
                ] {
                    triangles.push(tri.map(|(a, b)| id(a, b)));
                    for (a, b) in tri {
                        let (x, y) = (a as f32 / n as f32, b as f32 / n as f32);
                        vertices.push(Vertex {
                            position: [x, y, 0.0],
                            uv: [x, y],
                            ..Default::default()
                        });
                    }
                }
            }
        }
        (vertices, triangles)
    }

    #[test]
    fn a_large_grid_becomes_about_the_coarse_size_and_keeps_its_shape() {
        let (vertices, triangles) = grid(400); // 320,000 faces
        let coarse = coarse_vertices(&vertices, &triangles, &vec![0; triangles.len()]);
        let faces = coarse.len() / 3;
        assert!(
            (COARSE_FACES / 3..=2 * COARSE_FACES).contains(&faces),
            "{faces} faces"
        );
        // The same area (a flat square is clustered into a flat square, minus a rim of at most
        // one cube) and UV = position still.
        let area: f64 = coarse
            .chunks(3)
            .map(|t| {
                let [a, b, c] = [0, 1, 2].map(|k| DVec3::from(t[k].position.map(f64::from)));
                0.5 * (b - a).cross(c - a).length()
            })
            .sum();
        assert!((0.97..=1.0).contains(&area), "{area}");
        assert!(
            coarse
                .iter()
                .all(|v| (v.uv[0] - v.position[0]).abs() < 1e-6)
        );
        assert_eq!(
            coarse,
            coarse_vertices(&vertices, &triangles, &vec![0; triangles.len()])
        );
    }

    #[test]
    fn charts_are_never_merged() {
        let (vertices, triangles) = grid(400);
        // Two charts: the left and right halves, their UVs far apart.
        let chart: Vec<u32> = (0..triangles.len())
            .map(|f| (vertices[3 * f].position[0] >= 0.5) as u32)
            .collect();
        let shifted: Vec<Vertex> = vertices
            .iter()
            .enumerate()
            .map(|(c, v)| Vertex {
                uv: [v.uv[0] + 10.0 * chart[c / 3] as f32, v.uv[1]],
                ..*v
            })
            .collect();
        let coarse = coarse_vertices(&shifted, &triangles, &chart);
        // No face spans the two charts' UVs.
        for t in coarse.chunks(3) {
            let right = t.iter().filter(|v| v.uv[0] >= 5.0).count();
            assert!(right == 0 || right == 3);
        }
    }
}
