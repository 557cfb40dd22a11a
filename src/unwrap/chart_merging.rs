//! Merging neighbouring charts while the layout stays within its distortion budget: the
//! bottom-up half of the segmentation, after the merging of D-Charts (Julius et al. 2005) and
//! of the LSCM paper's atlas (Lévy et al. 2002), with the test of a merge being the chosen
//! method itself rather than a proxy such as a normal cone.
//!
//! The charts the growing and splitting rounds leave are many: a normal cone cuts long before
//! a chart stops flattening well. Here every pair of charts that share edges is a candidate,
//! ranked by how much of the smaller chart's outline the merge removes (seam saved, compact
//! union). Each round takes the best candidates that share no chart, tries them on all cores
//! and, in rank order, keeps every union that
//! - is a disk (two charts meeting along two separate arcs would need a new cut: refused; the
//!   Euler characteristic tells before anything is cut),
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

/// Groups the charts `charts` (each a sorted list of faces of `mesh`, with its `energy` as
/// solved) into unions that meet `budget` under `settings.method`. Returns the unions of more
/// than one chart; charts in no union stay as they are. `cancelled` is asked between rounds.
pub fn merge_charts(
    mesh: &TriMesh,
    topology: &Topology,
    charts: &[&[u32]],
    energy: &[Energy],
    settings: &Settings,
    budget: DistortionBudget,
    cancelled: &dyn Fn() -> bool,
) -> Vec<MergedChart> {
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
    let mut shared = shared_lengths(mesh, topology, &group_of_face);
    let mut outline: Vec<f64> = outlines(charts.len(), mesh, topology, &group_of_face);
    let mut refused: BTreeSet<(u32, u32)> = BTreeSet::new();
    while !cancelled() {
        let round = matching(&shared, &outline, &refused);
        if round.is_empty() {
            break;
        }
        let trials = crate::parallel::map_items(&round, |&(a, b)| {
            let mut union = [faces_of[a as usize].as_slice(), &faces_of[b as usize]].concat();
            union.sort_unstable();
            try_union(mesh, topology, &union, settings, budget).map(|chart| (union, chart))
        });
        for (&(a, b), trial) in round.iter().zip(trials) {
            // The layout's mean after this merge, in rank order.
            let spent = trial.as_ref().map(|(_, (_, union))| {
                total_energy + union.weighted
                    - energy[a as usize].weighted
                    - energy[b as usize].weighted
            });
            let (Some((union, (chart, union_energy))), Some(spent)) = (trial, spent) else {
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
            faces_of[a as usize].clear();
            faces_of[b as usize].clear();
            faces_of.push(union);
            solved.push(Some(chart));
            energy.push(union_energy);
            outline.push(outline[a as usize] + outline[b as usize] - 2.0 * shared[&(a, b)]);
            shared = renamed(shared, a, b, merged);
        }
    }
    faces_of
        .into_iter()
        .zip(solved)
        .skip(charts.len())
        .filter(|(faces, _)| !faces.is_empty())
        .map(|(faces, solved)| MergedChart {
            faces,
            solved: solved.expect("every union was solved"),
        })
        .collect()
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
fn shared_lengths(
    mesh: &TriMesh,
    topology: &Topology,
    group_of_face: &[u32],
) -> BTreeMap<(u32, u32), f64> {
    let mut shared = BTreeMap::new();
    for (e, &[a, b]) in topology.edges.iter().enumerate() {
        let faces = topology.edge_faces(e as u32);
        if faces.len() != 2 {
            continue;
        }
        let (g, h) = (
            group_of_face[faces[0] as usize],
            group_of_face[faces[1] as usize],
        );
        if g != h {
            let length = (mesh.positions[a as usize] - mesh.positions[b as usize]).length();
            *shared.entry((g.min(h), g.max(h))).or_insert(0.0) += length;
        }
    }
    shared
}

/// Each chart's outline length: its edges with no face of the chart across them.
fn outlines(count: usize, mesh: &TriMesh, topology: &Topology, group_of_face: &[u32]) -> Vec<f64> {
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
                let [a, b] = topology.edges[e as usize];
                outline[g as usize] +=
                    (mesh.positions[a as usize] - mesh.positions[b as usize]).length();
            }
        }
    }
    outline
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

/// `shared` with charts `a` and `b` become chart `merged`.
fn renamed(
    shared: BTreeMap<(u32, u32), f64>,
    a: u32,
    b: u32,
    merged: u32,
) -> BTreeMap<(u32, u32), f64> {
    let mut out = BTreeMap::new();
    for ((g, h), length) in shared {
        let rename = |x: u32| if x == a || x == b { merged } else { x };
        let (g, h) = (rename(g), rename(h));
        if g != h {
            *out.entry((g.min(h), g.max(h))).or_insert(0.0) += length;
        }
    }
    out
}

/// The union `faces` as one chart, solved, with its energy, if it is a disk that flattens
/// within the per-chart caps of `budget`.
fn try_union(
    mesh: &TriMesh,
    topology: &Topology,
    faces: &[u32],
    settings: &Settings,
    budget: DistortionBudget,
) -> Option<((ChartKey, CachedChart), Energy)> {
    if euler_characteristic(mesh, topology, faces) != 1 {
        return None;
    }
    let mut pieces = cut_piece(mesh, topology, faces, &[]).ok()?;
    let PieceChart { chart, .. } = pieces.pop()?;
    // A cut along edges inside the union would add a seam: only a union that is a disk once
    // its pinched corners are split will do (the Euler characteristic already says so, unless
    // a non-manifold edge splits it).
    let interior_edges = chart
        .topology
        .edges
        .iter()
        .enumerate()
        .filter(|&(e, _)| chart.topology.edge_faces(e as u32).len() == 2)
        .count();
    if !pieces.is_empty() || interior_edges != interior_edge_count(topology, faces) {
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

/// V − E + F of the faces `faces` (sorted), a vertex counted once per fan of faces around it:
/// 1 for the union of two disks that meet along one arc, with or without other single
/// corners in common (where the union is pinched, the cut splits the vertex and no edge);
/// less where they meet along more than one arc (a ring, which would need a new cut).
fn euler_characteristic(mesh: &TriMesh, topology: &Topology, faces: &[u32]) -> i64 {
    let inside = |g: u32| faces.binary_search(&g).is_ok();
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
    let fans: usize = vertices
        .iter()
        .map(|&v| fans_around(mesh, topology.vertex_faces(v), v, &inside))
        .sum();
    fans as i64 - edges.len() as i64 + faces.len() as i64
}

/// The fans of faces around `v` among `around` that `inside` keeps: faces joined through the
/// edges at `v` they share.
fn fans_around(mesh: &TriMesh, around: &[u32], v: u32, inside: &dyn Fn(u32) -> bool) -> usize {
    let kept: Vec<[u32; 3]> = around
        .iter()
        .filter(|&&g| inside(g))
        .map(|&g| mesh.triangles[g as usize])
        .collect();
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

/// The edges with both their faces among `faces` (sorted).
fn interior_edge_count(topology: &Topology, faces: &[u32]) -> usize {
    let inside = |g: u32| faces.binary_search(&g).is_ok();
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
