//! Merging neighbouring charts while their union still flattens within the distortion budget:
//! the bottom-up half of the segmentation, after the merging of D-Charts (Julius et al. 2005)
//! and of the LSCM paper's atlas (Lévy et al. 2002), with the test of a merge being the chosen
//! method itself rather than a proxy such as a normal cone.
//!
//! The charts the growing and splitting rounds leave each meet the budget, but they are many:
//! a normal cone cuts long before a chart stops flattening well. Here every pair of charts
//! that share edges is a candidate, ranked by how much of the smaller chart's outline the merge
//! removes (seam saved, compact union). Each round takes the best candidates that share no
//! chart, tries them on all cores and keeps every union that
//! - is a disk (two charts meeting along two separate arcs would need a new cut: refused),
//! - unwraps with the method, with no flipped triangle and no overlap in it, and
//! - keeps its area-weighted mean and 95th percentile of symmetric Dirichlet in the budget.
//!
//! A refused pair is not tried again (its two charts never change: a chart merged elsewhere
//! becomes a new chart). The rounds end when a round merges nothing. Every choice is ordered
//! (ranks, then chart numbers), and trials depend only on their own union, so the same input
//! gives the same charts on any number of cores.

use std::collections::{BTreeMap, BTreeSet};

use super::chart_cache::{CachedChart, ChartKey};
use super::chart_pieces::{PieceChart, cut_piece};
use super::methods::solve_chart;
use super::settings::Settings;
use crate::distortion::{Measure, MeasureOptions, overlapping_pairs, triangle_maps};
use crate::mesh::{NO_EDGE, Topology, TriMesh, UvLayout};

/// The distortion a chart may keep: area-weighted mean and 95th percentile of symmetric
/// Dirichlet over its triangles (each chart scaled to its surface area).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DistortionBudget {
    pub mean: f64,
    pub p95: f64,
}

/// A union tried and kept: its faces, and its chart as solved (for the cache).
pub struct MergedChart {
    pub faces: Vec<u32>,
    pub solved: Option<(ChartKey, CachedChart)>,
}

/// Groups the charts `charts` (each a sorted list of faces of `mesh`) into unions that meet
/// `budget` under `settings.method`. Returns the unions of more than one chart, each with its
/// faces; charts in no union stay as they are. `cancelled` is asked between rounds.
pub fn merge_charts(
    mesh: &TriMesh,
    topology: &Topology,
    charts: &[&[u32]],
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
    let mut solved: Vec<Option<(ChartKey, CachedChart)>> = vec![None; charts.len()];
    let mut shared = shared_lengths(mesh, topology, &group_of_face);
    let mut outline: Vec<f64> = outlines(charts.len(), mesh, topology, &group_of_face);
    let mut refused: BTreeSet<(u32, u32)> = BTreeSet::new();
    loop {
        if cancelled() {
            break;
        }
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
            let Some((union, chart)) = trial else {
                refused.insert((a, b));
                continue;
            };
            let merged = faces_of.len() as u32;
            for &f in &union {
                group_of_face[f as usize] = merged;
            }
            faces_of[a as usize].clear();
            faces_of[b as usize].clear();
            faces_of.push(union);
            solved.push(Some(chart));
            outline.push(outline[a as usize] + outline[b as usize] - 2.0 * shared[&(a, b)]);
            shared = renamed(shared, a, b, merged);
        }
    }
    let merged_from = charts.len();
    faces_of
        .into_iter()
        .zip(solved)
        .skip(merged_from)
        .filter(|(faces, _)| !faces.is_empty())
        .map(|(faces, solved)| MergedChart { faces, solved })
        .collect()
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
        let (g, h) = (group_of_face[faces[0] as usize], group_of_face[faces[1] as usize]);
        if g != h {
            let length = (mesh.positions[a as usize] - mesh.positions[b as usize]).length();
            *shared.entry((g.min(h), g.max(h))).or_insert(0.0) += length;
        }
    }
    shared
}

/// Each chart's outline length: its edges with no face of the chart across them.
fn outlines(
    count: usize,
    mesh: &TriMesh,
    topology: &Topology,
    group_of_face: &[u32],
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

/// The union `faces` as one chart, solved, if it is a disk that flattens within `budget`.
fn try_union(
    mesh: &TriMesh,
    topology: &Topology,
    faces: &[u32],
    settings: &Settings,
    budget: DistortionBudget,
) -> Option<(ChartKey, CachedChart)> {
    let mut pieces = cut_piece(mesh, topology, faces, &[]).ok()?;
    if pieces.len() != 1 {
        return None;
    }
    let PieceChart { chart, .. } = pieces.pop()?;
    // A cut inside the union would add a seam: only a union that is already a disk will do.
    let mut vertices: Vec<u32> = faces
        .iter()
        .flat_map(|&f| mesh.triangles[f as usize])
        .collect();
    vertices.sort_unstable();
    vertices.dedup();
    if chart.mesh.vertex_count() != vertices.len() {
        return None;
    }
    let result = solve_chart(&chart, settings, &[], false, &mut |_| true).ok()?;
    let layout = UvLayout::single_chart(&chart.mesh, &result.uvs);
    if !within_budget(&chart.mesh, &layout, budget) {
        return None;
    }
    if !overlapping_pairs(&chart.mesh, &layout).is_empty() {
        return None;
    }
    let corners = layout.corner_uvs;
    Some((ChartKey::new(&chart, &[]), (corners, result.diagnostics)))
}

/// No flipped or collapsed triangle, and the mean and 95th percentile of symmetric Dirichlet
/// (area-weighted) within `budget`.
fn within_budget(mesh: &TriMesh, layout: &UvLayout, budget: DistortionBudget) -> bool {
    let mut values: Vec<(f64, f64)> = Vec::with_capacity(mesh.face_count());
    for map in triangle_maps(mesh, layout) {
        if map.flipped || (map.degenerate && map.area > 0.0) {
            return false;
        }
        let value = Measure::SymmetricDirichlet.evaluate(&map, MeasureOptions::default());
        if map.area > 0.0 {
            if !value.is_finite() {
                return false;
            }
            values.push((value, map.area));
        }
    }
    let total: f64 = values.iter().map(|v| v.1).sum();
    if total <= 0.0 {
        return false;
    }
    let mean = values.iter().map(|(v, a)| v * a).sum::<f64>() / total;
    if mean > budget.mean {
        return false;
    }
    values.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut below = 0.0;
    for (value, area) in values {
        below += area;
        if below >= 0.95 * total {
            return value <= budget.p95;
        }
    }
    true
}
