//! Merging neighbouring charts while the layout stays within its distortion budget: the
//! bottom-up half of the segmentation, after the merging of D-Charts (Julius et al. 2005) and
//! of the LSCM paper's atlas (Lévy et al. 2002), with the test of a merge being the chosen
//! method itself rather than a proxy such as a normal cone.
//!
//! The charts the growing and splitting rounds leave are many: a normal cone cuts long before
//! a chart stops flattening well. Here every pair of charts that share edges is a candidate,
//! ranked by how much of the smaller chart's outline the merge removes (seam saved, compact
//! union). Outlines are measured in seam cost: an edge's length, weighed by how visible the
//! surface is there when the segmentation asks seams to hide (`seams::visibility`), so the
//! visible borders go first and the seams left when the budget runs out lie where they show
//! least. Each round takes the best candidates that share no chart, tries them on all cores
//! (cores the round would leave idle try the next rounds' pairs ahead, as those rounds would
//! be if this one refused everything) and, in rank order, keeps every union that
//! - needs no cut its two charts did not (two disks meeting along two separate arcs would make
//!   a ring: refused; the Euler characteristic tells before anything is cut, χ(A ∪ B) ≥ χ(A) +
//!   χ(B) − 1). A chart with holes (small charts inside it) fills them: all at once first, in
//!   one trial before the rounds, then one at a time; each such union is cut open at the
//!   holes it still has, as its larger chart was,
//! - unwraps with the method, with no flipped triangle and no overlap in it,
//! - keeps its own area-weighted mean and 95th percentile of symmetric Dirichlet under the
//!   per-chart caps, and
//! - keeps the whole layout's area-weighted mean under the budget.
//!
//! A refused pair is not tried again: its two charts never change (a chart merged elsewhere
//! becomes a new chart), and the layout's mean only grows. The rounds end when a round merges
//! nothing. Every choice is ordered (ranks, then chart numbers) and trials depend only on their
//! own union, so the same input gives the same charts on any number of cores.

use std::collections::{BTreeMap, BTreeSet};

use super::chart_cache::{CachedChart, ChartKey};
use super::chart_pieces::{PieceChart, cut_piece};
use super::methods::solve_chart;
use super::settings::Settings;
use crate::distortion::{Measure, MeasureOptions, overlapping_pairs, triangle_maps};
use crate::mesh::{NO_EDGE, Topology, TriMesh, UvLayout};

/// The distortion the merges may spend, in symmetric Dirichlet energy over triangles (each
/// chart scaled to its surface area), area-weighted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DistortionBudget {
    /// The whole layout's mean.
    pub mean: f64,
    /// One chart's mean.
    pub chart_mean: f64,
    /// One chart's 95th percentile.
    pub chart_p95: f64,
}

/// How many rounds ahead a round's idle cores may try pairs.
const LOOKAHEAD_ROUNDS: usize = 4;

/// A union that passed its trial: its faces, its chart as solved with its energy, and its shape.
type Trial = (Vec<u32>, ((ChartKey, CachedChart), Energy), Shape);

/// A union tried and kept: its faces, and its chart as solved (for the cache).
pub struct MergedChart {
    pub faces: Vec<u32>,
    pub solved: (ChartKey, CachedChart),
}

/// A chart's symmetric Dirichlet energy: its sum over triangles weighted by area, and the area.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energy {
    pub weighted: f64,
    pub area: f64,
}

/// What a merge starts from: the charts `charts` (each a sorted list of faces of `mesh`, with
/// its `energy` as solved), the `budget` they must stay within under `settings.method`, and
/// what cutting each edge costs (`seam_cost`: its length, or its length weighed by
/// visibility), by which pairs are ranked.
#[derive(Clone, Copy)]
pub struct MergeInputs<'a> {
    pub mesh: &'a TriMesh,
    pub topology: &'a Topology,
    pub charts: &'a [&'a [u32]],
    pub energy: &'a [Energy],
    pub settings: &'a Settings,
    pub budget: DistortionBudget,
    pub seam_cost: &'a [f64],
}

/// Groups the charts of `inputs` into unions that meet its budget. Returns the unions of more
/// than one chart; charts in no union stay as they are. `cancelled` is asked between rounds.
pub fn merge_charts(inputs: &MergeInputs<'_>, cancelled: &dyn Fn() -> bool) -> Vec<MergedChart> {
    merge_looking_ahead(inputs, cancelled, crate::parallel::thread_count()).0
}

/// [`merge_charts`], with rounds looking ahead as if `cores` cores were to be kept busy (0:
/// never). Also returns how many trials were made a round or more before they were needed.
fn merge_looking_ahead(
    inputs: &MergeInputs<'_>,
    cancelled: &dyn Fn() -> bool,
    cores: usize,
) -> (Vec<MergedChart>, usize) {
    let MergeInputs {
        mesh,
        topology,
        charts,
        energy,
        settings,
        budget,
        seam_cost,
    } = *inputs;
    let mut group_of_face = vec![u32::MAX; mesh.face_count()];
    let mut faces_of: Vec<Vec<u32>> = Vec::with_capacity(2 * charts.len());
    for (c, faces) in charts.iter().enumerate() {
        for &f in faces.iter() {
            group_of_face[f as usize] = c as u32;
        }
        faces_of.push(faces.to_vec());
    }
    let mut energy = energy.to_vec();
    let total_area: f64 = energy.iter().map(|e| e.area).sum();
    let mut total_energy: f64 = energy.iter().map(|e| e.weighted).sum();
    let mut solved: Vec<Option<(ChartKey, CachedChart)>> = vec![None; charts.len()];
    let mut borders = SharedBorders::new(
        shared_costs(topology, &group_of_face, seam_cost),
        charts.len(),
    );
    let mut outline: Vec<f64> = outlines(charts.len(), topology, &group_of_face, seam_cost);
    let mut refused: BTreeSet<(u32, u32)> = BTreeSet::new();
    // Each chart's shape, so that a trial learns its union's from the two charts' border
    // alone (a chart that absorbs small neighbours is not walked again for each).
    let mut shape: Vec<Shape> = crate::parallel::map_items(charts, |faces| {
        let c = faces.first().map(|&f| group_of_face[f as usize]);
        let inside = |g: u32| Some(group_of_face[g as usize]) == c;
        Shape {
            euler_characteristic: euler_characteristic(mesh, topology, faces, &inside),
            interior_edges: interior_edge_count(topology, faces, &inside),
        }
    });
    // Charts with several small charts inside them fill all their holes in one trial first:
    // pair by pair, a chart would take one hole a round and be solved again for each.
    let holes = holes_by_chart(&borders.cost, &outline, &faces_of);
    let filled = crate::parallel::map_items(&holes, |(chart, inside)| {
        let mut union = faces_of[*chart as usize].clone();
        for &hole in inside {
            union.extend_from_slice(&faces_of[hole as usize]);
        }
        union.sort_unstable();
        let member = |g: u32| union.binary_search(&g).is_ok();
        let joined = Shape {
            euler_characteristic: euler_characteristic(mesh, topology, &union, &member),
            interior_edges: interior_edge_count(topology, &union, &member),
        };
        try_union(mesh, topology, &union, joined, settings, budget)
            .map(|chart| (union, chart, joined))
    });
    for ((chart, inside), trial) in holes.iter().zip(filled) {
        let Some((union, (solve, union_energy), joined)) = trial else {
            continue;
        };
        let parts = || std::iter::once(*chart).chain(inside.iter().copied());
        let spent = total_energy + union_energy.weighted
            - parts().map(|c| energy[c as usize].weighted).sum::<f64>();
        if spent > budget.mean * total_area {
            continue;
        }
        total_energy = spent;
        let merged = faces_of.len() as u32;
        for &f in &union {
            group_of_face[f as usize] = merged;
        }
        // Every hole's outline was shared with the chart, and is inside the union now.
        let union_outline =
            outline[*chart as usize] - inside.iter().map(|&h| outline[h as usize]).sum::<f64>();
        for gone in parts() {
            faces_of[gone as usize] = Vec::new();
            solved[gone as usize] = None;
            borders.rename(gone, gone, merged);
        }
        faces_of.push(union);
        solved.push(Some(solve));
        energy.push(union_energy);
        shape.push(joined);
        outline.push(union_outline.max(0.0));
    }
    // Trials made ahead of their round, by pair. A trial depends on its two charts only, and
    // a chart never changes (a merge makes a new one), so a result stays valid while both
    // charts exist.
    let mut ahead: BTreeMap<(u32, u32), Option<Trial>> = BTreeMap::new();
    let mut tried_ahead = 0;
    while !cancelled() {
        let round = matching(&borders.cost, &outline, &refused);
        if round.is_empty() {
            break;
        }
        let size = |&(a, b): &(u32, u32)| faces_of[a as usize].len() + faces_of[b as usize].len();
        let mut to_try: Vec<(u32, u32)> = round
            .iter()
            .copied()
            .filter(|pair| !ahead.contains_key(pair))
            .collect();
        // Late rounds have a few large unions, most of them refused, and cores wait behind
        // the largest. They take the next rounds' pairs as those would be if every pair
        // tried were refused, as long as the work stays within what the largest union keeps
        // the other cores waiting for; which ones are tried ahead never changes a result.
        tried_ahead += round.len() - to_try.len();
        let capacity = cores * to_try.iter().map(size).max().unwrap_or(0);
        let mut work: usize = to_try.iter().map(size).sum();
        let mut assumed_refused = refused.clone();
        let mut next = round.clone();
        for _ in 0..LOOKAHEAD_ROUNDS {
            if work >= capacity {
                break;
            }
            assumed_refused.extend(next.iter().copied());
            next = matching(&borders.cost, &outline, &assumed_refused);
            for pair in &next {
                if work + size(pair) <= capacity
                    && !ahead.contains_key(pair)
                    && !to_try.contains(pair)
                {
                    work += size(pair);
                    to_try.push(*pair);
                }
            }
        }
        // Largest unions first, so that the threads finish together.
        to_try.sort_by_key(|pair| (std::cmp::Reverse(size(pair)), *pair));
        let tried = crate::parallel::map_items(&to_try, |&(a, b)| {
            let (small, large) = if faces_of[a as usize].len() <= faces_of[b as usize].len() {
                (a, b)
            } else {
                (b, a)
            };
            let group = &group_of_face;
            let joined = join_shape(
                mesh,
                topology,
                &faces_of[small as usize],
                shape[small as usize],
                shape[large as usize],
                &|g: u32| group[g as usize] == small,
                &|g: u32| group[g as usize] == large,
            );
            if !adds_no_cut(joined, shape[small as usize], shape[large as usize]) {
                return None;
            }
            let mut union = [faces_of[a as usize].as_slice(), &faces_of[b as usize]].concat();
            union.sort_unstable();
            try_union(mesh, topology, &union, joined, settings, budget)
                .map(|chart| (union, chart, joined))
        });
        ahead.extend(to_try.into_iter().zip(tried));
        let trials: Vec<Option<Trial>> = round
            .iter()
            .map(|pair| {
                ahead
                    .remove(pair)
                    .expect("every pair of the round was tried")
            })
            .collect();
        for (&(a, b), trial) in round.iter().zip(trials) {
            // The layout's mean after this merge, in rank order.
            let spent = trial.as_ref().map(|(_, (_, union), _)| {
                total_energy + union.weighted
                    - energy[a as usize].weighted
                    - energy[b as usize].weighted
            });
            let (Some((union, (chart, union_energy), joined)), Some(spent)) = (trial, spent) else {
                refused.insert((a, b));
                continue;
            };
            if spent > budget.mean * total_area {
                refused.insert((a, b));
                continue;
            }
            total_energy = spent;
            let merged = faces_of.len() as u32;
            for &f in &union {
                group_of_face[f as usize] = merged;
            }
            // The two charts are gone: their faces and solves are freed (at 1.4M faces the
            // solves of every union on the way to the last would be hundreds of megabytes).
            for gone in [a as usize, b as usize] {
                faces_of[gone] = Vec::new();
                solved[gone] = None;
            }
            faces_of.push(union);
            solved.push(Some(chart));
            energy.push(union_energy);
            shape.push(joined);
            outline.push(outline[a as usize] + outline[b as usize] - 2.0 * borders.cost[&(a, b)]);
            borders.rename(a, b, merged);
        }
        // Trials of charts merged this round are of no more use.
        ahead.retain(|&(a, b), _| {
            !faces_of[a as usize].is_empty() && !faces_of[b as usize].is_empty()
        });
    }
    let unions = faces_of
        .into_iter()
        .zip(solved)
        .skip(charts.len())
        .filter(|(faces, _)| !faces.is_empty())
        .map(|(faces, solved)| MergedChart {
            faces,
            solved: solved.expect("every union was solved"),
        })
        .collect();
    (unions, tried_ahead)
}

/// Each chart's energy in `layout` (charts as `layout` numbers them).
pub fn chart_energies(mesh: &TriMesh, layout: &UvLayout) -> Vec<Energy> {
    let mut energy = vec![Energy::default(); layout.chart_count];
    for (f, map) in triangle_maps(mesh, layout).iter().enumerate() {
        let value = Measure::SymmetricDirichlet.evaluate(map, MeasureOptions::default());
        if map.area > 0.0 && value.is_finite() {
            let e = &mut energy[layout.face_chart[f] as usize];
            e.weighted += value * map.area;
            e.area += map.area;
        }
    }
    energy
}

/// Length of the edges each pair of charts shares (pairs as (lower, higher) chart), over the
/// manifold edges between two charts.
fn shared_costs(
    topology: &Topology,
    group_of_face: &[u32],
    seam_cost: &[f64],
) -> BTreeMap<(u32, u32), f64> {
    let mut shared = BTreeMap::new();
    for e in 0..topology.edges.len() {
        let faces = topology.edge_faces(e as u32);
        if faces.len() != 2 {
            continue;
        }
        let (g, h) = (
            group_of_face[faces[0] as usize],
            group_of_face[faces[1] as usize],
        );
        if g != h {
            *shared.entry((g.min(h), g.max(h))).or_insert(0.0) += seam_cost[e];
        }
    }
    shared
}

/// Each chart's outline, in seam cost: its edges with no face of the chart across them.
fn outlines(
    count: usize,
    topology: &Topology,
    group_of_face: &[u32],
    seam_cost: &[f64],
) -> Vec<f64> {
    let mut outline = vec![0.0; count];
    for (f, edges) in topology.face_edges.iter().enumerate() {
        let g = group_of_face[f];
        for &e in edges {
            if e == NO_EDGE {
                continue;
            }
            let faces = topology.edge_faces(e);
            let inside = faces.len() == 2 && faces.iter().all(|&h| group_of_face[h as usize] == g);
            if !inside {
                outline[g as usize] += seam_cost[e as usize];
            }
        }
    }
    outline
}

/// Per chart with two or more charts inside it (each such chart's whole outline shared with
/// it), those charts; in chart order. A chart inside another is not itself taken as one with
/// charts inside it.
fn holes_by_chart(
    shared: &BTreeMap<(u32, u32), f64>,
    outline: &[f64],
    faces_of: &[Vec<u32>],
) -> Vec<(u32, Vec<u32>)> {
    let mut inside: BTreeMap<u32, Vec<u32>> = BTreeMap::new();
    let mut is_hole = BTreeSet::new();
    for (&(a, b), &length) in shared {
        for (hole, around) in [(a, b), (b, a)] {
            let whole = outline[hole as usize];
            if faces_of[hole as usize].len() < faces_of[around as usize].len()
                && (whole - length).abs() <= 1e-9 * whole
            {
                inside.entry(around).or_default().push(hole);
                is_hole.insert(hole);
            }
        }
    }
    inside
        .into_iter()
        .filter(|(chart, holes)| holes.len() >= 2 && !is_hole.contains(chart))
        .collect()
}

/// The pairs to try this round: best rank first (shared length over the smaller outline), no
/// chart in two pairs, refused pairs left out.
fn matching(
    shared: &BTreeMap<(u32, u32), f64>,
    outline: &[f64],
    refused: &BTreeSet<(u32, u32)>,
) -> Vec<(u32, u32)> {
    let mut ranked: Vec<(f64, (u32, u32))> = shared
        .iter()
        .filter(|(pair, _)| !refused.contains(pair))
        .map(|(&(a, b), &length)| {
            let smaller = outline[a as usize].min(outline[b as usize]).max(1e-300);
            (length / smaller, (a, b))
        })
        .collect();
    ranked.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    let mut taken = BTreeSet::new();
    let mut round = Vec::new();
    for (_, (a, b)) in ranked {
        if !taken.contains(&a) && !taken.contains(&b) {
            taken.insert(a);
            taken.insert(b);
            round.push((a, b));
        }
    }
    round
}

/// The seam cost each pair of neighbouring charts shares (pairs as (lower, higher) chart),
/// with each chart's neighbours, so that a merge renames only its two charts' pairs rather
/// than rebuilding the whole map (ten thousand charts of a noisy scan make ten thousand
/// merges).
struct SharedBorders {
    cost: BTreeMap<(u32, u32), f64>,
    /// Per chart, the charts it shares a border with.
    adjacent: Vec<BTreeSet<u32>>,
}

impl SharedBorders {
    fn new(cost: BTreeMap<(u32, u32), f64>, charts: usize) -> Self {
        let mut adjacent = vec![BTreeSet::new(); charts];
        for &(g, h) in cost.keys() {
            adjacent[g as usize].insert(h);
            adjacent[h as usize].insert(g);
        }
        Self { cost, adjacent }
    }

    /// Charts `a` and `b` become chart `merged`: a new chart, or one already renamed into
    /// (`a == b` renames one chart into it). Each pair's cost is the sum of the pairs it
    /// gathers, added in their old pairs' order, as a map rebuilt in key order adds them.
    fn rename(&mut self, a: u32, b: u32, merged: u32) {
        let key = |x: u32, y: u32| (x.min(y), x.max(y));
        if self.adjacent.len() <= merged as usize {
            self.adjacent.resize(merged as usize + 1, BTreeSet::new());
        }
        let neighbours: BTreeSet<u32> = self.adjacent[a as usize]
            .iter()
            .chain(&self.adjacent[b as usize])
            .copied()
            .filter(|&n| n != a && n != b && n != merged)
            .collect();
        for n in neighbours {
            let mut parts: Vec<((u32, u32), f64)> = [a, b, merged]
                .into_iter()
                .filter_map(|old| self.cost.remove_entry(&key(n, old)))
                .collect();
            parts.sort_by_key(|part| part.0);
            let cost = parts.iter().fold(0.0, |sum, part| sum + part.1);
            self.cost.insert(key(n, merged), cost);
            let around = &mut self.adjacent[n as usize];
            around.remove(&a);
            around.remove(&b);
            around.insert(merged);
            self.adjacent[merged as usize].insert(n);
        }
        for (x, y) in [(a, b), (a, merged), (b, merged)] {
            self.cost.remove(&key(x, y));
        }
        for gone in [a, b] {
            self.adjacent[merged as usize].remove(&gone);
            if gone != merged {
                self.adjacent[gone as usize].clear();
            }
        }
    }
}

/// Whether the union of charts of shapes `a` and `b` (of shape `union`) needs no cut they did
/// not: joined along one arc, χ(A ∪ B) = χ(A) + χ(B) − 1 (two disks make a disk); along a
/// closed loop, one more (a hole filled); along two separate arcs, one less (a ring).
fn adds_no_cut(union: Shape, a: Shape, b: Shape) -> bool {
    union.euler_characteristic >= a.euler_characteristic + b.euler_characteristic - 1
}

/// The faces `faces` (sorted, one piece) as a chart, solved, if they are a disk that flattens
/// within the per-chart caps of `budget` with no flip and no overlap: what a merge asks of a
/// union, asked of a part cut off a chart.
pub(super) fn try_disk(
    mesh: &TriMesh,
    topology: &Topology,
    faces: &[u32],
    settings: &Settings,
    budget: DistortionBudget,
) -> Option<(ChartKey, CachedChart)> {
    let inside = |g: u32| faces.binary_search(&g).is_ok();
    let shape = Shape {
        euler_characteristic: euler_characteristic(mesh, topology, faces, &inside),
        interior_edges: interior_edge_count(topology, faces, &inside),
    };
    if shape.euler_characteristic != 1 {
        return None;
    }
    try_union(mesh, topology, faces, shape, settings, budget).map(|(solved, _)| solved)
}

/// The union `faces` (of shape `shape`) as one chart, solved, with its energy, if it is a
/// disk that flattens within the per-chart caps of `budget`.
fn try_union(
    mesh: &TriMesh,
    topology: &Topology,
    faces: &[u32],
    shape: Shape,
    settings: &Settings,
    budget: DistortionBudget,
) -> Option<((ChartKey, CachedChart), Energy)> {
    let mut pieces = cut_piece(mesh, topology, faces, &[]).ok()?;
    let PieceChart { chart, .. } = pieces.pop()?;
    // A cut along edges inside a disk would add a seam: a union that is a disk once its
    // pinched corners are split must come out uncut (the Euler characteristic already says
    // so, unless a non-manifold edge splits it). A union with holes is cut open at them, as
    // the chart that had them was.
    let interior_edges = chart
        .topology
        .edges
        .iter()
        .enumerate()
        .filter(|&(e, _)| chart.topology.edge_faces(e as u32).len() == 2)
        .count();
    if !pieces.is_empty()
        || (shape.euler_characteristic == 1 && interior_edges != shape.interior_edges)
    {
        return None;
    }
    let result = solve_chart(&chart, settings, &[], false, &mut |_| true).ok()?;
    let layout = UvLayout::single_chart(&chart.mesh, &result.uvs);
    let energy = energy_within_caps(&chart.mesh, &layout, budget)?;
    if !overlapping_pairs(&chart.mesh, &layout).is_empty() {
        return None;
    }
    let corners = layout.corner_uvs;
    Some((
        (ChartKey::new(&chart, &[]), (corners, result.diagnostics)),
        energy,
    ))
}

/// The chart's energy, if no triangle is flipped or collapsed and its mean and 95th
/// percentile of symmetric Dirichlet are within the per-chart caps of `budget`.
fn energy_within_caps(
    mesh: &TriMesh,
    layout: &UvLayout,
    budget: DistortionBudget,
) -> Option<Energy> {
    let mut values: Vec<(f64, f64)> = Vec::with_capacity(mesh.face_count());
    for map in triangle_maps(mesh, layout) {
        if map.flipped || (map.degenerate && map.area > 0.0) {
            return None;
        }
        let value = Measure::SymmetricDirichlet.evaluate(&map, MeasureOptions::default());
        if map.area > 0.0 {
            if !value.is_finite() {
                return None;
            }
            values.push((value, map.area));
        }
    }
    let area: f64 = values.iter().map(|v| v.1).sum();
    let weighted: f64 = values.iter().map(|(v, a)| v * a).sum();
    if area <= 0.0 || weighted > budget.chart_mean * area {
        return None;
    }
    values.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut below = 0.0;
    for (value, a) in values {
        below += a;
        if below >= 0.95 * area {
            return (value <= budget.chart_p95).then_some(Energy { weighted, area });
        }
    }
    Some(Energy { weighted, area })
}

/// What the disk test needs of a set of faces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Shape {
    /// As [`euler_characteristic`] counts it.
    euler_characteristic: i64,
    /// As [`interior_edge_count`] counts them.
    interior_edges: usize,
}

/// The shape of the union of the faces `small` (`in_small` tells them, shape `small_shape`)
/// and of another set of faces (`in_large`, shape `large_shape`), from what the two have in
/// common, found by walking `small` alone:
/// χ(A ∪ B) = χ(A) + χ(B) + (edges of both, counted twice before) − Σ over vertices of both
/// of (fans in A + fans in B − fans in A ∪ B); the interior edges add, with the edges
/// between the two.
fn join_shape(
    mesh: &TriMesh,
    topology: &Topology,
    small: &[u32],
    small_shape: Shape,
    large_shape: Shape,
    in_small: &dyn Fn(u32) -> bool,
    in_large: &dyn Fn(u32) -> bool,
) -> Shape {
    let touches_large = |v: u32| topology.vertex_faces(v).iter().any(|&g| in_large(g));
    let mut common: Vec<u32> = small
        .iter()
        .flat_map(|&f| mesh.triangles[f as usize])
        .filter(|&v| touches_large(v))
        .collect();
    common.sort_unstable();
    common.dedup();
    let is_common = |v: u32| common.binary_search(&v).is_ok();
    // Vertex pairs that are an edge of a face on each side.
    let mut common_edges: Vec<(u32, u32)> = Vec::new();
    let mut between = 0;
    for &f in small {
        let [a, b, c] = mesh.triangles[f as usize];
        for (p, q) in [(a, b), (b, c), (c, a)] {
            let in_large_face = |g: &u32| in_large(*g) && mesh.triangles[*g as usize].contains(&q);
            if is_common(p) && is_common(q) && topology.vertex_faces(p).iter().any(in_large_face) {
                common_edges.push((p.min(q), p.max(q)));
            }
        }
        for &e in &topology.face_edges[f as usize] {
            if e != NO_EDGE {
                let across = topology.edge_faces(e);
                if across.len() == 2 && across.iter().any(|&g| in_large(g)) {
                    between += 1;
                }
            }
        }
    }
    common_edges.sort_unstable();
    common_edges.dedup();
    let in_union = |g: u32| in_small(g) || in_large(g);
    let mut scratch = Vec::new();
    let mut fans_lost = 0;
    for &v in &common {
        let around = topology.vertex_faces(v);
        fans_lost += fans_around(mesh, around, v, in_small, &mut scratch) as i64
            + fans_around(mesh, around, v, in_large, &mut scratch) as i64
            - fans_around(mesh, around, v, &in_union, &mut scratch) as i64;
    }
    Shape {
        euler_characteristic: small_shape.euler_characteristic
            + large_shape.euler_characteristic
            + common_edges.len() as i64
            - fans_lost,
        interior_edges: small_shape.interior_edges + large_shape.interior_edges + between,
    }
}

/// V − E + F of the faces `faces`, a vertex counted once per fan of faces around it:
/// 1 for the union of two disks that meet along one arc, with or without other single
/// corners in common (where the union is pinched, the cut splits the vertex and no edge);
/// less where they meet along more than one arc (a ring, which would need a new cut).
/// `inside` tells a face of `faces` in constant time (the caller knows each face's chart).
fn euler_characteristic(
    mesh: &TriMesh,
    topology: &Topology,
    faces: &[u32],
    inside: &dyn Fn(u32) -> bool,
) -> i64 {
    let mut vertices: Vec<u32> = faces
        .iter()
        .flat_map(|&f| mesh.triangles[f as usize])
        .collect();
    let mut edges: Vec<(u32, u32)> = Vec::with_capacity(3 * faces.len());
    for &f in faces {
        let [a, b, c] = mesh.triangles[f as usize];
        for (p, q) in [(a, b), (b, c), (c, a)] {
            edges.push((p.min(q), p.max(q)));
        }
    }
    vertices.sort_unstable();
    vertices.dedup();
    edges.sort_unstable();
    edges.dedup();
    let mut scratch = Vec::new();
    let fans: usize = vertices
        .iter()
        .map(|&v| fans_around(mesh, topology.vertex_faces(v), v, inside, &mut scratch))
        .sum();
    fans as i64 - edges.len() as i64 + faces.len() as i64
}

/// The fans of faces around `v` among `around` that `inside` keeps: faces joined through the
/// edges at `v` they share. `kept` is scratch space.
fn fans_around(
    mesh: &TriMesh,
    around: &[u32],
    v: u32,
    inside: &dyn Fn(u32) -> bool,
    kept: &mut Vec<[u32; 3]>,
) -> usize {
    kept.clear();
    kept.extend(
        around
            .iter()
            .filter(|&&g| inside(g))
            .map(|&g| mesh.triangles[g as usize]),
    );
    // Union-find over a handful of faces.
    let mut parent: Vec<usize> = (0..kept.len()).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for i in 0..kept.len() {
        for j in i + 1..kept.len() {
            let shares_edge_at_v = kept[i].iter().any(|&x| x != v && kept[j].contains(&x));
            if shares_edge_at_v {
                let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                parent[a] = b;
            }
        }
    }
    (0..kept.len())
        .filter(|&i| root(&mut parent, i) == i)
        .count()
}

/// The edges with both their faces among `faces` (`inside` tells them).
fn interior_edge_count(topology: &Topology, faces: &[u32], inside: &dyn Fn(u32) -> bool) -> usize {
    let sides: usize = faces
        .iter()
        .flat_map(|&f| topology.face_edges[f as usize])
        .filter(|&e| {
            e != NO_EDGE && {
                let across = topology.edge_faces(e);
                across.len() == 2 && across.iter().all(|&g| inside(g))
            }
        })
        .count();
    sides / 2
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{flat_square, sphere_cap};

    /// The faces of `mesh` by the label `label` gives each face's centroid (x, y), sorted.
    fn charts_by(mesh: &TriMesh, count: u32, label: impl Fn(f64, f64) -> u32) -> Vec<Vec<u32>> {
        let mut charts = vec![Vec::new(); count as usize];
        for f in 0..mesh.face_count() {
            let [a, b, c] = mesh.triangle_positions(f);
            let m = (a + b + c) / 3.0;
            charts[label(m.x, m.y) as usize].push(f as u32);
        }
        charts
    }

    /// Each chart's energy, solved on its own with `settings`.
    fn energies(mesh: &TriMesh, charts: &[Vec<u32>], settings: &Settings) -> Vec<Energy> {
        charts
            .iter()
            .map(|faces| {
                // Cut open where it has holes, as the segmentation's charts are.
                let topology = Topology::build(mesh);
                let chart = cut_piece(mesh, &topology, faces, &[])
                    .unwrap()
                    .remove(0)
                    .chart;
                let result = solve_chart(&chart, settings, &[], false, &mut |_| true).unwrap();
                let layout = UvLayout::single_chart(&chart.mesh, &result.uvs);
                chart_energies(&chart.mesh, &layout)[0]
            })
            .collect()
    }

    fn merged(mesh: &TriMesh, charts: &[Vec<u32>], budget: DistortionBudget) -> Vec<Vec<u32>> {
        let topology = Topology::build(mesh);
        let settings = Settings::default();
        let energy = energies(mesh, charts, &settings);
        let slices: Vec<&[u32]> = charts.iter().map(Vec::as_slice).collect();
        let seam_cost = crate::seams::visibility::edge_seam_costs(mesh, &topology, 0.0);
        let inputs = MergeInputs {
            mesh,
            topology: &topology,
            charts: &slices,
            energy: &energy,
            settings: &settings,
            budget,
            seam_cost: &seam_cost,
        };
        merge_charts(&inputs, &|| false)
            .into_iter()
            .map(|m| m.faces)
            .collect()
    }

    /// The shape of `faces` computed directly.
    fn shape_of(mesh: &TriMesh, topology: &Topology, faces: &[u32]) -> Shape {
        let inside = |g: u32| faces.binary_search(&g).is_ok();
        Shape {
            euler_characteristic: euler_characteristic(mesh, topology, faces, &inside),
            interior_edges: interior_edge_count(topology, faces, &inside),
        }
    }

    #[test]
    fn a_unions_shape_from_the_border_is_its_shape_counted_whole() {
        // Quarters of a square (neighbours meet along an arc, opposite ones at a corner
        // only), two charts meeting along two arcs (a ring), and quarters of a closed sphere
        // (unions that are not disks).
        let flat = flat_square(12);
        let sphere = crate::fixtures::uv_sphere(10, 16);
        let cases: Vec<(&TriMesh, Vec<Vec<u32>>)> = vec![
            (
                &flat,
                charts_by(&flat, 4, |x, y| (x > 0.5) as u32 + 2 * (y > 0.5) as u32),
            ),
            (
                &flat,
                charts_by(&flat, 3, |x, y| {
                    let block = (0.3..0.7).contains(&x) && (0.3..0.7).contains(&y);
                    if block { 2 } else { (x > 0.5) as u32 }
                }),
            ),
            (
                &sphere,
                charts_by(&sphere, 4, |x, y| (x > 0.0) as u32 + 2 * (y > 0.3) as u32),
            ),
        ];
        let mut checked = 0;
        for (mesh, charts) in cases {
            let topology = Topology::build(mesh);
            for i in 0..charts.len() {
                for j in 0..charts.len() {
                    let (small, large) = (&charts[i], &charts[j]);
                    if i == j || small.is_empty() || large.is_empty() {
                        continue;
                    }
                    let mut union = [small.as_slice(), large].concat();
                    union.sort_unstable();
                    let joined = join_shape(
                        mesh,
                        &topology,
                        small,
                        shape_of(mesh, &topology, small),
                        shape_of(mesh, &topology, large),
                        &|g| small.binary_search(&g).is_ok(),
                        &|g| large.binary_search(&g).is_ok(),
                    );
                    assert_eq!(
                        joined,
                        shape_of(mesh, &topology, &union),
                        "charts {i} and {j}"
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked >= 20);
    }

    const LOOSE: DistortionBudget = DistortionBudget {
        mean: 1.04,
        chart_mean: 1.1,
        chart_p95: 1.24,
    };

    #[test]
    fn quarters_of_a_flat_square_merge_into_one_chart() {
        let mesh = flat_square(10);
        let charts = charts_by(&mesh, 4, |x, y| (x > 0.5) as u32 + 2 * (y > 0.5) as u32);
        let unions = merged(&mesh, &charts, LOOSE);
        let all: Vec<u32> = (0..mesh.face_count() as u32).collect();
        assert_eq!(unions, vec![all]);
    }

    #[test]
    fn two_charts_meeting_along_two_arcs_are_not_merged_into_a_ring() {
        // A middle block, and the left and right of the rest: left and right meet above and
        // below the block, so their union is a ring.
        let mesh = flat_square(12);
        let block = |x: f64, y: f64| {
            (1.0 / 3.0..2.0 / 3.0).contains(&x) && (1.0 / 3.0..2.0 / 3.0).contains(&y)
        };
        let charts = charts_by(
            &mesh,
            3,
            |x, y| if block(x, y) { 2 } else { (x > 0.5) as u32 },
        );
        let topology = Topology::build(&mesh);
        let mut ring = [charts[0].as_slice(), &charts[1]].concat();
        ring.sort_unstable();
        let in_ring = |g: u32| ring.binary_search(&g).is_ok();
        assert_eq!(euler_characteristic(&mesh, &topology, &ring, &in_ring), 0);
        // Left and right alone would make a ring: refused.
        let [left, right] = [&charts[0], &charts[1]].map(|c| shape_of(&mesh, &topology, c));
        assert!(!adds_no_cut(shape_of(&mesh, &topology, &ring), left, right));
        // With the block, the three are the square again.
        let unions = merged(&mesh, &charts, LOOSE);
        assert_eq!(unions.len(), 1);
        assert_eq!(unions[0].len(), mesh.face_count());
    }

    #[test]
    fn a_chart_fills_its_holes_one_at_a_time() {
        // A square with two small charts inside it, apart: the square is a disk with two holes
        // (χ = −1), and each hole filled leaves it one hole fewer, until it is a disk again.
        let mesh = flat_square(12);
        let inside =
            |x: f64, y: f64, x0: f64| (x0..x0 + 0.2).contains(&x) && (0.4..0.6).contains(&y);
        let charts = charts_by(&mesh, 3, |x, y| {
            if inside(x, y, 0.2) {
                1
            } else if inside(x, y, 0.6) {
                2
            } else {
                0
            }
        });
        let topology = Topology::build(&mesh);
        let holed = shape_of(&mesh, &topology, &charts[0]);
        assert_eq!(holed.euler_characteristic, -1);
        let mut filled = [charts[0].as_slice(), &charts[1]].concat();
        filled.sort_unstable();
        let filled = shape_of(&mesh, &topology, &filled);
        assert_eq!(filled.euler_characteristic, 0, "one hole left");
        assert!(adds_no_cut(
            filled,
            holed,
            shape_of(&mesh, &topology, &charts[1])
        ));
        let unions = merged(&mesh, &charts, LOOSE);
        assert_eq!(unions.len(), 1, "{} unions", unions.len());
        assert_eq!(unions[0].len(), mesh.face_count());
    }

    /// The map rebuilt in key order with `a` and `b` renamed `merged`: what
    /// [`SharedBorders::rename`] must give without rebuilding it.
    fn renamed(
        shared: &BTreeMap<(u32, u32), f64>,
        a: u32,
        b: u32,
        merged: u32,
    ) -> BTreeMap<(u32, u32), f64> {
        let mut out = BTreeMap::new();
        for (&(g, h), &length) in shared {
            let rename = |x: u32| if x == a || x == b { merged } else { x };
            let (g, h) = (rename(g), rename(h));
            if g != h {
                *out.entry((g.min(h), g.max(h))).or_insert(0.0) += length;
            }
        }
        out
    }

    /// Pairwise merges and a chart filling its holes one after another, on the borders of a
    /// grid of 64 charts with uneven costs: after each, the renamed borders are the rebuilt
    /// map to the bit, and every chart's neighbours are the charts it shares a pair with.
    #[test]
    fn renaming_a_merge_gives_the_rebuilt_borders() {
        let side = 8u32;
        let mut state = 3;
        let mut cost = BTreeMap::new();
        for y in 0..side {
            for x in 0..side {
                let c = y * side + x;
                let right = (x + 1 < side).then(|| c + 1);
                let up = (y + 1 < side).then(|| c + side);
                for n in [right, up].into_iter().flatten() {
                    cost.insert((c, n), 0.5 + crate::fixtures::noise(&mut state));
                }
            }
        }
        let mut borders = SharedBorders::new(cost.clone(), (side * side) as usize);
        let mut next = side * side;
        // Pairs (the second step merges unions with each other), then 9 into 18 one by one.
        let mut steps = vec![(0, 1), (2, 10), (64, 65), (27, 28), (35, 36)];
        steps.extend([18, 9, 17, 19, 26].map(|c| (c, c)));
        let mut filling = None;
        for (a, b) in steps {
            let merged = if a == b {
                *filling.get_or_insert_with(|| {
                    next += 1;
                    next - 1
                })
            } else {
                next += 1;
                next - 1
            };
            cost = renamed(&cost, a, b, merged);
            borders.rename(a, b, merged);
            let bits = |m: &BTreeMap<(u32, u32), f64>| {
                m.iter().map(|(&k, v)| (k, v.to_bits())).collect::<Vec<_>>()
            };
            assert_eq!(
                bits(&borders.cost),
                bits(&cost),
                "after merging {a} and {b}"
            );
            for (c, around) in borders.adjacent.iter().enumerate() {
                let c = c as u32;
                let expected: BTreeSet<u32> = cost
                    .keys()
                    .filter_map(|&(g, h)| (g == c).then_some(h).or((h == c).then_some(g)))
                    .collect();
                assert_eq!(*around, expected, "chart {c}'s neighbours");
            }
        }
    }

    #[test]
    fn charts_inside_another_are_found_by_their_whole_outline() {
        // Chart 0 holds 1 and 2 inside it; 3 only borders it; 4 is inside 3 alone.
        let shared: BTreeMap<(u32, u32), f64> =
            [((0, 1), 2.0), ((0, 2), 3.0), ((0, 3), 1.0), ((3, 4), 0.5)].into();
        let outline = [10.0, 2.0, 3.0, 5.0, 0.5];
        let faces: Vec<Vec<u32>> = [40, 2, 3, 20, 1]
            .iter()
            .map(|&n| (0..n).collect())
            .collect();
        assert_eq!(
            holes_by_chart(&shared, &outline, &faces),
            vec![(0, vec![1, 2])]
        );
    }

    #[test]
    fn two_squares_touching_at_a_corner_count_as_one_disk_once_split_there() {
        // Opposite quarters meet at the centre only, plus one neighbour quarter: a disk
        // pinched at the centre.
        let mesh = flat_square(10);
        let topology = Topology::build(&mesh);
        let charts = charts_by(&mesh, 4, |x, y| (x > 0.5) as u32 + 2 * (y > 0.5) as u32);
        let mut pinched = [charts[0].as_slice(), &charts[3]].concat();
        pinched.sort_unstable();
        // Not connected through an edge: two disks.
        let in_pinched = |g: u32| pinched.binary_search(&g).is_ok();
        assert_eq!(
            euler_characteristic(&mesh, &topology, &pinched, &in_pinched),
            2
        );
        let mut three = [charts[0].as_slice(), &charts[1], &charts[3]].concat();
        three.sort_unstable();
        let in_three = |g: u32| three.binary_search(&g).is_ok();
        assert_eq!(euler_characteristic(&mesh, &topology, &three, &in_three), 1);
    }

    #[test]
    fn a_curved_cap_merges_only_under_a_loose_budget() {
        let mesh = sphere_cap(12, 24, 80.0);
        let charts = charts_by(&mesh, 2, |x, _| (x > 0.0) as u32);
        let tight = DistortionBudget {
            mean: 1.0005,
            chart_mean: 1.001,
            chart_p95: 1.003,
        };
        assert!(merged(&mesh, &charts, tight).is_empty());
        let loose = DistortionBudget {
            mean: 3.0,
            chart_mean: 3.0,
            chart_p95: 6.0,
        };
        let unions = merged(&mesh, &charts, loose);
        assert_eq!(unions.len(), 1);
        // The union is within the loose caps but not the tight ones.
        let topology = Topology::build(&mesh);
        let settings = Settings::default();
        let shape = shape_of(&mesh, &topology, &unions[0]);
        let (_, energy) = try_union(&mesh, &topology, &unions[0], shape, &settings, loose).unwrap();
        let mean = energy.weighted / energy.area;
        assert!(mean > tight.chart_mean && mean < loose.chart_mean, "{mean}");
    }

    #[test]
    fn trials_made_ahead_give_the_merges_of_trials_made_in_their_round() {
        // A sphere cut into 24 charts: merges are kept and refused over many rounds, some of
        // them with a single trial. Looking ahead as if 64 cores were idle tries most pairs
        // a round or more early; the unions, and their solves, must be those of trying each
        // round's pairs in that round.
        let mesh = crate::fixtures::uv_sphere(16, 24);
        let charts = charts_by(&mesh, 24, |x, y| {
            let angle = y.atan2(x) + std::f64::consts::PI;
            (angle / std::f64::consts::TAU * 24.0).min(23.0) as u32
        });
        let topology = Topology::build(&mesh);
        let settings = Settings::default();
        let energy = energies(&mesh, &charts, &settings);
        let slices: Vec<&[u32]> = charts.iter().map(Vec::as_slice).collect();
        let costs = crate::seams::visibility::edge_seam_costs(&mesh, &topology, 0.0);
        let inputs = MergeInputs {
            mesh: &mesh,
            topology: &topology,
            charts: &slices,
            energy: &energy,
            settings: &settings,
            budget: LOOSE,
            seam_cost: &costs,
        };
        let run = |cores| merge_looking_ahead(&inputs, &|| false, cores);
        let ((in_round, none_ahead), (looking_ahead, tried_ahead)) = (run(0), run(64));
        assert_eq!(none_ahead, 0);
        assert!(tried_ahead > 0, "no trial was made ahead");
        assert!(!in_round.is_empty() && in_round.len() < charts.len() / 2);
        assert_eq!(in_round.len(), looking_ahead.len());
        for (a, b) in in_round.iter().zip(&looking_ahead) {
            assert_eq!(a.faces, b.faces);
            assert!(a.solved.0 == b.solved.0 && a.solved.1.0 == b.solved.1.0);
        }
    }

    #[test]
    fn the_layout_budget_stops_merges_that_would_spend_too_much() {
        // Each half of the cap is within the caps; their union would push the layout's mean
        // over a budget set just above the halves' own mean.
        let mesh = sphere_cap(12, 24, 80.0);
        let charts = charts_by(&mesh, 2, |x, _| (x > 0.0) as u32);
        let settings = Settings::default();
        let energy = energies(&mesh, &charts, &settings);
        let (weighted, area) = energy
            .iter()
            .fold((0.0, 0.0), |(w, a), e| (w + e.weighted, a + e.area));
        let halves_mean = weighted / area;
        let budget = DistortionBudget {
            mean: halves_mean + 1e-6,
            chart_mean: 3.0,
            chart_p95: 6.0,
        };
        assert!(merged(&mesh, &charts, budget).is_empty());
    }
}
