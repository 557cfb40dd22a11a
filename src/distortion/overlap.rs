//! Global bijectivity: pairs of UV triangles whose interiors overlap.
//!
//! Broad phase: a bounding-volume hierarchy over the triangles' UV boxes, built by median
//! splits along the longest axis. Unlike a uniform grid it stays fast when triangle sizes span
//! orders of magnitude, as they do in a free-boundary map of a cut closed surface. The tree
//! is descended against itself, node pair by node pair, so each pair of triangles whose boxes
//! meet is tested once, without a walk from the root per triangle.
//! Narrow phase, on compact records in the tree's order: neighbours that share an edge (same
//! orientation) or a corner (sectors apart there) are settled by exact cheap tests; the rest by
//! the separating axis test on the six edge normals, with a tolerance, so that triangles that
//! only touch along an edge or at a vertex do not count. Degenerate UV triangles have no
//! interior and are left out.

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
        // Each item with twice its box's centre beside it: the median splits compare centres
        // all the time, and reading them in place instead of by face number halves the build.
        let mut keyed: Vec<(DVec2, u32)> = items
            .iter()
            .map(|&f| (boxes[f as usize].0 + boxes[f as usize].1, f))
            .collect();
        let mut nodes = Vec::with_capacity(2 * items.len() / LEAF_SIZE + 1);
        nodes.push(Node {
            lo: DVec2::ZERO,
            hi: DVec2::ZERO,
            start: 0,
            count: 0,
        });
        let len = keyed.len();
        split(&mut nodes, boxes, &mut keyed, 0, 0, len);
        Self {
            nodes,
            items: keyed.into_iter().map(|(_, f)| f).collect(),
        }
    }
}

/// Makes `node` the subtree of `keyed[start..end]`: a leaf, or two children split at the
/// median centre along the longer side of its box.
fn split(
    nodes: &mut Vec<Node>,
    boxes: &[(DVec2, DVec2)],
    keyed: &mut [(DVec2, u32)],
    node: usize,
    start: usize,
    end: usize,
) {
    let (lo, hi) = keyed[start..end].iter().fold(
        (DVec2::INFINITY, DVec2::NEG_INFINITY),
        |(lo, hi), &(_, f)| (lo.min(boxes[f as usize].0), hi.max(boxes[f as usize].1)),
    );
    if end - start <= LEAF_SIZE {
        nodes[node] = Node {
            lo,
            hi,
            start: start as u32,
            count: (end - start) as u32,
        };
        return;
    }
    let axis = if hi.x - lo.x >= hi.y - lo.y { 0 } else { 1 };
    let mid = (start + end) / 2;
    // Ties broken by index: the tree, and so the test order, is the same every run.
    keyed[start..end].select_nth_unstable_by(mid - start, |a, b| {
        a.0[axis].total_cmp(&b.0[axis]).then(a.1.cmp(&b.1))
    });
    let first_child = nodes.len();
    let placeholder = Node {
        lo,
        hi,
        start: 0,
        count: 0,
    };
    nodes.push(placeholder);
    nodes.push(placeholder);
    nodes[node] = Node {
        start: first_child as u32,
        ..placeholder
    };
    split(nodes, boxes, keyed, first_child, start, mid);
    split(nodes, boxes, keyed, first_child + 1, mid, end);
}

/// A unit of the tree's descent against itself: the pairs within one node's subtree, or the
/// pairs between two nodes' subtrees.
#[derive(Clone, Copy, Debug)]
enum NodePair {
    Within(u32),
    Between(u32, u32),
}

impl Hierarchy {
    fn node(&self, n: u32) -> Node {
        self.nodes[n as usize]
    }

    fn leaf_items(&self, node: Node) -> &[u32] {
        &self.items[node.start as usize..(node.start + node.count) as usize]
    }

    fn boxes_meet(&self, a: u32, b: u32) -> bool {
        let (a, b) = (self.node(a), self.node(b));
        !(a.lo.x > b.hi.x || b.lo.x > a.hi.x || a.lo.y > b.hi.y || b.lo.y > a.hi.y)
    }

    /// Pushes the pairs `task` splits into and returns true, or returns false when `task` is
    /// made of leaves only.
    fn split_pair(&self, task: NodePair, mut push: impl FnMut(NodePair)) -> bool {
        match task {
            NodePair::Within(n) => {
                let node = self.node(n);
                if node.count > 0 {
                    return false;
                }
                let (left, right) = (node.start, node.start + 1);
                push(NodePair::Within(left));
                push(NodePair::Within(right));
                if self.boxes_meet(left, right) {
                    push(NodePair::Between(left, right));
                }
                true
            }
            NodePair::Between(a, b) => {
                let (node_a, node_b) = (self.node(a), self.node(b));
                if node_a.count > 0 && node_b.count > 0 {
                    return false;
                }
                // Split the inner node with the larger box (or the only inner one).
                let extent = |n: Node| (n.hi - n.lo).max_element();
                let split_a =
                    node_b.count > 0 || (node_a.count == 0 && extent(node_a) >= extent(node_b));
                let (inner, other) = if split_a { (node_a, b) } else { (node_b, a) };
                for child in [inner.start, inner.start + 1] {
                    if self.boxes_meet(child, other) {
                        push(NodePair::Between(child, other));
                    }
                }
                true
            }
        }
    }

    /// Splits `root` breadth first until there are at least `count` tasks (or only leaves).
    fn frontier(&self, root: NodePair, count: usize) -> Vec<NodePair> {
        let mut tasks = vec![root];
        loop {
            let mut next = Vec::with_capacity(3 * tasks.len());
            let mut split_any = false;
            for &task in &tasks {
                if self.split_pair(task, |t| next.push(t)) {
                    split_any = true;
                } else {
                    next.push(task);
                }
            }
            tasks = next;
            if !split_any || tasks.len() >= count {
                return tasks;
            }
        }
    }

    /// Calls `visit(a, b)` for every pair of distinct items in leaves whose boxes meet, below
    /// `task`, each pair once.
    fn descend(&self, task: NodePair, stack: &mut Vec<NodePair>, visit: &mut impl FnMut(u32, u32)) {
        stack.clear();
        stack.push(task);
        while let Some(task) = stack.pop() {
            if self.split_pair(task, |t| stack.push(t)) {
                continue;
            }
            match task {
                NodePair::Within(n) => {
                    let items = self.leaf_items(self.node(n));
                    for (i, &a) in items.iter().enumerate() {
                        for &b in &items[i + 1..] {
                            visit(a, b);
                        }
                    }
                }
                NodePair::Between(a, b) => {
                    let items_b = self.leaf_items(self.node(b));
                    for &a in self.leaf_items(self.node(a)) {
                        for &b in items_b {
                            visit(a, b);
                        }
                    }
                }
            }
        }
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
    let mut tree = Hierarchy::build(&boxes, active);
    // What the narrow phase reads, in the tree's order: the triangles of a leaf pair then lie
    // side by side in memory instead of wherever their face numbers put them.
    let records: Vec<Record> = tree
        .items
        .iter()
        .map(|&f| {
            let f = f as usize;
            Record {
                lo: boxes[f].0,
                hi: boxes[f].1,
                uv: triangle(f),
                vertices: mesh.triangles[f],
                chart: layout.face_chart[f],
                orientation: orientation[f],
                face: f as u32,
            }
        })
        .collect();
    for (k, item) in tree.items.iter_mut().enumerate() {
        *item = k as u32;
    }
    let candidate = |a: u32, b: u32, pairs: &mut Vec<(u32, u32)>| {
        let (a, b) = (&records[a as usize], &records[b as usize]);
        if b.lo.x > a.hi.x || a.lo.x > b.hi.x || b.lo.y > a.hi.y || a.lo.y > b.hi.y {
            return;
        }
        if !apart_as_neighbours(a, b) && interiors_overlap(a.uv, b.uv) {
            pairs.push((a.face.min(b.face), a.face.max(b.face)));
        }
    };
    let threads = crate::parallel::thread_count();
    let tasks = tree.frontier(NodePair::Within(0), 32 * threads);
    let mut pairs: Vec<(u32, u32)> = std::thread::scope(|scope| {
        let (tasks, tree, candidate) = (&tasks, &tree, &candidate);
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                scope.spawn(move || {
                    let mut pairs = Vec::new();
                    let mut stack = Vec::with_capacity(128);
                    // Interleaved: neighbouring tasks of the frontier tend to cost alike.
                    for &task in tasks.iter().skip(t).step_by(threads) {
                        tree.descend(task, &mut stack, &mut |a, b| candidate(a, b, &mut pairs));
                    }
                    pairs
                })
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

/// One triangle as the narrow phase reads it.
struct Record {
    lo: DVec2,
    hi: DVec2,
    uv: [DVec2; 3],
    vertices: [u32; 3],
    chart: u32,
    orientation: i8,
    face: u32,
}

/// Neighbours in UV (corners of one vertex at one UV) make most of the pairs whose boxes
/// meet. Two that share an edge and have the same orientation lie on opposite sides of it;
/// two that share a corner lie in angular sectors at it, and when the sectors are apart so are
/// the triangles. Both tests are exact, cheaper than the separating axis test, and never call
/// apart what it would call overlapping (a sector's side is one of its axes).
fn apart_as_neighbours(a: &Record, b: &Record) -> bool {
    let mut shared = 0;
    let mut corners = (0, 0);
    for i in 0..3 {
        for j in 0..3 {
            if a.vertices[i] == b.vertices[j] && a.uv[i] == b.uv[j] {
                shared += 1;
                corners = (i, j);
            }
        }
    }
    match shared {
        0 => false,
        1 => sectors_apart(
            corner_rays(&a.uv, corners.0, a.orientation),
            corner_rays(&b.uv, corners.1, b.orientation),
        ),
        _ => a.orientation == b.orientation && a.chart == b.chart,
    }
}

/// The rays from corner `k` of a UV triangle to its other two corners, in counter-clockwise
/// order (`orientation` is the triangle's, ±1).
fn corner_rays(triangle: &[DVec2; 3], k: usize, orientation: i8) -> (DVec2, DVec2) {
    let p = triangle[k];
    let (u, v) = (triangle[(k + 1) % 3] - p, triangle[(k + 2) % 3] - p);
    if orientation > 0 { (u, v) } else { (v, u) }
}

/// Whether two sectors at one point (each from its first ray counter-clockwise to its second,
/// narrower than a half turn) have no interior in common: then a line along one of the four
/// rays has one sector on each side.
fn sectors_apart(a: (DVec2, DVec2), b: (DVec2, DVec2)) -> bool {
    let right_of = |ray: DVec2, x: DVec2| ray.perp_dot(x) <= 0.0;
    let left_of = |ray: DVec2, x: DVec2| ray.perp_dot(x) >= 0.0;
    (right_of(a.0, b.0) && right_of(a.0, b.1))
        || (left_of(a.1, b.0) && left_of(a.1, b.1))
        || (right_of(b.0, a.0) && right_of(b.0, a.1))
        || (left_of(b.1, a.0) && left_of(b.1, a.1))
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
            let length_squared = edge.length_squared();
            if length_squared == 0.0 {
                continue;
            }
            // Projections on the edge's normal, not normalized (no square root): the gap
            // and the tolerance are both compared at the scale of the edge's length.
            let axis = edge.perp();
            let project = |t: &[DVec2; 3]| {
                t.iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                        let d = axis.dot(*p);
                        (lo.min(d), hi.max(d))
                    })
            };
            let (a_lo, a_hi) = project(&a);
            let (b_lo, b_hi) = project(&b);
            // Separated (or touching) when the gap is at least −tolerance · length.
            let gap = (b_lo - a_hi).max(a_lo - b_hi);
            if gap >= 0.0 || gap * gap <= tolerance * tolerance * length_squared {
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
