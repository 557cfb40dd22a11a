//! Charts cut in two for packing. A chart whose layout covers little of its convex hull (a
//! crescent, an L, an arm reaching off a body) leaves gaps around it in the square that the
//! greedy packer rarely fills, and a few such charts decide most of a layout's waste. The
//! distortion-driven segmentation does not see this: merging stops at the distortion budget,
//! not at a compact shape.
//!
//! Here each chart whose layout fills less than `min_fill` of its convex hull is cut along a
//! straight line in UV where the two halves fill their own hulls best: 16 directions, the line
//! at 15 places from 15 % to 85 % of the chart's area along each. A candidate is scored in
//! time of the chart's outline: the hull of a half-plane's part of a region is the hull of the
//! outline's points on that side and of where the outline crosses the line. The best
//! candidates are tried in turn: faces go to the side of their centroid, the border settles
//! on the cheapest cut near it (`seams::cheapest_border`, as the segmentation's splits do),
//! and each half is solved on its own (the caller's `solve`, which refuses a half that is not
//! a disk, flips, overlaps itself or goes over the distortion caps: a cut can expose a fold
//! the whole chart held flat). The cut is kept if both halves pass and their solved layouts
//! fill their hulls at least [`MIN_GAIN`] better than the chart did. The halves are looked at
//! again, down to parts of `min_area` of the surface, the solves of a chart's cuts bounded by
//! [`SOLVE_BUDGET`] times its faces.
//!
//! Every cut adds a seam. [`keep_within`] keeps, of all charts' cuts, those that save the
//! most hull area per length of seam, within a budget of length.

use std::collections::VecDeque;

use glam::DVec2;

use super::chart_cache::{CachedChart, ChartKey};
use crate::mesh::{NO_EDGE, Topology, TriMesh};
use crate::pack::convex_hull_area;
use crate::seams::cheapest_border::settle_border;

/// How much a cut must raise the fill (UV area over convex hull area) to be made: a cut costs
/// a seam, and a small gain in fill is lost again in the margin around one more chart.
pub const MIN_GAIN: f64 = 0.08;

/// Directions of the cutting line tried, over half a turn.
const DIRECTIONS: usize = 16;

/// Where along each direction the line is tried, as fractions of the chart's UV area below it.
const PLACES: [f64; 15] = [
    0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85,
];

/// Candidate lines tried in turn per cut, best scored first, before the chart is left whole.
const ATTEMPTS: usize = 4;

/// The faces a chart's cuts may solve, as a multiple of its own: each line tried solves both
/// halves, so a large chart whose cuts keep failing (or whose parts keep being cut) costs a
/// few solves of itself at most.
const SOLVE_BUDGET: usize = 3;

/// Charts of fewer faces are not cut.
const MIN_FACES: usize = 20;

/// One cut of a chart for packing: it split part `parent` in two, the new half being the
/// part numbered one past the cut's index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cut {
    pub parent: u32,
    /// The hull area the cut saves (the part's hull less its halves'), in UV units.
    pub hull_saved: f64,
    /// The 3D length of the seam the cut adds.
    pub length: f64,
}

/// A part as solved on its own.
pub type SolvedPart = (ChartKey, CachedChart);

/// A chart's parts for packing: a part per face (0 the chart's first) and the cuts that made
/// them, in the order they were made (each cut only splits parts earlier cuts left), with the
/// two halves each cut left as solved.
#[derive(Clone, Debug, Default)]
pub struct PackingParts {
    pub part: Vec<u32>,
    pub cuts: Vec<Cut>,
    halves: Vec<[SolvedPart; 2]>,
}

impl PackingParts {
    /// How many parts there are.
    pub fn count(&self) -> u32 {
        self.cuts.len() as u32 + 1
    }

    /// Undoes every cut after the first `kept`: their halves go back to their parents.
    pub fn keep_first(&mut self, kept: usize) {
        for j in (kept..self.cuts.len()).rev() {
            let (half, parent) = (j as u32 + 1, self.cuts[j].parent);
            for p in &mut self.part {
                if *p == half {
                    *p = parent;
                }
            }
        }
        self.cuts.truncate(kept);
        self.halves.truncate(kept);
    }

    /// The parts the kept cuts made, as solved (the chart's first part only if it was cut).
    pub fn solved_parts(self) -> Vec<SolvedPart> {
        let mut solved: Vec<Option<SolvedPart>> = vec![None; self.cuts.len() + 1];
        for (j, (cut, [first, second])) in self.cuts.iter().zip(self.halves).enumerate() {
            solved[cut.parent as usize] = Some(first);
            solved[j + 1] = Some(second);
        }
        solved.into_iter().flatten().collect()
    }
}

/// Of the cuts of every chart (`charts`), those to keep so that the seams they add stay within
/// `length_budget`: the cut that saves most hull area for its seam length first, of the cuts
/// each chart can make next (a chart's cuts are kept in the order they were made); ties by
/// chart. Undoes the others.
pub fn keep_within(charts: &mut [PackingParts], length_budget: f64) {
    let mut kept = vec![0usize; charts.len()];
    let mut spent = 0.0;
    loop {
        let value = |cut: &Cut| cut.hull_saved / cut.length.max(1e-300);
        let best = (0..charts.len())
            .filter_map(|c| charts[c].cuts.get(kept[c]).map(|cut| (c, cut)))
            .filter(|(_, cut)| spent + cut.length <= length_budget)
            .max_by(|a, b| value(a.1).total_cmp(&value(b.1)).then(b.0.cmp(&a.0)));
        let Some((c, cut)) = best else {
            break;
        };
        spent += cut.length;
        kept[c] += 1;
    }
    for (chart, &k) in charts.iter_mut().zip(&kept) {
        chart.keep_first(k);
    }
}

/// What a cut needs of its caller.
pub struct CutOptions<'a> {
    /// The fill below which a part is cut.
    pub min_fill: f64,
    /// The smallest 3D area a part is cut from.
    pub min_area: f64,
    /// What cutting each edge costs.
    pub seam_cost: &'a [f64],
    /// A part (its sorted faces) solved as a chart of its own, or `None` if it is refused.
    pub solve: &'a (dyn Fn(&[u32]) -> Option<SolvedPart> + Sync),
}

/// The parts the chart of `faces` (sorted faces of `mesh`, laid out as `corner_uvs`, three
/// per face in the order of `faces`) is cut into for packing.
pub fn packing_parts(
    mesh: &TriMesh,
    topology: &Topology,
    faces: &[u32],
    corner_uvs: &[DVec2],
    options: &CutOptions<'_>,
) -> PackingParts {
    let mut part = vec![0u32; faces.len()];
    let mut cuts = Vec::new();
    let mut halves: Vec<[SolvedPart; 2]> = Vec::new();
    // Each part's corner UVs, three per face in the order of `faces` (other faces' unused).
    let mut uvs: Vec<DVec2> = corner_uvs.to_vec();
    let mut queue = VecDeque::from([0u32]);
    let mut solve_budget = SOLVE_BUDGET * faces.len();
    while let Some(p) = queue.pop_front() {
        // The part's faces, by their index in `faces` (so in increasing order of face).
        let members: Vec<usize> = (0..faces.len()).filter(|&i| part[i] == p).collect();
        let area: f64 = members
            .iter()
            .map(|&i| mesh.triangle_area(faces[i] as usize))
            .sum();
        if members.len() < MIN_FACES || area < options.min_area {
            continue;
        }
        let piece = Piece::new(topology, faces, &uvs, &members);
        let (area, hull) = piece.area_and_hull(&piece.faces, &piece.triangles);
        let fill = area / hull.max(1e-300);
        if fill >= options.min_fill {
            continue;
        }
        let cut = piece.cut(options, fill + MIN_GAIN, &mut solve_budget);
        let Some((side, solved, halves_hull)) = cut else {
            continue;
        };
        let half = cuts.len() as u32 + 1;
        let mut next = [0, 0];
        for (&i, &s) in members.iter().zip(&side) {
            if s == 1 {
                part[i] = half;
            }
            // The half's solve lists its faces in increasing order, as `members` are.
            let corners = &solved[s as usize].1.0;
            let k = next[s as usize];
            uvs[3 * i..3 * i + 3].copy_from_slice(&corners[3 * k..3 * k + 3]);
            next[s as usize] += 1;
        }
        cuts.push(Cut {
            parent: p,
            hull_saved: hull - halves_hull,
            length: piece.border_length(mesh, &side),
        });
        halves.push(solved);
        queue.push_back(p);
        queue.push_back(half);
    }
    PackingParts { part, cuts, halves }
}

/// One part being looked at: its faces and their UV triangles, and its outline in UV.
struct Piece<'a> {
    /// The part's faces of the mesh, sorted.
    faces: Vec<u32>,
    /// Each face's UV triangle.
    triangles: Vec<[DVec2; 3]>,
    /// Each face's UV area (unsigned).
    areas: Vec<f64>,
    /// Per face, which of its sides are on the part's outline (no face of the part across).
    outline_sides: Vec<[bool; 3]>,
    topology: &'a Topology,
}

impl<'a> Piece<'a> {
    fn new(topology: &'a Topology, faces: &[u32], corner_uvs: &[DVec2], members: &[usize]) -> Self {
        let part_faces: Vec<u32> = members.iter().map(|&i| faces[i]).collect();
        let triangles: Vec<[DVec2; 3]> = members
            .iter()
            .map(|&i| [0, 1, 2].map(|k| corner_uvs[3 * i + k]))
            .collect();
        let areas = triangles
            .iter()
            .map(|t| 0.5 * (t[1] - t[0]).perp_dot(t[2] - t[0]).abs())
            .collect();
        let inside = |g: u32| part_faces.binary_search(&g).is_ok();
        let outline_sides = part_faces
            .iter()
            .map(|&f| {
                topology.face_edges[f as usize].map(|e| {
                    if e == NO_EDGE {
                        return true;
                    }
                    let across = topology.edge_faces(e);
                    !(across.len() == 2 && across.iter().all(|&g| inside(g)))
                })
            })
            .collect();
        Self {
            faces: part_faces,
            triangles,
            areas,
            outline_sides,
            topology,
        }
    }

    /// The UV area of the faces `faces` (sorted, of this part), laid out as `triangles`, and
    /// the area of their convex hull, taken over the corners on their outline.
    fn area_and_hull(&self, faces: &[u32], triangles: &[[DVec2; 3]]) -> (f64, f64) {
        let mut area = 0.0;
        let mut points = Vec::new();
        for (&f, t) in faces.iter().zip(triangles) {
            area += 0.5 * (t[1] - t[0]).perp_dot(t[2] - t[0]).abs();
            for (k, &e) in self.topology.face_edges[f as usize].iter().enumerate() {
                let on_outline = e == NO_EDGE || {
                    let across = self.topology.edge_faces(e);
                    !(across.len() == 2 && across.iter().all(|g| faces.binary_search(g).is_ok()))
                };
                if on_outline {
                    points.push(t[k]);
                    points.push(t[(k + 1) % 3]);
                }
            }
        }
        (area, convex_hull_area(&points))
    }

    /// The best cut in two whose halves, solved, fill at least `wanted` of their two hulls
    /// together: a side (0 or 1) per face, the two halves as solved and their hull areas
    /// summed, or `None`. Each pair of halves solved spends the part's faces of
    /// `solve_budget`; none is solved past it.
    fn cut(
        &self,
        options: &CutOptions<'_>,
        wanted: f64,
        solve_budget: &mut usize,
    ) -> Option<(Vec<u32>, [SolvedPart; 2], f64)> {
        let outline: Vec<[DVec2; 2]> = self
            .triangles
            .iter()
            .zip(&self.outline_sides)
            .flat_map(|(t, sides)| (0..3).filter(|&k| sides[k]).map(|k| [t[k], t[(k + 1) % 3]]))
            .collect();
        let centroids: Vec<DVec2> = self
            .triangles
            .iter()
            .map(|t| (t[0] + t[1] + t[2]) / 3.0)
            .collect();
        let total: f64 = self.areas.iter().sum();
        // (score, direction, offset), for every line tried.
        let mut candidates: Vec<(f64, DVec2, f64)> = Vec::new();
        for d in 0..DIRECTIONS {
            let direction = DVec2::from_angle(std::f64::consts::PI * d as f64 / DIRECTIONS as f64);
            let mut order: Vec<usize> = (0..self.faces.len()).collect();
            order.sort_by(|&a, &b| {
                direction
                    .dot(centroids[a])
                    .total_cmp(&direction.dot(centroids[b]))
                    .then(a.cmp(&b))
            });
            let mut below = 0.0;
            let mut next = 0;
            for &i in &order {
                below += self.areas[i];
                while next < PLACES.len() && below >= PLACES[next] * total {
                    let offset = direction.dot(centroids[i]);
                    let score = total / clipped_hulls(&outline, direction, offset).max(1e-300);
                    candidates.push((score, direction, offset));
                    next += 1;
                }
            }
        }
        candidates.sort_by(|a, b| b.0.total_cmp(&a.0));
        for &(score, direction, offset) in candidates.iter().take(ATTEMPTS) {
            if score < wanted {
                break;
            }
            let mut half: Vec<u32> = centroids
                .iter()
                .map(|c| u32::from(direction.dot(*c) > offset))
                .collect();
            if half.iter().all(|&h| h == half[0]) {
                continue;
            }
            settle_border(self.topology, &self.faces, &mut half, options.seam_cost);
            let sides = [0, 1].map(|s| half.iter().map(|&h| h == s).collect::<Vec<bool>>());
            if !sides.iter().all(|side| self.holds_together(side)) {
                continue;
            }
            let faces = sides.map(|side| {
                self.faces
                    .iter()
                    .zip(side)
                    .filter_map(|(&f, inside)| inside.then_some(f))
                    .collect::<Vec<u32>>()
            });
            // Both halves are solved (the faces of the part) or neither.
            if *solve_budget < self.faces.len() {
                return None;
            }
            *solve_budget -= self.faces.len();
            let Some(first) = (options.solve)(&faces[0]) else {
                continue;
            };
            let Some(second) = (options.solve)(&faces[1]) else {
                continue;
            };
            let mut measured = [(0.0, 0.0); 2];
            for (s, solved) in [&first, &second].into_iter().enumerate() {
                let triangles: Vec<[DVec2; 3]> = solved
                    .1
                    .0
                    .chunks_exact(3)
                    .map(|c| [c[0], c[1], c[2]])
                    .collect();
                measured[s] = self.area_and_hull(&faces[s], &triangles);
            }
            let [(a0, h0), (a1, h1)] = measured;
            if a0 + a1 >= wanted * (h0 + h1) {
                return Some((half, [first, second], h0 + h1));
            }
        }
        None
    }

    /// The 3D length of the edges between faces of different sides `side`.
    fn border_length(&self, mesh: &TriMesh, side: &[u32]) -> f64 {
        let mut length = 0.0;
        for (i, &f) in self.faces.iter().enumerate() {
            for (k, &e) in self.topology.face_edges[f as usize].iter().enumerate() {
                if self.outline_sides[i][k] {
                    continue;
                }
                let across = self.topology.edge_faces(e);
                let other = if across[0] == f { across[1] } else { across[0] };
                let j = self.faces.binary_search(&other).expect("inside the part");
                // Each border edge once, from its side-0 face.
                if side[i] == 0 && side[j] == 1 {
                    let [a, b] = self.topology.edges[e as usize];
                    length += mesh.positions[a as usize].distance(mesh.positions[b as usize]);
                }
            }
        }
        length
    }

    /// Whether the faces `chosen` (at least one) form one piece through shared edges.
    fn holds_together(&self, chosen: &[bool]) -> bool {
        let Some(start) = chosen.iter().position(|&c| c) else {
            return false;
        };
        let mut seen = vec![false; self.faces.len()];
        seen[start] = true;
        let mut stack = vec![start];
        let mut reached = 1;
        while let Some(i) = stack.pop() {
            for &e in &self.topology.face_edges[self.faces[i] as usize] {
                if e == NO_EDGE {
                    continue;
                }
                let across = self.topology.edge_faces(e);
                if across.len() != 2 {
                    continue;
                }
                for &g in across {
                    if let Ok(j) = self.faces.binary_search(&g)
                        && chosen[j]
                        && !seen[j]
                    {
                        seen[j] = true;
                        reached += 1;
                        stack.push(j);
                    }
                }
            }
        }
        reached == chosen.iter().filter(|&&c| c).count()
    }
}

/// The summed areas of the convex hulls of the two sides of the line `direction · x = offset`
/// through the region with outline `outline`: each the hull of the outline's points on its
/// side and of where the outline crosses the line.
fn clipped_hulls(outline: &[[DVec2; 2]], direction: DVec2, offset: f64) -> f64 {
    let mut points: [Vec<DVec2>; 2] = [Vec::new(), Vec::new()];
    for &[a, b] in outline {
        let (sa, sb) = (direction.dot(a) - offset, direction.dot(b) - offset);
        points[usize::from(sa > 0.0)].push(a);
        if (sa > 0.0) != (sb > 0.0) {
            let crossing = a + (b - a) * (sa / (sa - sb));
            points[0].push(crossing);
            points[1].push(crossing);
        }
    }
    points.iter().map(|p| convex_hull_area(p)).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::unwrap::Settings;
    use crate::unwrap::chart_merging::{DistortionBudget, try_disk};

    /// The flat `mesh`'s topology, all its faces, and its own positions as its layout.
    fn flat_layout(mesh: &TriMesh) -> (Topology, Vec<u32>, Vec<DVec2>) {
        let faces: Vec<u32> = (0..mesh.face_count() as u32).collect();
        let corner_uvs: Vec<DVec2> = mesh
            .triangles
            .iter()
            .flat_map(|t| t.map(|v| mesh.positions[v as usize].truncate()))
            .collect();
        (Topology::build(mesh), faces, corner_uvs)
    }

    /// The segmentation's default caps.
    const CAPS: DistortionBudget = DistortionBudget {
        mean: 1.04,
        chart_mean: 1.1,
        chart_p95: 1.24,
    };

    /// The parts the whole of the flat `mesh` is cut into, each solved by LSCM under the
    /// default caps.
    fn parts_of(mesh: &TriMesh, min_fill: f64) -> PackingParts {
        let (topology, faces, corner_uvs) = flat_layout(mesh);
        let seam_cost: Vec<f64> = topology
            .edges
            .iter()
            .map(|&[a, b]| mesh.positions[a as usize].distance(mesh.positions[b as usize]))
            .collect();
        let settings = Settings::default();
        let solve = |faces: &[u32]| try_disk(mesh, &topology, faces, &settings, CAPS);
        let options = CutOptions {
            min_fill,
            min_area: 0.01 * mesh.total_area(),
            seam_cost: &seam_cost,
            solve: &solve,
        };
        packing_parts(mesh, &topology, &faces, &corner_uvs, &options)
    }

    /// An L whose arms are a quarter of its side wide.
    fn thin_l() -> TriMesh {
        crate::fixtures::flat_region(24, |x, y| x < 0.25 || y < 0.25)
    }

    /// A U of the same width.
    fn thin_u() -> TriMesh {
        crate::fixtures::flat_region(24, |x, y| !(0.25..=0.75).contains(&x) || y < 0.25)
    }

    /// Each part's faces, as the chart's face indices.
    fn faces_by_part(parts: &PackingParts) -> Vec<Vec<u32>> {
        let mut by_part = vec![Vec::new(); parts.count() as usize];
        for (f, &p) in parts.part.iter().enumerate() {
            by_part[p as usize].push(f as u32);
        }
        by_part
    }

    /// An L fills 0.61 of its hull; cut across one arm where it meets the other, it is two
    /// rectangles that fill theirs whole. The cut is one straight line across the arm (length
    /// 1/4), and each part as solved is the rectangle it is.
    #[test]
    fn a_thin_l_is_cut_into_two_rectangles() {
        let mesh = thin_l();
        let parts = parts_of(&mesh, 0.75);
        assert_eq!(parts.count(), 2, "{:?}", parts.cuts);
        let cut = parts.cuts[0];
        assert!((cut.length - 0.25).abs() < 1e-9, "{cut:?}");
        let by_part = faces_by_part(&parts);
        let areas: Vec<f64> = by_part
            .iter()
            .map(|faces| faces.iter().map(|&f| mesh.triangle_area(f as usize)).sum())
            .collect();
        let mut sorted = areas.clone();
        sorted.sort_by(f64::total_cmp);
        // The two arms: 1 × 1/4 and 3/4 × 1/4, in either order.
        assert!((sorted[0] - 0.1875).abs() < 1e-9 && (sorted[1] - 0.25).abs() < 1e-9);
        let solved = parts.solved_parts();
        assert_eq!(solved.len(), 2);
        for ((_, (corners, _)), faces) in solved.iter().zip(&by_part) {
            let hull = convex_hull_area(corners);
            let area: f64 = corners
                .chunks_exact(3)
                .map(|t| 0.5 * (t[1] - t[0]).perp_dot(t[2] - t[0]).abs())
                .sum();
            assert_eq!(corners.len(), 3 * faces.len());
            assert!(area / hull > 0.999, "{}", area / hull);
            // Corners come three per face, in the part's face order and each face's corner
            // order: every side has its 3D length (the flat rectangle's layout is isometric).
            for (&f, uv) in faces.iter().zip(corners.chunks_exact(3)) {
                let t = mesh.triangles[f as usize];
                for k in 0..3 {
                    let side = |i: usize| mesh.positions[t[i] as usize];
                    let length = side(k).distance(side((k + 1) % 3));
                    assert!((uv[k].distance(uv[(k + 1) % 3]) - length).abs() < 1e-9);
                }
            }
        }
    }

    /// A square fills its hull: it is not cut. Nor is anything when the fill asked is 0.
    #[test]
    fn what_fills_its_hull_enough_is_left_whole() {
        let square = parts_of(&crate::fixtures::flat_square(16), 0.75);
        assert_eq!(square.count(), 1);
        assert!(square.part.iter().all(|&p| p == 0));
        assert!(square.solved_parts().is_empty());
        assert_eq!(parts_of(&thin_u(), 0.0).count(), 1);
    }

    /// A solver that refuses every half is asked for at most the budget's faces (fewer than
    /// the lines tried would ask), and nothing is cut; on the U, the cuts that succeed stay
    /// within it too.
    #[test]
    fn the_solves_of_a_charts_cuts_are_bounded() {
        let mesh = thin_u();
        let (topology, faces, corner_uvs) = flat_layout(&mesh);
        let seam_cost = vec![1.0; topology.edges.len()];
        let asked = std::sync::atomic::AtomicUsize::new(0);
        let calls = std::sync::atomic::AtomicUsize::new(0);
        let settings = Settings::default();
        for refuse in [true, false] {
            asked.store(0, std::sync::atomic::Ordering::Relaxed);
            calls.store(0, std::sync::atomic::Ordering::Relaxed);
            let solve = |part: &[u32]| {
                asked.fetch_add(part.len(), std::sync::atomic::Ordering::Relaxed);
                calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                (!refuse)
                    .then(|| try_disk(&mesh, &topology, part, &settings, CAPS))
                    .flatten()
            };
            let options = CutOptions {
                min_fill: 0.75,
                min_area: 0.0,
                seam_cost: &seam_cost,
                solve: &solve,
            };
            let parts = packing_parts(&mesh, &topology, &faces, &corner_uvs, &options);
            let asked = asked.load(std::sync::atomic::Ordering::Relaxed);
            let calls = calls.load(std::sync::atomic::Ordering::Relaxed);
            assert!(asked <= SOLVE_BUDGET * faces.len(), "{asked}");
            if refuse {
                // Each line tried asks for its first half, refused, and spends the whole U:
                // the budget stops the lines before ATTEMPTS would.
                const { assert!(SOLVE_BUDGET < ATTEMPTS) };
                assert_eq!(calls, SOLVE_BUDGET);
            }
            assert_eq!(parts.count() == 1, refuse, "{:?}", parts.cuts);
        }
    }

    /// A U is cut twice, into three rectangles. Under a budget of one cut's length, the cut
    /// kept is the one that saves most hull for its length of all charts' first cuts (here
    /// the U's and the L's), and the undone cut's part is given back to its parent: the part
    /// numbers stay below the count, and the parts hold the faces they had before that cut.
    #[test]
    fn the_budget_keeps_the_cuts_that_save_most_hull_for_their_seam() {
        let u = parts_of(&thin_u(), 0.75);
        assert_eq!(u.count(), 3, "{:?}", u.cuts);
        let l = parts_of(&thin_l(), 0.75);
        let value = |cut: &Cut| cut.hull_saved / cut.length;
        let u_first = u.part.clone();
        let mut one_cut_of_u = u.clone();
        one_cut_of_u.keep_first(1);
        assert_eq!(one_cut_of_u.count(), 2);
        for (&before, &after) in u_first.iter().zip(&one_cut_of_u.part) {
            // The second cut's half (part 2) went back to the part it was cut from.
            let expected = if before == 2 {
                u.cuts[1].parent
            } else {
                before
            };
            assert_eq!(after, expected);
        }
        let mut both = vec![u.clone(), l.clone()];
        keep_within(&mut both, 0.3);
        let kept: Vec<u32> = both.iter().map(PackingParts::count).collect();
        let u_wins = value(&u.cuts[0]) > value(&l.cuts[0]);
        assert_eq!(kept, if u_wins { [2, 1] } else { [1, 2] }, "{:?}", both);
        let mut both = vec![u.clone(), l.clone()];
        keep_within(&mut both, 0.8);
        assert_eq!(
            both.iter().map(PackingParts::count).collect::<Vec<_>>(),
            [3, 2]
        );
        let mut both = vec![u, l];
        keep_within(&mut both, 0.1);
        assert_eq!(
            both.iter().map(PackingParts::count).collect::<Vec<_>>(),
            [1, 1]
        );
    }
}
