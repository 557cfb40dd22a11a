//! A bounding volume hierarchy over triangles, for picking: the first triangle a ray hits.
//!
//! Built top-down by splitting each node's triangles at the median centroid along the longest
//! axis of the centroids' box (leaves of up to four triangles); queried front to back with the
//! slab test (Kay and Kajiya 1986) and Möller–Trumbore ray–triangle intersection (1997). The
//! same tree serves the UV view, with the UV triangles at z = 0 and a ray straight down.

use glam::{DVec2, DVec3};

use super::{TriMesh, UvLayout};

const LEAF_SIZE: usize = 4;

#[derive(Clone, Copy, Debug)]
struct Node {
    lo: DVec3,
    hi: DVec3,
    /// Leaf: first index into `order` and count; inner: first child (the second follows it).
    start: u32,
    count: u32,
}

/// A ray hit: the face, the distance along the ray and the barycentric coordinates of the
/// hit point (weights of the face's three corners).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub face: u32,
    pub t: f64,
    pub barycentric: [f64; 3],
}

#[derive(Clone, Debug, Default)]
pub struct TriangleBvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
    triangles: Vec<[DVec3; 3]>,
}

impl TriangleBvh {
    /// The tree over `triangles`; face `i` is `triangles[i]`.
    pub fn new(triangles: Vec<[DVec3; 3]>) -> Self {
        let mut bvh = Self {
            nodes: Vec::new(),
            order: (0..triangles.len() as u32).collect(),
            triangles,
        };
        if !bvh.triangles.is_empty() {
            let centroids: Vec<DVec3> = bvh
                .triangles
                .iter()
                .map(|t| (t[0] + t[1] + t[2]) / 3.0)
                .collect();
            bvh.nodes.push(Node {
                lo: DVec3::ZERO,
                hi: DVec3::ZERO,
                start: 0,
                count: 0,
            });
            bvh.build(0, 0, bvh.triangles.len(), &centroids);
        }
        bvh
    }

    /// The mesh's triangles in 3D.
    pub fn from_mesh(mesh: &TriMesh) -> Self {
        Self::new(
            mesh.triangles
                .iter()
                .map(|t| t.map(|v| mesh.positions[v as usize]))
                .collect(),
        )
    }

    /// The layout's UV triangles, at z = 0.
    pub fn from_layout(layout: &UvLayout) -> Self {
        Self::new(
            layout
                .corner_uvs
                .chunks_exact(3)
                .map(|c| [c[0], c[1], c[2]].map(|uv| uv.extend(0.0)))
                .collect(),
        )
    }

    fn build(&mut self, node: usize, start: usize, end: usize, centroids: &[DVec3]) {
        let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
        let (mut clo, mut chi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
        for &f in &self.order[start..end] {
            for p in self.triangles[f as usize] {
                lo = lo.min(p);
                hi = hi.max(p);
            }
            clo = clo.min(centroids[f as usize]);
            chi = chi.max(centroids[f as usize]);
        }
        self.nodes[node].lo = lo;
        self.nodes[node].hi = hi;
        let extent = chi - clo;
        if end - start <= LEAF_SIZE || extent.max_element() <= 0.0 {
            self.nodes[node].start = start as u32;
            self.nodes[node].count = (end - start) as u32;
            return;
        }
        let axis = if extent.x >= extent.y && extent.x >= extent.z {
            0
        } else if extent.y >= extent.z {
            1
        } else {
            2
        };
        let mid = (start + end) / 2;
        // Ties by face index keep the tree (and so the hit among equals) deterministic.
        self.order[start..end].select_nth_unstable_by(mid - start, |&a, &b| {
            centroids[a as usize][axis]
                .total_cmp(&centroids[b as usize][axis])
                .then(a.cmp(&b))
        });
        let first_child = self.nodes.len();
        let empty = Node {
            lo: DVec3::ZERO,
            hi: DVec3::ZERO,
            start: 0,
            count: 0,
        };
        self.nodes.push(empty);
        self.nodes.push(empty);
        self.nodes[node].start = first_child as u32;
        self.nodes[node].count = 0;
        self.build(first_child, start, mid, centroids);
        self.build(first_child + 1, mid, end, centroids);
    }

    /// The nearest hit along the ray (`t > 0`); among hits at the same distance, the highest
    /// face index (the one drawn last).
    pub fn ray_hit(&self, origin: DVec3, direction: DVec3) -> Option<Hit> {
        if self.nodes.is_empty() {
            return None;
        }
        let inverse = direction.recip();
        let mut best: Option<Hit> = None;
        let mut stack = vec![0usize];
        while let Some(n) = stack.pop() {
            let node = self.nodes[n];
            let Some(entry) = slab(node.lo, node.hi, origin, inverse) else {
                continue;
            };
            if best.is_some_and(|b| entry > b.t) {
                continue;
            }
            if node.count > 0 {
                let range = node.start as usize..(node.start + node.count) as usize;
                for &f in &self.order[range] {
                    if let Some((t, barycentric)) =
                        intersect(&self.triangles[f as usize], origin, direction)
                    {
                        let better = best.is_none_or(|b| t < b.t || (t == b.t && f > b.face));
                        if better {
                            best = Some(Hit {
                                face: f,
                                t,
                                barycentric,
                            });
                        }
                    }
                }
            } else {
                stack.push(node.start as usize);
                stack.push(node.start as usize + 1);
            }
        }
        best
    }

    /// The UV triangle under `uv` (a tree built by [`Self::from_layout`]).
    pub fn uv_hit(&self, uv: DVec2) -> Option<Hit> {
        self.ray_hit(uv.extend(1.0), DVec3::NEG_Z)
    }
}

/// Entry distance of the ray into the box, if it meets it in front of the origin.
fn slab(lo: DVec3, hi: DVec3, origin: DVec3, inverse: DVec3) -> Option<f64> {
    let t0 = (lo - origin) * inverse;
    let t1 = (hi - origin) * inverse;
    // NaN (a zero direction component on the box's plane) counts as inside that slab.
    let near = t0.min(t1);
    let far = t0.max(t1);
    let entry = near.x.max(near.y).max(near.z).max(0.0);
    let exit = far.x.min(far.y).min(far.z);
    (entry <= exit || exit.is_nan()).then_some(entry)
}

/// Möller–Trumbore: distance and barycentric coordinates, both sides of the triangle.
fn intersect(t: &[DVec3; 3], origin: DVec3, direction: DVec3) -> Option<(f64, [f64; 3])> {
    let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
    let p = direction.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return None;
    }
    let s = origin - t[0];
    let u = s.dot(p) / det;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = direction.dot(q) / det;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let distance = e2.dot(q) / det;
    (distance > 0.0).then_some((distance, [1.0 - u - v, u, v]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid of `n` × `n` unit squares in the z = 0 plane, two triangles each.
    fn grid(n: usize) -> Vec<[DVec3; 3]> {
        let mut triangles = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let p = |a: usize, b: usize| DVec3::new(a as f64, b as f64, 0.0);
                triangles.push([p(i, j), p(i + 1, j), p(i + 1, j + 1)]);
                triangles.push([p(i, j), p(i + 1, j + 1), p(i, j + 1)]);
            }
        }
        triangles
    }

    #[test]
    fn agrees_with_brute_force() {
        let triangles = grid(20);
        let bvh = TriangleBvh::new(triangles.clone());
        for k in 0..200 {
            let x = (k as f64 * 0.618_034).fract() * 22.0 - 1.0;
            let y = (k as f64 * 0.414_213).fract() * 22.0 - 1.0;
            let origin = DVec3::new(x, y, 5.0);
            let direction = DVec3::new(0.01, -0.02, -1.0);
            let brute = triangles
                .iter()
                .enumerate()
                .filter_map(|(f, t)| intersect(t, origin, direction).map(|h| (h.0, f as u32)))
                .min_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
            let fast = bvh.ray_hit(origin, direction).map(|h| (h.t, h.face));
            assert_eq!(fast, brute, "ray {k}");
        }
    }

    #[test]
    fn barycentric_weights_reconstruct_the_point() {
        let bvh = TriangleBvh::new(grid(3));
        let hit = bvh.uv_hit(DVec2::new(1.3, 2.6)).unwrap();
        let t = grid(3)[hit.face as usize];
        let p = t[0] * hit.barycentric[0] + t[1] * hit.barycentric[1] + t[2] * hit.barycentric[2];
        assert!((p.truncate() - DVec2::new(1.3, 2.6)).length() < 1e-12);
        assert!(bvh.uv_hit(DVec2::new(-0.5, 1.0)).is_none());
    }
}
