//! Charts: cutting the mesh along its seams into disks, and solving each disk with the chosen
//! method.
//!
//! Charts are solved one after the other in chart order, so the output does not depend on
//! thread scheduling. Solved charts are kept in a [`ChartCache`], so that a segmentation round
//! (or a later request) solves only the charts that changed. Charts of kept faces
//! (`super::kept_uvs`) are not solved: they take their kept UVs.

use std::sync::Arc;
use std::time::Instant;

use glam::DVec2;

use super::chart_cache::{CachedChart, ChartCache, ChartKey};
use super::methods::{has_no_area, solve_chart};
use super::pipeline::{ChartIterate, Progress};
use super::region_cut::RegionCuts;
use super::{SeamChoice, Settings};
use crate::mesh::{ChartVertexId, CutVertexId, FaceId, Topology, TriMesh, UvLayout, VertexId};
use crate::param::{Diagnostics, Iterate, ParamError, Pin};

use super::UnwrapError;

/// One chart's outcome.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ChartReport {
    pub faces: usize,
    pub vertices: usize,
    /// Diagnostics of the method (its pins numbered within the chart).
    pub diagnostics: Diagnostics,
    /// The vertex of the cut mesh each of the method's pins held (the copy, where a seam
    /// split the vertex).
    pub pin_copies: Vec<CutVertexId>,
}

/// A chart as its own small mesh, with the map back to the whole mesh.
#[derive(Clone, Debug)]
pub struct Chart {
    /// The chart's faces in the whole mesh, in increasing order.
    pub faces: Vec<u32>,
    /// The chart's vertices in the cut mesh (chart vertex `i` is `vertices[i]`): sorted when
    /// the chart was extracted from a cut mesh, in the chart's own order when it was cut on
    /// its own (`super::chart_pieces`).
    pub vertices: Vec<CutVertexId>,
    /// `vertices` sorted, each with its chart vertex, for [`Self::local_vertex`].
    by_cut_vertex: Vec<(CutVertexId, ChartVertexId)>,
    /// Shared, not copied, between the cuts that keep the chart (`super::region_cut`).
    pub mesh: Arc<TriMesh>,
    pub topology: Arc<Topology>,
}

impl Chart {
    /// Extracts the faces `faces` of `mesh` as a chart, vertices numbered in increasing order of
    /// their index in the whole mesh.
    pub fn extract(mesh: &TriMesh, faces: Vec<u32>) -> Self {
        let mut vertices: Vec<CutVertexId> = faces
            .iter()
            .flat_map(|&f| mesh.triangles[f as usize])
            .map(CutVertexId)
            .collect();
        vertices.sort_unstable();
        vertices.dedup();
        let local = |v: u32| vertices.binary_search(&CutVertexId(v)).unwrap() as u32;
        let triangles = faces
            .iter()
            .map(|&f| mesh.triangles[f as usize].map(local))
            .collect();
        let positions = vertices
            .iter()
            .map(|&v| mesh.positions[v.index()])
            .collect();
        let chart_mesh = TriMesh::new(positions, triangles);
        let topology = Topology::build(&chart_mesh);
        Self::new(faces, vertices, chart_mesh, topology)
    }

    /// A chart from its parts: `vertices[i]` is the cut-mesh vertex of `mesh`'s vertex `i`.
    pub fn new(
        faces: Vec<u32>,
        vertices: Vec<CutVertexId>,
        mesh: impl Into<Arc<TriMesh>>,
        topology: impl Into<Arc<Topology>>,
    ) -> Self {
        let mut by_cut_vertex: Vec<(CutVertexId, ChartVertexId)> = vertices
            .iter()
            .enumerate()
            .map(|(i, &v)| (v, ChartVertexId::from_index(i)))
            .collect();
        by_cut_vertex.sort_unstable();
        Self {
            faces,
            vertices,
            by_cut_vertex,
            mesh: mesh.into(),
            topology: topology.into(),
        }
    }

    /// The chart's own number for a vertex of the cut mesh, if the chart has it.
    pub fn local_vertex(&self, vertex: CutVertexId) -> Option<ChartVertexId> {
        self.by_cut_vertex
            .binary_search_by_key(&vertex, |&(v, _)| v)
            .ok()
            .map(|k| self.by_cut_vertex[k].1)
    }

    /// The cut-mesh vertex of chart vertex `vertex`.
    pub fn cut_vertex(&self, vertex: ChartVertexId) -> CutVertexId {
        self.vertices[vertex.index()]
    }
}

/// Each connected component of a mesh without seams as a chart; components that are not disks
/// are reported together, each with its reason.
pub fn components_as_charts(
    mesh: &TriMesh,
    topology: &Topology,
) -> Result<Vec<Chart>, UnwrapError> {
    let mut problems = Vec::new();
    for (c, info) in topology.components.iter().enumerate() {
        if let Some(why) = info.why_not_disk() {
            problems.push(format!(
                "component {c} ({} faces) is not a disk: {why}",
                info.faces
            ));
        }
    }
    if !problems.is_empty() {
        return Err(UnwrapError::NotDisks(format!(
            "{}; seams are needed to cut it open",
            problems.join("; ")
        )));
    }
    let mut faces_of = vec![Vec::new(); topology.components.len()];
    for (f, &c) in topology.face_component.iter().enumerate() {
        faces_of[c as usize].push(f as u32);
    }
    Ok(faces_of
        .into_iter()
        .map(|faces| Chart::extract(mesh, faces))
        .collect())
}

/// The mesh cut into charts: the cut mesh (faces in the original order, vertices split along
/// seams) and its charts.
#[derive(Debug)]
pub struct ChartSet {
    pub cut_mesh: TriMesh,
    /// For each vertex of the cut mesh, the vertex of the input mesh it copies.
    pub original_vertex: Vec<VertexId>,
    pub charts: Vec<Chart>,
    /// Seam edges of the original mesh, sorted (given, automatic, non-manifold).
    pub seam_edges: Vec<u32>,
    /// Total 3D length of the seams.
    pub seam_length: f64,
    /// Things worth telling the user (non-manifold splits, cut-to-disk additions).
    pub notes: Vec<String>,
}

impl ChartSet {
    /// The input-mesh vertex that cut vertex `vertex` copies.
    pub fn input_vertex(&self, vertex: CutVertexId) -> VertexId {
        self.original_vertex[vertex.index()]
    }
}

/// Cuts `mesh` along the seams of `seams` and the edges `extra` (the border of kept faces),
/// then (except for [`SeamChoice::None`]) cuts every piece that is still not a disk, and
/// extracts the charts. A [`SeamChoice::Charts`] choice is taken here as no given seams: its
/// segmentation lives in [`super::segmentation`].
pub fn cut_into_charts(
    mesh: &TriMesh,
    topology: &Topology,
    seams: &SeamChoice,
    extra: &[u32],
) -> Result<ChartSet, UnwrapError> {
    cut_into_charts_reusing(mesh, topology, seams, extra, &mut RegionCuts::new())
}

/// [`cut_into_charts`], taking the regions an earlier cut of the same mesh left in `regions`
/// instead of cutting them again (the same chart set: `super::region_cut`).
pub fn cut_into_charts_reusing(
    mesh: &TriMesh,
    topology: &Topology,
    seams: &SeamChoice,
    extra: &[u32],
    regions: &mut RegionCuts,
) -> Result<ChartSet, UnwrapError> {
    use crate::seams::{cut::cut_along_seams, sharp::sharp_edges};
    let mut notes = Vec::new();
    let mut is_seam = vec![false; topology.edges.len()];
    let given: Vec<u32> = match seams {
        SeamChoice::None | SeamChoice::Auto | SeamChoice::Charts(_) => Vec::new(),
        SeamChoice::Sharp { angle } => sharp_edges(mesh, topology, *angle),
        SeamChoice::Edges { edges } => edges.clone(),
    };
    for &e in given.iter().chain(extra) {
        is_seam[e as usize] = true;
    }
    for e in non_manifold_edges(topology, &mut notes) {
        is_seam[e as usize] = true;
    }
    if *seams != SeamChoice::None {
        // Cut region by region, each then cut to disks: what a cut of the whole mesh gives.
        return regions.cut(mesh, topology, &is_seam, notes);
    }
    let first = cut_along_seams(mesh, topology, &is_seam);
    let charts = components_as_charts(&first.mesh, &Topology::build(&first.mesh))?;
    let cut_mesh = first.mesh;
    let (seam_edges, seam_length) = seams_of_cut(mesh, topology, &cut_mesh, &charts);
    Ok(ChartSet {
        cut_mesh,
        original_vertex: first.original_vertex.into_iter().map(VertexId).collect(),
        charts,
        seam_edges,
        seam_length,
        notes,
    })
}

/// The cut of the whole mesh at once along `is_seam`, then to disks: the reference the cut
/// region by region is tested against.
#[cfg(test)]
pub(super) fn cut_whole(mesh: &TriMesh, topology: &Topology, is_seam: &[bool]) -> ChartSet {
    let first = crate::seams::cut::cut_along_seams(mesh, topology, is_seam);
    let cut = CutPieces {
        topology: Topology::build(&first.mesh),
        mesh: first.mesh,
        original_vertex: first.original_vertex,
    }
    .cut_to_disks();
    let charts = components_as_charts(&cut.mesh, &cut.topology).unwrap();
    let (seam_edges, seam_length) = seams_of_cut(mesh, topology, &cut.mesh, &charts);
    ChartSet {
        cut_mesh: cut.mesh,
        original_vertex: cut.original_vertex.into_iter().map(VertexId).collect(),
        charts,
        seam_edges,
        seam_length,
        notes: Vec::new(),
    }
}

/// The edges with more than two faces, which every cut splits; a note names the first ones.
pub(super) fn non_manifold_edges(topology: &Topology, notes: &mut Vec<String>) -> Vec<u32> {
    let non_manifold: Vec<u32> = (0..topology.edges.len() as u32)
        .filter(|&e| topology.edge_faces(e).len() > 2)
        .collect();
    if !non_manifold.is_empty() {
        let shown: Vec<String> = non_manifold
            .iter()
            .take(5)
            .map(|&e| format!("{:?}", topology.edges[e as usize]))
            .collect();
        notes.push(format!(
            "{} non-manifold edges were split into manifold pieces (first: {})",
            non_manifold.len(),
            shown.join(", ")
        ));
    }
    non_manifold
}

/// A mesh cut into pieces, with the vertex each of its vertices copies.
pub(super) struct CutPieces {
    pub mesh: TriMesh,
    pub topology: Topology,
    pub original_vertex: Vec<u32>,
}

impl CutPieces {
    /// Cuts every piece that is not a disk open into one (`seams::cut_to_disk`).
    pub fn cut_to_disks(self) -> Self {
        use crate::seams::{cut::cut_along_seams, cut_to_disk, paths::EdgeGraph};
        if self.topology.components.iter().all(|c| c.is_disk()) {
            return self;
        }
        let graph = EdgeGraph::new(&self.mesh, &self.topology);
        let costs = cut_to_disk::crease_costs(&self.mesh, &self.topology, &graph);
        let mut extra = vec![false; self.topology.edges.len()];
        for c in 0..self.topology.components.len() as u32 {
            for e in cut_to_disk::cut_to_disk(&self.mesh, &self.topology, &graph, &costs, c) {
                extra[e as usize] = true;
            }
        }
        if !extra.contains(&true) {
            return self;
        }
        let second = cut_along_seams(&self.mesh, &self.topology, &extra);
        Self {
            topology: Topology::build(&second.mesh),
            mesh: second.mesh,
            original_vertex: second
                .original_vertex
                .iter()
                .map(|&v| self.original_vertex[v as usize])
                .collect(),
        }
    }
}

/// The seams of a cut, as sorted edge ids of the original mesh, and their total 3D length:
/// interior edges whose two faces ended up in different charts, or that were cut inside one
/// chart (their endpoints were split).
pub(super) fn seams_of_cut(
    mesh: &TriMesh,
    topology: &Topology,
    cut_mesh: &TriMesh,
    charts: &[Chart],
) -> (Vec<u32>, f64) {
    let mut face_chart = vec![0u32; mesh.face_count()];
    for (c, chart) in charts.iter().enumerate() {
        for &f in &chart.faces {
            face_chart[f as usize] = c as u32;
        }
    }
    let is_seam = |e: u32| {
        let faces = topology.edge_faces(e);
        if faces.len() < 2 {
            return false;
        }
        let [a, b] = topology.edges[e as usize];
        let copy = |f: u32, v: u32| {
            let k = mesh.triangles[f as usize]
                .iter()
                .position(|&x| x == v)
                .unwrap();
            cut_mesh.triangles[f as usize][k]
        };
        faces.windows(2).any(|w| {
            face_chart[w[0] as usize] != face_chart[w[1] as usize]
                || copy(w[0], a) != copy(w[1], a)
                || copy(w[0], b) != copy(w[1], b)
        })
    };
    // In runs of edges on all cores (a live edit waits for this pass over every edge),
    // concatenated in order.
    let edge_count = topology.edges.len() as u32;
    let run = edge_count.div_ceil(16).max(1);
    let runs: Vec<u32> = (0..edge_count).step_by(run as usize).collect();
    let seam_edges: Vec<u32> = crate::parallel::map_items(&runs, |&start| {
        (start..(start + run).min(edge_count))
            .filter(|&e| is_seam(e))
            .collect::<Vec<u32>>()
    })
    .concat();
    let seam_length = seam_edges
        .iter()
        .map(|&e| {
            let [a, b] = topology.edges[e as usize];
            mesh.positions[a as usize].distance(mesh.positions[b as usize])
        })
        .fold(0.0, |total, length| total + length);
    (seam_edges, seam_length)
}

/// Charts solved and laid side by side (before packing).
#[derive(Clone, Debug)]
pub struct SolvedCharts {
    pub layout: UvLayout,
    /// Each corner's UV as its chart was solved, before charts were laid side by side: what
    /// island moves and placements are relative to, so that a chart held by a move stays put
    /// when another chart's width changes.
    pub solved_uvs: Vec<DVec2>,
    pub charts: Vec<ChartReport>,
    /// Wall time of all charts' solves (assembly, factorization, back-substitution).
    pub solve_ms: f64,
}

/// The user's pins that fall on `chart`, in its own numbering.
fn pins_in_chart(settings: &Settings, chart: &Chart) -> Vec<Pin> {
    let copy_in_chart = |p: &Pin<VertexId>| {
        let copy = CutVertexId::kept_copy_of(p.vertex);
        chart
            .local_vertex(copy)
            .map(|vertex| Pin { vertex, uv: p.uv })
    };
    settings.pins.iter().filter_map(copy_in_chart).collect()
}

/// Solves chart `index` of `charts` with `settings.method`, reporting its iterates to
/// `progress`.
fn solve_fresh_chart(
    charts: &[Chart],
    index: usize,
    settings: &Settings,
    local_pins: &[Pin],
    progress: &Progress,
    lay_on_a_line: bool,
) -> Result<(CachedChart, bool), UnwrapError> {
    let chart = &charts[index];
    if lay_on_a_line && let Some(uvs) = super::flaps::laid_on_a_line(&chart.mesh) {
        let corners = chart.mesh.triangles.iter().flatten();
        let diagnostics = Diagnostics {
            notes: vec![
                "it has no area (all its triangles are degenerate): laid on a line as in 3D, \
                 with no area in UV either"
                    .to_string(),
            ],
            ..Default::default()
        };
        return Ok((
            (corners.map(|&v| uvs[v as usize]).collect(), diagnostics),
            false,
        ));
    }
    let iterations = settings.iterative.iterations_for(settings.method);
    let mut stopped = false;
    let mut on_iterate = |iterate: &Iterate| {
        if let Some(report) = progress.on_iterate {
            report(&ChartIterate {
                chart: index,
                charts: charts.len(),
                faces: &chart.faces,
                chart_mesh: &chart.mesh,
                iterations,
                iterate,
            });
        }
        stopped = progress.iterations_stopped();
        !stopped
    };
    let listening = progress.on_iterate.is_some();
    let mut result =
        solve_chart(chart, settings, local_pins, listening, &mut on_iterate).map_err(|cause| {
            UnwrapError::Chart {
                chart: index,
                faces: chart.faces.len(),
                cause,
            }
        })?;
    // A cancelled chart's partial result must not be kept as its solution.
    if progress.cancelled() {
        return Err(UnwrapError::Cancelled);
    }
    if stopped {
        result.diagnostics.notes.push(format!(
            "stopped after {} of {iterations} iterations",
            result.diagnostics.iterations
        ));
    }
    let corners: Vec<DVec2> = chart
        .mesh
        .triangles
        .iter()
        .flatten()
        .map(|&v| result.uvs[v as usize])
        .collect();
    Ok(((corners, result.diagnostics), stopped))
}

/// Which of the charts `candidates` of `charts` are laid on a line instead of solved: those
/// with no area (degenerate triangles a scan or an exporter left, on their own) and no pins,
/// when the mesh has area elsewhere. A mesh with no area at all is an error, as is such a
/// chart with pins.
fn to_lay_on_a_line(charts: &[Chart], local_pins: &[Vec<Pin>], candidates: &[usize]) -> Vec<bool> {
    let arealess: Vec<usize> = candidates
        .iter()
        .copied()
        .filter(|&c| local_pins[c].is_empty() && has_no_area(&charts[c].mesh))
        .collect();
    let mut lay_on_a_line = vec![false; charts.len()];
    if !arealess.is_empty() && charts.iter().any(|c| !has_no_area(&c.mesh)) {
        arealess.iter().for_each(|&c| lay_on_a_line[c] = true);
    }
    lay_on_a_line
}

/// [`solve_charts`] for a segmentation's final charts, after rounds that solved them without
/// reporting iterates (most charts of a round are split or merged away, and their iterates
/// would be numbered by a chart set that no longer exists): each chart this generation of
/// `cache` solved is solved once more, in turn, its iterates reported to `progress` under its
/// final number, and the layout is assembled from the cache, so that a chart's last iterate
/// is its UVs. Charts found from an earlier generation report none, as in [`solve_charts`].
pub fn solve_charts_heard_again(
    mesh: &TriMesh,
    charts: &[Chart],
    settings: &Settings,
    cache: &mut ChartCache,
    progress: &Progress,
) -> Result<SolvedCharts, UnwrapError> {
    let start = Instant::now();
    let local_pins: Vec<Vec<Pin>> = charts.iter().map(|c| pins_in_chart(settings, c)).collect();
    let again: Vec<(usize, ChartKey)> = (0..charts.len())
        .map(|c| (c, ChartKey::new(&charts[c], &local_pins[c])))
        .filter(|(_, key)| cache.solved_now(key))
        .collect();
    let indices: Vec<usize> = again.iter().map(|(c, _)| *c).collect();
    let lay_on_a_line = to_lay_on_a_line(charts, &local_pins, &indices);
    for (index, key) in again {
        let (pins, line) = (&local_pins[index], lay_on_a_line[index]);
        let (solved, stopped) = solve_fresh_chart(charts, index, settings, pins, progress, line)?;
        cache.insert(key, solved, stopped);
    }
    let quiet = Progress {
        on_iterate: None,
        ..*progress
    };
    let (mut solved, _) = solve_charts(mesh, charts, settings, cache, &quiet)?;
    solved.solve_ms = start.elapsed().as_secs_f64() * 1e3;
    Ok(solved)
}

/// Parametrizes every chart with `settings.method` and assembles the per-corner layout,
/// taking charts already solved from `cache` and adding the new ones; also returns which
/// charts were solved now.
pub fn solve_charts(
    mesh: &TriMesh,
    charts: &[Chart],
    settings: &Settings,
    cache: &mut ChartCache,
    progress: &Progress,
) -> Result<(SolvedCharts, Vec<bool>), UnwrapError> {
    let (solved, fresh, _) = solve_charts_with(mesh, charts, settings, cache, progress, false)?;
    Ok((solved, fresh))
}

/// Charts a method could not solve, by index, with their errors.
pub type Unsolved = Vec<(usize, UnwrapError)>;

/// [`solve_charts`] for a segmentation, which can split a chart its method cannot solve
/// (a chart of several faces that hold together only through triangles with no area, say):
/// such a chart is laid as a point, every triangle collapsed, and not cached; the charts and
/// their errors are returned in chart order. Other errors end the solve as in
/// [`solve_charts`].
pub fn solve_charts_or_lay_as_points(
    mesh: &TriMesh,
    charts: &[Chart],
    settings: &Settings,
    cache: &mut ChartCache,
    progress: &Progress,
) -> Result<(SolvedCharts, Vec<bool>, Unsolved), UnwrapError> {
    solve_charts_with(mesh, charts, settings, cache, progress, true)
}

/// Whether `error` says that the chart's geometry defeats its method (rather than that the
/// input or the run is wrong), so that smaller charts may succeed.
fn chart_defeats_its_method(error: &UnwrapError) -> bool {
    matches!(
        error,
        UnwrapError::Chart {
            faces: 2..,
            cause: ParamError::Solve(_)
                | ParamError::Slivers { .. }
                | ParamError::JoinedByNoArea { .. }
                | ParamError::NoArea
                | ParamError::BadStart(_),
            ..
        }
    )
}

fn solve_charts_with(
    mesh: &TriMesh,
    charts: &[Chart],
    settings: &Settings,
    cache: &mut ChartCache,
    progress: &Progress,
    lay_unsolvable_as_points: bool,
) -> Result<(SolvedCharts, Vec<bool>, Unsolved), UnwrapError> {
    for pin in &settings.pins {
        if pin.vertex.index() >= mesh.vertex_count() {
            return Err(UnwrapError::PinOutOfRange {
                vertex: pin.vertex,
                count: mesh.vertex_count(),
            });
        }
        // A pin names an input vertex: it holds the copy that kept that number.
        let copy = CutVertexId::kept_copy_of(pin.vertex);
        if !charts.iter().any(|c| c.local_vertex(copy).is_some()) {
            return Err(UnwrapError::PinOnUnusedVertex(pin.vertex));
        }
    }
    let start = Instant::now();
    let local_pins: Vec<Vec<Pin>> = charts.iter().map(|c| pins_in_chart(settings, c)).collect();
    let kept = &settings.kept;
    let is_kept: Vec<bool> = charts
        .iter()
        .map(|c| !kept.is_empty() && c.faces.iter().all(|&f| kept.get(f).is_some()))
        .collect();
    let keys: Vec<Option<ChartKey>> = charts
        .iter()
        .zip(&local_pins)
        .zip(&is_kept)
        .map(|((c, pins), &k)| (!k).then(|| ChartKey::new(c, pins)))
        .collect();
    let fresh: Vec<bool> = keys
        .iter()
        .map(|k| k.as_ref().is_some_and(|k| !cache.contains(k)))
        .collect();
    let to_solve: Vec<usize> = (0..charts.len()).filter(|&c| fresh[c]).collect();
    cache.solved += to_solve.len();
    cache.reused += keys.iter().flatten().count() - to_solve.len();
    let lay_on_a_line = to_lay_on_a_line(charts, &local_pins, &to_solve);
    let solve = |index: usize, progress: &Progress| {
        let line = lay_on_a_line[index];
        solve_fresh_chart(charts, index, settings, &local_pins[index], progress, line)
    };
    let report = |done: usize| {
        if let Some(report) = progress.on_charts_solved {
            report(done, to_solve.len());
        }
    };
    report(0);
    let mut solved = Vec::with_capacity(to_solve.len());
    // An error that ends the solve (one a split cannot help, when unsolvable charts are laid
    // as points).
    let fatal = |r: &Result<_, UnwrapError>| {
        r.as_ref()
            .is_err_and(|e| !(lay_unsolvable_as_points && chart_defeats_its_method(e)))
    };
    if progress.on_iterate.is_some() && settings.method.is_iterative() {
        // Iterates are reported chart by chart, in order, so these charts are solved in turn.
        for &index in &to_solve {
            let result = solve(index, progress);
            let failed = fatal(&result);
            solved.push(result);
            report(solved.len());
            if failed {
                break;
            }
        }
    } else {
        // Each chart's solve is sequential and depends on that chart only, so solving them
        // on all cores gives the same bytes; the first error in chart order is the one
        // reported. Batches let the progress be reported (and a cancel be seen) as they end.
        let (cancel, stop_iterating) = (progress.cancel, progress.stop_iterating);
        let batch = 32 * crate::parallel::thread_count();
        for indices in to_solve.chunks(batch) {
            solved.extend(crate::parallel::map_items(indices, |&index| {
                let quiet = Progress {
                    cancel,
                    stop_iterating,
                    ..Progress::default()
                };
                solve(index, &quiet)
            }));
            report(solved.len());
            if solved.iter().any(fatal) {
                break;
            }
        }
    }
    let mut unsolved = Vec::new();
    for (&index, result) in to_solve.iter().zip(solved) {
        let (chart, stopped) = match result {
            Err(error) if lay_unsolvable_as_points && chart_defeats_its_method(&error) => {
                unsolved.push((index, error));
                continue;
            }
            other => other?,
        };
        let key = keys[index]
            .clone()
            .expect("only charts with a key are solved");
        cache.insert(key, chart, stopped);
    }
    let mut unsolved_at = unsolved.iter().map(|(index, _)| *index).peekable();

    let mut corner_uvs = vec![DVec2::ZERO; 3 * mesh.face_count()];
    let mut solved_uvs = vec![DVec2::ZERO; 3 * mesh.face_count()];
    let mut face_chart = vec![0u32; mesh.face_count()];
    let mut reports = Vec::with_capacity(charts.len());
    let mut offset_x = 0.0;
    for (index, chart) in charts.iter().enumerate() {
        let local_pins = &local_pins[index];
        let kept_chart;
        let (corners, diagnostics) = match &keys[index] {
            Some(_) if unsolved_at.next_if_eq(&index).is_some() => {
                kept_chart = (vec![DVec2::ZERO; 3 * chart.faces.len()], Default::default());
                &kept_chart
            }
            Some(key) => cache.get(key).expect("every chart was solved or found"),
            None => {
                let corners = chart.faces.iter().flat_map(|&f| kept.get(f).unwrap());
                kept_chart = (corners.copied().collect(), Default::default());
                &kept_chart
            }
        };
        let mut uvs = corners.clone();
        // Until packing places charts, lay charts that carry no user pin side by side so they
        // do not overlap each other (kept charts stay where their UVs are).
        if charts.len() > 1 && local_pins.is_empty() && !is_kept[index] {
            let lo = uvs.iter().fold(DVec2::INFINITY, |m, uv| m.min(*uv));
            let hi = uvs.iter().fold(DVec2::NEG_INFINITY, |m, uv| m.max(*uv));
            let shift = DVec2::new(offset_x - lo.x, -lo.y);
            uvs.iter_mut().for_each(|uv| *uv += shift);
            offset_x += (hi.x - lo.x) * 1.05 + 1e-9;
        }
        for (k, &f) in chart.faces.iter().enumerate() {
            face_chart[f as usize] = index as u32;
            for corner in 0..3 {
                let (at, from) = (
                    FaceId(f).corner(corner).index(),
                    FaceId::from_index(k).corner(corner).index(),
                );
                corner_uvs[at] = uvs[from];
                solved_uvs[at] = corners[from];
            }
        }
        reports.push(ChartReport {
            faces: chart.faces.len(),
            vertices: chart.vertices.len(),
            pin_copies: diagnostics
                .pins
                .iter()
                .map(|p| chart.cut_vertex(p.vertex))
                .collect(),
            diagnostics: diagnostics.clone(),
        });
    }
    let result = SolvedCharts {
        layout: UvLayout {
            corner_uvs,
            face_chart,
            chart_count: charts.len(),
        },
        solved_uvs,
        charts: reports,
        solve_ms: start.elapsed().as_secs_f64() * 1e3,
    };
    Ok((result, fresh, unsolved))
}
