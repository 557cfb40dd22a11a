//! Global bijectivity: pairs of UV triangles whose interiors overlap.
//!
//! Broad phase: a bounding-volume hierarchy over the triangles' UV boxes, built by median
//! splits along the longest axis. Unlike a uniform grid it stays fast when triangle sizes span
//! orders of magnitude, as they do in a free-boundary map of a cut closed surface. Each
//! triangle queries the tree for boxes of higher-numbered triangles, so a pair is tested once.
//! Narrow phase: the separating axis test on the six edge normals, with a tolerance, so that
//! triangles that only touch along an edge or at a vertex do not count. Neighbours that share
//! an edge and have the same orientation lie on opposite sides of it and are skipped.
//! Degenerate UV triangles have no interior and are left out.

use glam::DVec2;

use crate::mesh::{TriMesh, UvLayout};

/// Overlap shorter than this fraction of the pair's size counts as touching.
const TOUCH_TOLERANCE: f64 = 1e-9;
const LEAF_SIZE: usize = 4;

#[derive(Clone, Copy)]
struct Node {
    lo: DVec2,
    hi: DVec2,
    /// Leaf: `start..start + count` in the item order; inner: children at `start` and
    /// `start + 1`, `count == 0`.
    start: u32,
    count: u32,
}

struct Hierarchy {
    nodes: Vec<Node>,
    items: Vec<u32>,
}

impl Hierarchy {
    fn build(boxes: &[(DVec2, DVec2)], items: Vec<u32>) -> Self {
        let mut this = Self {
            nodes: Vec::with_capacity(2 * items.len() / LEAF_SIZE + 1),
            items,
        };
        this.nodes.push(Node {
            lo: DVec2::ZERO,
            hi: DVec2::ZERO,
            start: 0,
            count: 0,
        });
        let len = this.items.len();
        this.split(boxes, 0, 0, len);
        this
    }

    fn split(&mut self, boxes: &[(DVec2, DVec2)], node: usize, start: usize, end: usize) {
        let (lo, hi) = self.items[start..end]
            .iter()
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), &f| {
                (lo.min(boxes[f as usize].0), hi.max(boxes[f as usize].1))
            });
        if end - start <= LEAF_SIZE {
            self.nodes[node] = Node {
                lo,
                hi,
                start: start as u32,
                count: (end - start) as u32,
            };
            return;
        }
        let axis = if hi.x - lo.x >= hi.y - lo.y { 0 } else { 1 };
        let centre = |f: &u32| {
            let (a, b) = boxes[*f as usize];
            a[axis] + b[axis]
        };
        let mid = (start + end) / 2;
        // Ties broken by index: the tree, and so the test order, is the same every run.
        self.items[start..end].select_nth_unstable_by(mid - start, |a, b| {
            centre(a).total_cmp(&centre(b)).then(a.cmp(b))
        });
        let first_child = self.nodes.len();
        self.nodes.push(Node {
            lo,
            hi,
            start: 0,
            count: 0,
        });
        self.nodes.push(Node {
            lo,
            hi,
            start: 0,
            count: 0,
        });
        self.nodes[node] = Node {
            lo,
            hi,
            start: first_child as u32,
            count: 0,
        };
        self.split(boxes, first_child, start, mid);
        self.split(boxes, first_child + 1, mid, end);
    }
}

/// The overlapping pairs `(a, b)`, `a < b`, sorted.
pub fn overlapping_pairs(mesh: &TriMesh, layout: &UvLayout) -> Vec<(u32, u32)> {
    let all: Vec<u32> = (0..mesh.face_count() as u32).collect();
    overlapping_pairs_among(mesh, layout, &all)
}

/// The overlapping pairs among the faces `faces` (sorted face ids) only.
pub fn overlapping_pairs_among(
    mesh: &TriMesh,
    layout: &UvLayout,
    faces: &[u32],
) -> Vec<(u32, u32)> {
    let face_count = mesh.face_count();
    let triangle = |f: usize| -> [DVec2; 3] { layout.face_uvs(crate::mesh::FaceId::from_index(f)) };
    let mut boxes: Vec<(DVec2, DVec2)> = Vec::with_capacity(face_count);
    let mut orientation = vec![0i8; face_count];
    let mut active = Vec::with_capacity(face_count);
    let mut considered = vec![false; face_count];
    for &f in faces {
        considered[f as usize] = true;
    }
    for f in 0..face_count {
        let [a, b, c] = triangle(f);
        let lo = a.min(b).min(c);
        let hi = a.max(b).max(c);
        boxes.push((lo, hi));
        let twice_area = (b - a).perp_dot(c - a);
        let size = (hi - lo).max_element();
        if considered[f] && twice_area.is_finite() && twice_area.abs() > 1e-12 * size * size {
            orientation[f] = twice_area.signum() as i8;
            active.push(f as u32);
        }
    }
    if active.len() < 2 {
        return Vec::new();
    }
    let tree = Hierarchy::build(&boxes, active.clone());
    let shares_edge_same_side = |a: usize, b: usize| -> bool {
        if orientation[a] != orientation[b] || layout.face_chart[a] != layout.face_chart[b] {
            return false;
        }
        // Two corners with the same vertex and the same UV make a shared edge in UV.
        let (ta, tb) = (mesh.triangles[a], mesh.triangles[b]);
        let shared = (0..3)
            .filter(|&i| {
                (0..3).any(|j| {
                    ta[i] == tb[j] && layout.corner_uvs[3 * a + i] == layout.corner_uvs[3 * b + j]
                })
            })
            .count();
        shared >= 2
    };

    let query = |queries: &mut dyn Iterator<Item = u32>| -> Vec<(u32, u32)> {
        let mut pairs = Vec::new();
        let mut stack = Vec::with_capacity(64);
        for a in queries {
            let (a_lo, a_hi) = boxes[a as usize];
            let ta = triangle(a as usize);
            stack.clear();
            stack.push(0u32);
            while let Some(n) = stack.pop() {
                let node = tree.nodes[n as usize];
                if node.lo.x > a_hi.x
                    || a_lo.x > node.hi.x
                    || node.lo.y > a_hi.y
                    || a_lo.y > node.hi.y
                {
                    continue;
                }
                if node.count == 0 {
                    stack.push(node.start);
                    stack.push(node.start + 1);
                    continue;
                }
                for &b in &tree.items[node.start as usize..(node.start + node.count) as usize] {
                    if b <= a {
                        continue;
                    }
                    let (b_lo, b_hi) = boxes[b as usize];
                    if b_lo.x > a_hi.x || a_lo.x > b_hi.x || b_lo.y > a_hi.y || a_lo.y > b_hi.y {
                        continue;
                    }
                    if shares_edge_same_side(a as usize, b as usize) {
                        continue;
                    }
                    if interiors_overlap(ta, triangle(b as usize)) {
                        pairs.push((a, b));
                    }
                }
            }
        }
        pairs
    };
    // Queries are independent; the result is sorted, so it is the same however they are split.
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, 8);
    // Interleaved, because low-numbered triangles have more partners above them.
    let mut pairs: Vec<(u32, u32)> = std::thread::scope(|scope| {
        let (active, query) = (&active, &query);
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                scope.spawn(move || query(&mut active.iter().copied().skip(t).step_by(threads)))
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("overlap query thread"))
            .collect()
    });
    pairs.sort_unstable();
    pairs
}

/// Separating axis test: the interiors overlap unless some edge normal separates the
/// triangles' projections (touching within tolerance counts as separated).
pub fn interiors_overlap(a: [DVec2; 3], b: [DVec2; 3]) -> bool {
    let size = a
        .iter()
        .chain(&b)
        .fold(0.0f64, |m, p| m.max((*p - a[0]).abs().max_element()));
    let tolerance = TOUCH_TOLERANCE * size.max(1e-300);
    for triangle in [&a, &b] {
        for k in 0..3 {
            let edge = triangle[(k + 1) % 3] - triangle[k];
            let length = edge.length();
            if length == 0.0 {
                continue;
            }
            let axis = edge.perp() / length;
            let project = |t: &[DVec2; 3]| {
                t.iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                        let d = axis.dot(*p);
                        (lo.min(d), hi.max(d))
                    })
            };
            let (a_lo, a_hi) = project(&a);
            let (b_lo, b_hi) = project(&b);
            if a_hi <= b_lo + tolerance || b_hi <= a_lo + tolerance {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(points: [(f64, f64); 3]) -> [DVec2; 3] {
        points.map(|(x, y)| DVec2::new(x, y))
    }

    #[test]
    fn touching_is_not_overlapping() {
        let a = t([(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]);
        let shares_edge = t([(1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
        let shares_vertex = t([(1.0, 0.0), (2.0, 0.0), (2.0, 1.0)]);
        let crossing = t([(0.2, 0.2), (1.0, 1.0), (0.1, 0.9)]);
        let inside = t([(0.1, 0.1), (0.3, 0.1), (0.1, 0.3)]);
        assert!(!interiors_overlap(a, shares_edge));
        assert!(!interiors_overlap(a, shares_vertex));
        assert!(interiors_overlap(a, crossing));
        assert!(interiors_overlap(a, inside));
        assert!(interiors_overlap(inside, a));
    }

    #[test]
    fn grid_finds_exactly_the_overlapping_pairs() {
        // A 20 × 20 grid of two-triangle squares, plus one triangle laid across squares 0 and 1.
        let n = 20;
        let mut corner_uvs = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let (x, y) = (i as f64, j as f64);
                corner_uvs.extend(t([(x, y), (x + 1.0, y), (x + 1.0, y + 1.0)]));
                corner_uvs.extend(t([(x, y), (x + 1.0, y + 1.0), (x, y + 1.0)]));
            }
        }
        corner_uvs.extend(t([(0.5, 0.1), (1.5, 0.1), (1.0, 0.3)]));
        let faces = corner_uvs.len() / 3;
        let mesh = TriMesh::new(vec![glam::DVec3::ZERO; 3], vec![[0, 1, 2]; faces]);
        let layout = UvLayout {
            corner_uvs,
            face_chart: vec![0; faces],
            chart_count: 1,
        };
        let pairs = overlapping_pairs(&mesh, &layout);
        let extra = (faces - 1) as u32;
        // The sliver lies in the lower triangle of square 0 (face 0) and crosses both triangles
        // of square 1 (faces 2 and 3), whose shared diagonal it straddles.
        assert_eq!(pairs, vec![(0, extra), (2, extra), (3, extra)]);
    }
}
