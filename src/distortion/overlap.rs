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
/// Triangles closer than this fraction of their size count as near (see [`flood`]).
pub(super) const NEAR_RATIO: f64 = 1e-6;
const LEAF_SIZE: usize = 4;

#[derive(Clone, Copy)]
pub(super) struct Node {
    pub(super) lo: DVec2,
    pub(super) hi: DVec2,
    /// Leaf: `start..start + count` in the item order; inner: children at `start` and
    /// `start + 1`, `count == 0`.
    pub(super) start: u32,
    pub(super) count: u32,
}

/// A tree over the boxes of some items (triangles, or segments).
pub(super) struct Hierarchy {
    pub(super) nodes: Vec<Node>,
    /// The items in the leaves' order.
    pub(super) items: Vec<u32>,
}

impl Hierarchy {
    pub(super) fn build(boxes: &[(DVec2, DVec2)], items: Vec<u32>) -> Self {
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
pub(super) enum NodePair {
    Within(u32),
    Between(u32, u32),
}

impl Hierarchy {
    fn node(&self, n: u32) -> Node {
        self.nodes[n as usize]
    }

    /// The items of a leaf.
    pub(super) fn leaf(&self, node: Node) -> &[u32] {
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

    /// [`Hierarchy::descend`] from the root: every pair of items in leaves whose boxes meet.
    pub(super) fn descend_all(&self, stack: &mut Vec<NodePair>, visit: &mut impl FnMut(u32, u32)) {
        self.descend(NodePair::Within(0), stack, visit);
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
                    let items = self.leaf(self.node(n));
                    for (i, &a) in items.iter().enumerate() {
                        for &b in &items[i + 1..] {
                            visit(a, b);
                        }
                    }
                }
                NodePair::Between(a, b) => {
                    let items_b = self.leaf(self.node(b));
                    for &a in self.leaf(self.node(a)) {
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

/// Below this many triangles every pair whose boxes meet is tested: finding where overlaps
/// can start would cost more than it saves.
const SEARCH_FROM_SEEDS_MIN: usize = 2048;
/// Below this many triangles testing every pair runs on one thread.
const SMALL_QUERY: usize = 8192;
/// Searches from more seeds than this test every pair instead.
const SEED_LIMIT: usize = 512;

/// The overlapping pairs among the faces `faces` (sorted face ids) only.
pub fn overlapping_pairs_among(
    mesh: &TriMesh,
    layout: &UvLayout,
    faces: &[u32],
) -> Vec<(u32, u32)> {
    pairs_searched(mesh, layout, faces, SEARCH_FROM_SEEDS_MIN)
}

/// [`overlapping_pairs`] by testing every pair of triangles whose boxes meet: the reference the
/// search from seeds is checked against.
pub fn overlapping_pairs_testing_all(mesh: &TriMesh, layout: &UvLayout) -> Vec<(u32, u32)> {
    let all: Vec<u32> = (0..mesh.face_count() as u32).collect();
    pairs_searched(mesh, layout, &all, usize::MAX)
}

/// The overlapping pairs among `faces`, searched from seeds when there are at least
/// `seeds_from` triangles.
fn pairs_searched(
    mesh: &TriMesh,
    layout: &UvLayout,
    faces: &[u32],
    seeds_from: usize,
) -> Vec<(u32, u32)> {
    let records = records(mesh, layout, faces);
    if records.len() < 2 {
        return Vec::new();
    }
    if records.len() >= seeds_from {
        let seeds = super::overlap_regions::seeds(&records, mesh.vertex_count());
        if seeds.is_empty() {
            return Vec::new();
        }
        if seeds.len() <= SEED_LIMIT
            && let Some(pairs) = flood(&records, &seeds, 4 * SEED_LIMIT)
        {
            return pairs;
        }
    }
    all_pairs(records)
}

/// The triangles of `faces` with an interior in UV (degenerate ones have none), in face order.
fn records(mesh: &TriMesh, layout: &UvLayout, faces: &[u32]) -> Vec<Record> {
    faces
        .iter()
        .filter_map(|&f| {
            let uv = layout.face_uvs(crate::mesh::FaceId::from_index(f as usize));
            let [a, b, c] = uv;
            let (lo, hi) = (a.min(b).min(c), a.max(b).max(c));
            let twice_area = (b - a).perp_dot(c - a);
            let size = (hi - lo).max_element();
            (twice_area.is_finite() && twice_area.abs() > 1e-12 * size * size).then(|| Record {
                lo,
                hi,
                uv,
                vertices: mesh.triangles[f as usize],
                chart: layout.face_chart[f as usize],
                orientation: twice_area.signum() as i8,
                face: f,
            })
        })
        .collect()
}

/// Every overlapping pair that a chain of near pairs links to a seed: the search of
/// `overlap_regions`, from its seeds. Each triangle reached is tested against all whose boxes
/// meet its own, and every triangle near it (overlapping, touching or within a hair, and not
/// apart as a neighbour) is reached in turn, so that a region covered twice is followed to its
/// far end even where it narrows to nothing. `None` when more than `limit` are reached.
fn flood(records: &[Record], seeds: &[u32], limit: usize) -> Option<Vec<(u32, u32)>> {
    let boxes: Vec<(DVec2, DVec2)> = records.iter().map(|r| (r.lo, r.hi)).collect();
    let tree = Hierarchy::build(&boxes, (0..records.len() as u32).collect());
    let mut reached = vec![false; records.len()];
    let mut queue: Vec<u32> = seeds.to_vec();
    for &s in seeds {
        reached[s as usize] = true;
    }
    let mut pairs = Vec::new();
    let mut stack = Vec::new();
    let mut next = 0;
    while next < queue.len() {
        if queue.len() > limit {
            return None;
        }
        let a = queue[next] as usize;
        next += 1;
        let record = &records[a];
        let margin = NEAR_RATIO * (record.hi - record.lo).max_element();
        let (lo, hi) = (record.lo - margin, record.hi + margin);
        stack.clear();
        stack.push(0u32);
        while let Some(n) = stack.pop() {
            let node = tree.node(n);
            if node.lo.x > hi.x || lo.x > node.hi.x || node.lo.y > hi.y || lo.y > node.hi.y {
                continue;
            }
            if node.count == 0 {
                stack.push(node.start);
                stack.push(node.start + 1);
                continue;
            }
            for &b in tree.leaf(node) {
                let other = &records[b as usize];
                if b as usize == a || apart_as_neighbours(record, other) {
                    continue;
                }
                if !interiors_near(record.uv, other.uv) {
                    continue;
                }
                if interiors_overlap(record.uv, other.uv) {
                    let (x, y) = (record.face, other.face);
                    pairs.push((x.min(y), x.max(y)));
                }
                if !reached[b as usize] {
                    reached[b as usize] = true;
                    queue.push(b);
                }
            }
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    Some(pairs)
}

/// Every pair of triangles whose boxes meet, tested: the tree descended against itself on
/// all cores.
fn all_pairs(records: Vec<Record>) -> Vec<(u32, u32)> {
    if records.len() < 2 {
        return Vec::new();
    }
    let boxes: Vec<(DVec2, DVec2)> = records.iter().map(|r| (r.lo, r.hi)).collect();
    let mut tree = Hierarchy::build(&boxes, (0..records.len() as u32).collect());
    // What the narrow phase reads, in the tree's order: the triangles of a leaf pair then lie
    // side by side in memory instead of wherever their face numbers put them.
    let mut slots: Vec<Option<Record>> = records.into_iter().map(Some).collect();
    let records: Vec<Record> = tree
        .items
        .iter()
        .map(|&r| slots[r as usize].take().expect("each record once"))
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
    // A small query runs on the caller's thread: spawning would cost more than it saves (and
    // the caller may be one of many threads already, solving charts side by side).
    let threads = if records.len() < SMALL_QUERY {
        1
    } else {
        crate::parallel::thread_count()
    };
    if threads == 1 {
        let mut pairs = Vec::new();
        let mut stack = Vec::with_capacity(128);
        tree.descend(NodePair::Within(0), &mut stack, &mut |a, b| {
            candidate(a, b, &mut pairs)
        });
        pairs.sort_unstable();
        return pairs;
    }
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
pub(super) struct Record {
    pub(super) lo: DVec2,
    pub(super) hi: DVec2,
    pub(super) uv: [DVec2; 3],
    pub(super) vertices: [u32; 3],
    pub(super) chart: u32,
    /// ±1: the sign of the UV area.
    pub(super) orientation: i8,
    pub(super) face: u32,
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
    let tolerance = TOUCH_TOLERANCE * pair_size(&a, &b).max(1e-300);
    for triangle in [&a, &b] {
        for k in 0..3 {
            let edge = triangle[(k + 1) % 3] - triangle[k];
            let length_squared = edge.length_squared();
            if length_squared == 0.0 {
                continue;
            }
            // Projections on the edge's normal, not normalized (no square root): the gap
            // and the tolerance are both compared at the scale of the edge's length.
            let gap = gap_along(edge.perp(), &a, &b);
            // Separated (or touching) when the gap is at least −tolerance · length.
            if gap >= 0.0 || gap * gap <= tolerance * tolerance * length_squared {
                return false;
            }
        }
    }
    true
}

/// Whether two triangles overlap, touch or come within [`NEAR_RATIO`] of their size: unless
/// an edge normal separates them by more than that. Never false where [`interiors_overlap`] is
/// true.
fn interiors_near(a: [DVec2; 3], b: [DVec2; 3]) -> bool {
    let size = pair_size(&a, &b);
    for triangle in [&a, &b] {
        for k in 0..3 {
            let axis = (triangle[(k + 1) % 3] - triangle[k]).perp();
            let length = axis.length();
            if length > 0.0 && gap_along(axis, &a, &b) > NEAR_RATIO * size * length {
                return false;
            }
        }
    }
    true
}

/// The largest coordinate difference from `a`'s first corner: the pair's size, for tolerances.
fn pair_size(a: &[DVec2; 3], b: &[DVec2; 3]) -> f64 {
    a.iter()
        .chain(b)
        .fold(0.0f64, |m, p| m.max((*p - a[0]).abs().max_element()))
}

/// The gap between the two triangles' projections on `axis` (negative where they overlap),
/// at the scale of the axis's length.
fn gap_along(axis: DVec2, a: &[DVec2; 3], b: &[DVec2; 3]) -> f64 {
    let project = |t: &[DVec2; 3]| {
        t.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                let d = axis.dot(*p);
                (lo.min(d), hi.max(d))
            })
    };
    let (a_lo, a_hi) = project(a);
    let (b_lo, b_hi) = project(b);
    (b_lo - a_hi).max(a_lo - b_hi)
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

    /// A grid of `n × n` squares (two triangles each) as one chart, vertex `(i, j)` at
    /// `uv(i, j)`, its vertices numbered from `first_vertex`.
    fn grid(
        n: usize,
        first_vertex: u32,
        uv: impl Fn(usize, usize) -> DVec2,
    ) -> (Vec<[u32; 3]>, Vec<DVec2>) {
        let id = |i: usize, j: usize| first_vertex + (j * (n + 1) + i) as u32;
        let (mut triangles, mut corner_uvs) = (Vec::new(), Vec::new());
        for j in 0..n {
            for i in 0..n {
                for tri in [
                    [(i, j), (i + 1, j), (i + 1, j + 1)],
                    [(i, j), (i + 1, j + 1), (i, j + 1)],
                ] {
                    triangles.push(tri.map(|(a, b)| id(a, b)));
                    corner_uvs.extend(tri.map(|(a, b)| uv(a, b)));
                }
            }
        }
        (triangles, corner_uvs)
    }

    /// A layout of the given charts (triangles with their corner UVs).
    fn layout_of(charts: Vec<(Vec<[u32; 3]>, Vec<DVec2>)>) -> (TriMesh, UvLayout) {
        let (mut triangles, mut corner_uvs, mut face_chart) = (Vec::new(), Vec::new(), Vec::new());
        let chart_count = charts.len();
        for (c, (t, uv)) in charts.into_iter().enumerate() {
            face_chart.extend(std::iter::repeat_n(c as u32, t.len()));
            triangles.extend(t);
            corner_uvs.extend(uv);
        }
        let vertices = triangles
            .iter()
            .flatten()
            .max()
            .map_or(0, |&v| v as usize + 1);
        let mesh = TriMesh::new(vec![glam::DVec3::ZERO; vertices], triangles);
        let layout = UvLayout {
            corner_uvs,
            face_chart,
            chart_count,
        };
        (mesh, layout)
    }

    /// The search from seeds against testing every pair; returns (pairs, seed count).
    fn searched_as_all(mesh: &TriMesh, layout: &UvLayout) -> (Vec<(u32, u32)>, usize) {
        let all: Vec<u32> = (0..mesh.face_count() as u32).collect();
        let searched = pairs_searched(mesh, layout, &all, 0);
        let every = overlapping_pairs_testing_all(mesh, layout);
        assert_eq!(searched, every);
        let seeds =
            super::super::overlap_regions::seeds(&records(mesh, layout, &all), mesh.vertex_count());
        (every, seeds.len())
    }

    fn at(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn an_injective_grid_has_no_seeds() {
        let (mesh, layout) = layout_of(vec![grid(12, 0, |i, j| at(i as f64, j as f64))]);
        assert_eq!(searched_as_all(&mesh, &layout), (vec![], 0));
        // Mirrored (clockwise in UV), still injective.
        let (mesh, layout) = layout_of(vec![grid(12, 0, |i, j| at(-(i as f64), j as f64))]);
        assert_eq!(searched_as_all(&mesh, &layout), (vec![], 0));
    }

    #[test]
    fn a_chart_inside_another_is_found_without_crossing_edges() {
        let outer = grid(12, 0, |i, j| at(i as f64, j as f64));
        let inner = grid(3, 1000, |i, j| {
            at(4.1 + 0.5 * i as f64, 5.2 + 0.5 * j as f64)
        });
        let (mesh, layout) = layout_of(vec![outer, inner]);
        let (pairs, seeds) = searched_as_all(&mesh, &layout);
        assert!(pairs.len() > 18 && seeds > 0, "{} pairs", pairs.len());
        // The same inside a mirrored outer chart.
        let outer = grid(12, 0, |i, j| at(12.0 - i as f64, j as f64));
        let inner = grid(3, 1000, |i, j| {
            at(4.1 + 0.5 * i as f64, 5.2 + 0.5 * j as f64)
        });
        let (mesh, layout) = layout_of(vec![outer, inner]);
        assert!(!searched_as_all(&mesh, &layout).0.is_empty());
    }

    /// A ring of `n` squares around the origin, radii 2 to 3, its seam closed.
    fn ring(n: usize, turns: f64) -> (Vec<[u32; 3]>, Vec<DVec2>) {
        let (mut triangles, mut uv) = grid(n, 0, |i, j| {
            // Column n at exactly column 0's UV when the ring closes.
            let i = if turns == 1.0 { i % n } else { i };
            let angle = turns * std::f64::consts::TAU * i as f64 / n as f64;
            let radius = 2.0 + j as f64 / n as f64;
            at(radius * angle.cos(), radius * angle.sin())
        });
        // Only the first row of squares, radius 2 to 2 + 1/n; close the ring by numbering
        // column n as column 0 (same UVs for one full turn).
        triangles.truncate(2 * n);
        uv.truncate(6 * n);
        let wrap = |v: u32| {
            let (i, j) = (v as usize % (n + 1), v as usize / (n + 1));
            if i == n { (j * (n + 1)) as u32 } else { v }
        };
        if turns == 1.0 {
            for t in &mut triangles {
                *t = t.map(wrap);
            }
        }
        (triangles, uv)
    }

    #[test]
    fn a_chart_in_a_rings_hole_is_apart_and_one_on_the_ring_is_not() {
        let in_hole = grid(2, 5000, |i, j| {
            at(-0.5 + 0.5 * i as f64, -0.5 + 0.5 * j as f64)
        });
        let (mesh, layout) = layout_of(vec![ring(64, 1.0), in_hole]);
        assert_eq!(searched_as_all(&mesh, &layout), (vec![], 0));
        let on_ring = grid(2, 5000, |i, j| {
            at(1.98 + 0.01 * i as f64, -0.01 + 0.01 * j as f64)
        });
        let (mesh, layout) = layout_of(vec![ring(64, 1.0), on_ring]);
        assert!(!searched_as_all(&mesh, &layout).0.is_empty());
    }

    #[test]
    fn a_strip_wound_past_a_full_turn_overlaps_itself() {
        let (mesh, layout) = layout_of(vec![ring(64, 1.3)]);
        let (pairs, seeds) = searched_as_all(&mesh, &layout);
        assert!(!pairs.is_empty() && seeds > 0);
    }

    #[test]
    fn a_branch_point_is_a_seed() {
        // z ↦ z² on a grid centred on 0: the centre's fan goes around twice.
        let (mesh, layout) = layout_of(vec![grid(8, 0, |i, j| {
            let (x, y) = (i as f64 - 4.0, j as f64 - 4.0);
            at(x * x - y * y, 2.0 * x * y)
        })]);
        let (pairs, seeds) = searched_as_all(&mesh, &layout);
        assert!(!pairs.is_empty() && seeds > 0);
    }

    #[test]
    fn random_folds_and_charts_are_searched_as_testing_all() {
        let mut state = 99u64;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..60 {
            let amplitude = [0.0, 0.2, 0.45, 0.7, 1.5][case % 5];
            let n = 6 + case % 9;
            let noise: Vec<DVec2> = (0..(n + 1) * (n + 1))
                .map(|_| at(next() - 0.5, next() - 0.5) * amplitude)
                .collect();
            let jittered = grid(n, 0, |i, j| at(i as f64, j as f64) + noise[j * (n + 1) + i]);
            let (ox, oy, scale) = (next() * n as f64, next() * n as f64, 0.2 + next());
            let second = grid(3, 10_000, |i, j| {
                at(ox + scale * i as f64, oy + scale * j as f64)
            });
            let (mesh, layout) = layout_of(vec![jittered, second]);
            searched_as_all(&mesh, &layout);
        }
    }
}
