//! Where a UV layout can overlap itself: the few triangles an overlap search must start from.
//!
//! A layout whose triangles, around every point, fan once around it (or, at a boundary point,
//! less than once) is locally injective: an immersion of the surface in the plane. The number of
//! sheets over a point then changes only across boundary edges, so every region covered twice
//! is bordered by boundary edges, and where its border turns from one boundary edge to another
//! the two cross or touch: the region reaches a pair of boundary edges that meet without
//! sharing an end. A region with no such corner has a border that is a whole boundary loop, and
//! then one sheet lies inside another: the number of sheets at a point inside it, the winding
//! number of all boundary loops there, is at least 2.
//!
//! So an overlap search can start from these triangles only, and grow from what it finds
//! (`overlap::flood`):
//! - the fans of points that do not go around once (branch points, folds, flipped triangles,
//!   pinches, edges shared by more than two triangles or by two of unlike orientation);
//! - the triangles of boundary edges that come near another boundary edge they share no end
//!   with;
//! - one triangle of each sheet (a connected set of triangles joined by edges) where the
//!   boundary loops wind other than once around its centre.
//!
//! Every test here is generous (near counts as meeting, unsure counts as bad): a false alarm
//! costs one more triangle searched, a missed one would cost an overlap unreported.

use glam::DVec2;

use super::overlap::{Hierarchy, NEAR_RATIO, Record};

/// The records (indices into `records`) where overlaps can start, sorted; see the module doc.
pub(super) fn seeds(records: &[Record], vertex_count: usize) -> Vec<u32> {
    let corners = corners_by_vertex(records, vertex_count);
    let mut seed = vec![false; records.len()];
    let mut sheet = UnionFind::new(records.len());
    let mut boundary = Vec::new();
    for corner in &corners {
        let r = corner.id as usize / 3;
        if corner.bad_point {
            seed[r] = true;
        }
        if corner.twin == NO_TWIN {
            boundary.push(corner.id);
        } else if corner.twin < corner.id {
            // Each interior edge is found from both its corners; joined once.
            sheet.union(r, corner.twin as usize / 3);
        }
    }
    let boundary = BoundarySegments::new(records, &boundary);
    for r in boundary.meeting_records() {
        seed[r as usize] = true;
    }
    for r in boundary.sheets_covered_twice(records, &mut sheet) {
        seed[r as usize] = true;
    }
    (0..records.len() as u32)
        .filter(|&r| seed[r as usize])
        .collect()
}

const NO_TWIN: u32 = u32::MAX;

/// What the pass over one vertex's corners finds about each.
struct CornerFinding {
    /// The corner, `3 · record + k`.
    id: u32,
    /// The corner of the record across the edge from this corner to the next (its twin runs
    /// the other way), or [`NO_TWIN`] when that edge is a boundary edge.
    twin: u32,
    /// Whether the corner's point (its vertex at its UV) fails the fan test.
    bad_point: bool,
}

/// A corner's rays counter-clockwise, each with whether its side is a boundary edge:
/// `(first ray, first side is boundary, last ray, last side is boundary)`.
type Wedge = (DVec2, bool, DVec2, bool);

/// One corner as the vertex pass reads it.
struct Corner {
    id: u32,
    next: u32,
    previous: u32,
    uv: DVec2,
    next_uv: DVec2,
    previous_uv: DVec2,
    chart: u32,
    orientation: i8,
}

/// The findings of every corner, vertex by vertex (vertices split over the cores; the same
/// findings in the same order on any number). Everything about an edge and a point can be
/// decided at one vertex: the edge from `v` to `n` and its twin from `n` to `v` are the
/// outgoing and incoming edges of corners at `v`.
fn corners_by_vertex(records: &[Record], vertex_count: usize) -> Vec<CornerFinding> {
    let mut start = vec![0u32; vertex_count + 1];
    for record in records {
        for &v in &record.vertices {
            start[v as usize + 1] += 1;
        }
    }
    for v in 0..vertex_count {
        start[v + 1] += start[v];
    }
    let mut next = start.clone();
    let mut by_vertex = vec![0u32; 3 * records.len()];
    for (r, record) in records.iter().enumerate() {
        for (k, &v) in record.vertices.iter().enumerate() {
            by_vertex[next[v as usize] as usize] = (3 * r + k) as u32;
            next[v as usize] += 1;
        }
    }
    crate::parallel::map_ranges(vertex_count, |vertices| {
        let corner_count = (start[vertices.end] - start[vertices.start]) as usize;
        let mut findings = Vec::with_capacity(corner_count);
        let mut corners: Vec<Corner> = Vec::new();
        let mut wedges = Vec::new();
        for v in vertices {
            corners.clear();
            for &id in &by_vertex[start[v] as usize..start[v + 1] as usize] {
                let (record, k) = (&records[id as usize / 3], id as usize % 3);
                let (n, p) = ((k + 1) % 3, (k + 2) % 3);
                corners.push(Corner {
                    id,
                    next: record.vertices[n],
                    previous: record.vertices[p],
                    uv: record.uv[k],
                    next_uv: record.uv[n],
                    previous_uv: record.uv[p],
                    chart: record.chart,
                    orientation: record.orientation,
                });
            }
            vertex_findings(v as u32, &corners, &mut wedges, &mut findings);
        }
        findings
    })
}

/// The findings of the corners at vertex `v`.
///
/// The twin of corner `c`'s outgoing edge (v → c.next) is the incoming edge of the corner `t`
/// with `t.previous == c.next`. The edge is interior when exactly one record runs each way
/// along it, with the same UVs at both ends, in one chart and with one orientation.
fn vertex_findings(
    v: u32,
    corners: &[Corner],
    wedges: &mut Vec<Wedge>,
    findings: &mut Vec<CornerFinding>,
) {
    let first = findings.len();
    wedges.clear();
    for c in corners {
        // One scan: how many corners run each way along the two edges of `c`, and the last
        // corner found running against each.
        let (mut along_out, mut against_out, mut out) = (0u32, 0u32, 0usize);
        let (mut along_in, mut against_in, mut inc) = (0u32, 0u32, 0usize);
        for (j, t) in corners.iter().enumerate() {
            along_out += (t.next == c.next) as u32;
            along_in += (t.previous == c.previous) as u32;
            if t.previous == c.next {
                against_out += 1;
                out = j;
            }
            if t.next == c.previous {
                against_in += 1;
                inc = j;
            }
        }
        let alike =
            |t: &Corner| t.uv == c.uv && t.chart == c.chart && t.orientation == c.orientation;
        let out_twin = (c.next != v && along_out == 1 && against_out == 1)
            .then_some(out)
            .filter(|&t| alike(&corners[t]) && corners[t].previous_uv == c.next_uv);
        let in_twin = (c.previous != v && along_in == 1 && against_in == 1)
            .then_some(inc)
            .filter(|&t| alike(&corners[t]) && corners[t].next_uv == c.previous_uv);
        findings.push(CornerFinding {
            id: c.id,
            twin: out_twin.map_or(NO_TWIN, |t| corners[t].id),
            bad_point: false,
        });
        let (to_next, to_previous) = (c.next_uv - c.uv, c.previous_uv - c.uv);
        wedges.push(if c.orientation > 0 {
            (to_next, out_twin.is_none(), to_previous, in_twin.is_none())
        } else {
            (to_previous, in_twin.is_none(), to_next, out_twin.is_none())
        });
    }
    // The fan test, point by point (corners at one UV); most vertices have one point.
    let Some(uv) = corners.first().map(|c| c.uv) else {
        return;
    };
    if corners.iter().all(|c| c.uv == uv) {
        if !fan_goes_around_once(wedges.iter().copied()) {
            findings[first..]
                .iter_mut()
                .for_each(|f| f.bad_point = true);
        }
        return;
    }
    for i in 0..corners.len() {
        let uv = corners[i].uv;
        if corners[..i].iter().any(|c| c.uv == uv) {
            continue;
        }
        let at_point = (i..corners.len()).filter(|&j| corners[j].uv == uv);
        if !fan_goes_around_once(at_point.clone().map(|j| wedges[j])) {
            for j in at_point {
                findings[first + j].bad_point = true;
            }
        }
    }
}

/// The fan test of one point, from its corners' wedges `(first ray, first side is boundary,
/// last ray, last side is boundary)`: an interior point's wedges must go around it once, a
/// boundary point's must form one chain that goes around less than once. Every wedge is
/// narrower than a half turn (the records have an orientation), so the number of turns is the
/// number of wedges that pass a direction: for an interior point the +x axis, for a boundary
/// point its chain's first ray (whose own wedge starts on it and is not counted). Both counts
/// are exact sign tests on the corners' own edge vectors.
fn fan_goes_around_once(wedges: impl Iterator<Item = Wedge> + Clone) -> bool {
    let (mut starts, mut ends, mut first_ray) = (0, 0, DVec2::ZERO);
    for (a, a_boundary, _, b_boundary) in wedges.clone() {
        if a_boundary {
            starts += 1;
            first_ray = a;
        }
        ends += b_boundary as u32;
    }
    if starts == 0 && ends == 0 {
        wedges
            .filter(|(a, _, b, _)| a.y < 0.0 && b.y >= 0.0)
            .count()
            == 1
    } else {
        let w = first_ray;
        starts == 1
            && ends == 1
            && !wedges
                .into_iter()
                .any(|(a, _, b, _)| w.perp_dot(a) < 0.0 && w.perp_dot(b) >= 0.0)
    }
}

/// The boundary edges, each directed with its record on the left.
struct BoundarySegments {
    /// `(from, to, record)`.
    segments: Vec<(DVec2, DVec2, u32)>,
    /// Their end points (vertex and UV), to tell edges that share an end.
    ends: Vec<((u32, DVec2), (u32, DVec2))>,
    tree: Hierarchy,
    boxes: Vec<(DVec2, DVec2)>,
}

impl BoundarySegments {
    /// The segments of the boundary edges from the corners `corners` to their next.
    fn new(records: &[Record], corners: &[u32]) -> Self {
        let mut segments = Vec::with_capacity(corners.len());
        let mut ends = Vec::with_capacity(corners.len());
        for &c in corners {
            let (r, k) = (c as usize / 3, c as usize % 3);
            let record = &records[r];
            let n = (k + 1) % 3;
            let (a, b) = (record.uv[k], record.uv[n]);
            let (va, vb) = (record.vertices[k], record.vertices[n]);
            if record.orientation > 0 {
                segments.push((a, b, r as u32));
                ends.push(((va, a), (vb, b)));
            } else {
                segments.push((b, a, r as u32));
                ends.push(((vb, b), (va, a)));
            }
        }
        let boxes: Vec<(DVec2, DVec2)> = segments
            .iter()
            .map(|&(a, b, _)| {
                let margin = NEAR_RATIO * (b - a).abs().max_element();
                (a.min(b) - margin, a.max(b) + margin)
            })
            .collect();
        let tree = Hierarchy::build(&boxes, (0..segments.len() as u32).collect());
        Self {
            segments,
            ends,
            tree,
            boxes,
        }
    }

    /// Records of boundary edges that come near a boundary edge they share no end point with.
    fn meeting_records(&self) -> Vec<u32> {
        let mut found = Vec::new();
        if self.segments.len() < 2 {
            return found;
        }
        let mut stack = Vec::new();
        self.tree.descend_all(&mut stack, &mut |i, j| {
            let (si, sj) = (self.segments[i as usize], self.segments[j as usize]);
            let (bi, bj) = (self.boxes[i as usize], self.boxes[j as usize]);
            if bi.0.x > bj.1.x || bj.0.x > bi.1.x || bi.0.y > bj.1.y || bj.0.y > bi.1.y {
                return;
            }
            let (ei, ej) = (self.ends[i as usize], self.ends[j as usize]);
            if ei.0 == ej.0 || ei.0 == ej.1 || ei.1 == ej.0 || ei.1 == ej.1 {
                return;
            }
            if segments_near(si.0, si.1, sj.0, sj.1) {
                found.push(si.2);
                found.push(sj.2);
            }
        });
        found
    }

    /// For each sheet (records joined by interior edges), its first record when the boundary
    /// loops do not wind exactly once around that record's centre, or pass too near it to say.
    fn sheets_covered_twice(&self, records: &[Record], sheet: &mut UnionFind) -> Vec<u32> {
        let mut seen = vec![false; records.len()];
        let mut found = Vec::new();
        let mut stack = Vec::new();
        for r in 0..records.len() {
            let root = sheet.find(r);
            if seen[root] {
                continue;
            }
            seen[root] = true;
            let [a, b, c] = records[r].uv;
            let centre = (a + b + c) / 3.0;
            if self.winding(centre, &mut stack) != Some(1) {
                found.push(r as u32);
            }
        }
        found
    }

    /// The winding number of all boundary loops around `x` (the number of sheets over it), or
    /// `None` when an edge passes too near `x` to tell.
    fn winding(&self, x: DVec2, stack: &mut Vec<u32>) -> Option<i64> {
        let mut winding = 0i64;
        let mut unsure = false;
        stack.clear();
        stack.push(0);
        while let Some(n) = stack.pop() {
            let node = self.tree.nodes[n as usize];
            if node.lo.y > x.y || node.hi.y < x.y || node.hi.x < x.x {
                continue;
            }
            if node.count == 0 {
                stack.push(node.start);
                stack.push(node.start + 1);
                continue;
            }
            for &s in self.tree.leaf(node) {
                let (a, b, _) = self.segments[s as usize];
                let upward = a.y <= x.y && b.y > x.y;
                let downward = b.y <= x.y && a.y > x.y;
                if !upward && !downward {
                    continue;
                }
                // Which side of the edge x lies on; near zero, rounding could decide it.
                let side = (b - a).perp_dot(x - a);
                let scale = (b - a).abs().max_element() * (x - a).abs().max_element();
                if side.abs() <= NEAR_RATIO * scale {
                    unsure = true;
                } else if upward && side > 0.0 {
                    winding += 1;
                } else if downward && side < 0.0 {
                    winding -= 1;
                }
            }
        }
        (!unsure).then_some(winding)
    }
}

/// Whether two segments meet or come within [`NEAR_RATIO`] of their size: unless an axis
/// (either's normal or direction) separates them by more than that. No axis separating them
/// is a generous "near": it never says apart of segments that meet.
fn segments_near(a0: DVec2, a1: DVec2, b0: DVec2, b1: DVec2) -> bool {
    let size = [a1, b0, b1]
        .iter()
        .fold(0.0f64, |m, p| m.max((*p - a0).abs().max_element()));
    for axis in [a1 - a0, (a1 - a0).perp(), b1 - b0, (b1 - b0).perp()] {
        let length = axis.length();
        if length == 0.0 {
            continue;
        }
        let project = |p: DVec2, q: DVec2| {
            let (s, t) = (axis.dot(p), axis.dot(q));
            (s.min(t), s.max(t))
        };
        let (a_lo, a_hi) = project(a0, a1);
        let (b_lo, b_hi) = project(b0, b1);
        let gap = (b_lo - a_hi).max(a_lo - b_hi);
        if gap > NEAR_RATIO * size * length {
            return false;
        }
    }
    true
}

/// Disjoint sets over `0..n`, with path halving.
struct UnionFind {
    parent: Vec<u32>,
}

impl UnionFind {
    fn new(n: usize) -> Self {
        Self {
            parent: (0..n as u32).collect(),
        }
    }

    fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] as usize != x {
            let grand = self.parent[self.parent[x] as usize];
            self.parent[x] = grand;
            x = grand as usize;
        }
        x
    }

    fn union(&mut self, a: usize, b: usize) {
        let (a, b) = (self.find(a), self.find(b));
        // The smaller root wins: which root a sheet gets does not depend on the order.
        if a != b {
            let (low, high) = (a.min(b), a.max(b));
            self.parent[high] = low as u32;
        }
    }
}
