//! The unwrap pipeline: charts → per-chart method → UV layout + report.
//!
//! Without seams, each connected component is a chart; one that is not a disk is an error that
//! names it and says why. Charts are solved one after the other in chart order, so the output
//! does not depend on thread scheduling.

pub mod pipeline;
pub mod session;

use std::time::Instant;

use glam::DVec2;

use crate::mesh::{Topology, TriMesh, UvLayout};
use crate::param::{self, BoundaryShape, BoundarySpacing, Diagnostics, ParamError, Pin};

/// The parametrization method of every chart.
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Tutte's barycentric embedding (uniform weights, fixed convex boundary).
    Tutte,
    /// Floater's mean-value coordinates (fixed convex boundary).
    MeanValue,
    /// Harmonic map with cotan weights (fixed convex boundary).
    Harmonic,
    /// Least squares conformal maps (free boundary, pins).
    #[default]
    Lscm,
    /// Spectral conformal parametrization (free boundary, no pins).
    Scp,
}

impl Method {
    pub const ALL: [Method; 5] = [
        Method::Tutte,
        Method::MeanValue,
        Method::Harmonic,
        Method::Lscm,
        Method::Scp,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Method::Tutte => "tutte",
            Method::MeanValue => "mean-value",
            Method::Harmonic => "harmonic",
            Method::Lscm => "lscm",
            Method::Scp => "scp",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Method::Tutte => "Tutte (uniform)",
            Method::MeanValue => "Mean value",
            Method::Harmonic => "Harmonic (cotan)",
            Method::Lscm => "LSCM",
            Method::Scp => "Spectral conformal",
        }
    }

    /// Whether the boundary is fixed to a shape (and boundary options apply).
    pub fn has_fixed_boundary(self) -> bool {
        matches!(self, Method::Tutte | Method::MeanValue | Method::Harmonic)
    }
}

#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct UnwrapOptions {
    pub method: Method,
    pub boundary: BoundaryShape,
    pub spacing: BoundarySpacing,
    /// Pins by vertex of the whole mesh (LSCM only).
    pub pins: Vec<Pin>,
}

/// One chart's outcome.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ChartReport {
    pub faces: usize,
    pub vertices: usize,
    /// Diagnostics of the method, pins numbered as in the whole mesh.
    pub diagnostics: Diagnostics,
}

#[derive(Clone, Debug)]
pub struct UnwrapResult {
    pub layout: UvLayout,
    pub charts: Vec<ChartReport>,
    /// Wall time of all charts' solves (assembly, factorization, back-substitution).
    pub solve_ms: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum UnwrapError {
    #[error("{0}")]
    NotDisks(String),
    #[error("pin on vertex {vertex}, but the mesh has {count} vertices")]
    PinOutOfRange { vertex: u32, count: usize },
    #[error("pin on vertex {0}, which no face uses")]
    PinOnUnusedVertex(u32),
    #[error("chart {chart} ({faces} faces): {source}")]
    Chart {
        chart: usize,
        faces: usize,
        source: ParamError,
    },
}

/// A chart as its own small mesh, with the map back to the whole mesh.
#[derive(Debug)]
pub struct Chart {
    /// The chart's faces in the whole mesh, in increasing order.
    pub faces: Vec<u32>,
    /// The chart's vertices in the whole mesh (chart vertex `i` is `vertices[i]`).
    pub vertices: Vec<u32>,
    pub mesh: TriMesh,
    pub topology: Topology,
}

impl Chart {
    /// Extracts the faces `faces` of `mesh` as a chart, vertices numbered in increasing order of
    /// their index in the whole mesh.
    pub fn extract(mesh: &TriMesh, faces: Vec<u32>) -> Self {
        let mut vertices: Vec<u32> = faces
            .iter()
            .flat_map(|&f| mesh.triangles[f as usize])
            .collect();
        vertices.sort_unstable();
        vertices.dedup();
        let local = |v: u32| vertices.binary_search(&v).unwrap() as u32;
        let triangles = faces
            .iter()
            .map(|&f| mesh.triangles[f as usize].map(local))
            .collect();
        let positions = vertices
            .iter()
            .map(|&v| mesh.positions[v as usize])
            .collect();
        let chart_mesh = TriMesh::new(positions, triangles);
        let topology = Topology::build(&chart_mesh);
        Self {
            faces,
            vertices,
            mesh: chart_mesh,
            topology,
        }
    }

    pub fn local_vertex(&self, global: u32) -> Option<u32> {
        self.vertices.binary_search(&global).ok().map(|i| i as u32)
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

/// Where the seams come from.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum SeamSource {
    /// No seams: each component must already be a disk.
    #[default]
    None,
    /// Only the cuts needed to make every component a disk.
    Auto,
    /// Sharp edges (dihedral angle above the threshold, in degrees), then whatever else is
    /// needed to make disks.
    Sharp(f64),
    /// These edges (ids of the mesh's topology), then whatever else is needed.
    Edges(Vec<u32>),
    /// Segmentation into charts (see [`Segmentation`]), each cut to a disk; charts that flip,
    /// overlap themselves or exceed the distortion bound are segmented again, finer.
    Charts(Segmentation),
}

/// Options of the segmentation into charts.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Segmentation {
    /// Largest angle between a face's normal and its chart's mean normal, in degrees.
    pub max_angle_degrees: f64,
    /// Largest area-weighted mean symmetric Dirichlet energy a chart may keep.
    pub max_symmetric_dirichlet: f64,
    /// How many times failing charts are split in two and unwrapped again.
    pub max_rounds: usize,
    /// Charts smaller than this fraction of the surface are merged into a neighbour when the
    /// union still fits the normal cone.
    pub min_chart_area_fraction: f64,
}

impl Default for Segmentation {
    fn default() -> Self {
        Self {
            max_angle_degrees: 50.0,
            max_symmetric_dirichlet: 1.1,
            max_rounds: 16,
            min_chart_area_fraction: 0.01,
        }
    }
}

/// The mesh cut into charts: the cut mesh (faces in the original order, vertices split along
/// seams) and its charts.
#[derive(Debug)]
pub struct ChartSet {
    pub cut_mesh: TriMesh,
    /// For each vertex of the cut mesh, the vertex of the original mesh it copies.
    pub original_vertex: Vec<u32>,
    pub charts: Vec<Chart>,
    /// Seam edges of the original mesh, sorted (given, automatic, non-manifold).
    pub seam_edges: Vec<u32>,
    /// Total 3D length of the seams.
    pub seam_length: f64,
    /// Things worth telling the user (non-manifold splits, cut-to-disk additions).
    pub notes: Vec<String>,
}

/// Cuts `mesh` along the seams of `source`, then (except for [`SeamSource::None`]) cuts every
/// piece that is still not a disk, and extracts the charts.
pub fn cut_into_charts(
    mesh: &TriMesh,
    topology: &Topology,
    source: &SeamSource,
) -> Result<ChartSet, UnwrapError> {
    use crate::seams::{cut::cut_along_seams, cut_to_disk, paths::EdgeGraph, sharp::sharp_edges};
    let mut notes = Vec::new();
    let mut is_seam = vec![false; topology.edges.len()];
    let given: Vec<u32> = match source {
        SeamSource::None | SeamSource::Auto | SeamSource::Charts(_) => Vec::new(),
        SeamSource::Sharp(angle) => sharp_edges(mesh, topology, *angle),
        SeamSource::Edges(edges) => edges.clone(),
    };
    for &e in &given {
        is_seam[e as usize] = true;
    }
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
        for &e in &non_manifold {
            is_seam[e as usize] = true;
        }
    }
    let first = cut_along_seams(mesh, topology, &is_seam);
    let mut cut_mesh = first.mesh;
    let mut original_vertex = first.original_vertex;
    let mut cut_topology = Topology::build(&cut_mesh);

    if *source != SeamSource::None {
        let graph = EdgeGraph::new(&cut_mesh, &cut_topology);
        let costs = cut_to_disk::crease_costs(&cut_mesh, &cut_topology, &graph);
        let mut extra = vec![false; cut_topology.edges.len()];
        let mut added = 0;
        for c in 0..cut_topology.components.len() as u32 {
            for e in cut_to_disk::cut_to_disk(&cut_mesh, &cut_topology, &graph, &costs, c) {
                extra[e as usize] = true;
                added += 1;
            }
        }
        if added > 0 {
            let second = cut_along_seams(&cut_mesh, &cut_topology, &extra);
            original_vertex = second
                .original_vertex
                .iter()
                .map(|&v| original_vertex[v as usize])
                .collect();
            cut_mesh = second.mesh;
            cut_topology = Topology::build(&cut_mesh);
        }
    }
    let charts = components_as_charts(&cut_mesh, &cut_topology)?;

    // Seams in the original mesh: interior edges whose two faces ended up in different charts,
    // or that were cut inside one chart (their endpoints were split).
    let mut face_chart = vec![0u32; mesh.face_count()];
    for (c, chart) in charts.iter().enumerate() {
        for &f in &chart.faces {
            face_chart[f as usize] = c as u32;
        }
    }
    let seam_edges: Vec<u32> = (0..topology.edges.len() as u32)
        .filter(|&e| {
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
        })
        .collect();
    let seam_length = seam_edges
        .iter()
        .map(|&e| {
            let [a, b] = topology.edges[e as usize];
            mesh.positions[a as usize].distance(mesh.positions[b as usize])
        })
        .fold(0.0, |total, length| total + length);
    Ok(ChartSet {
        cut_mesh,
        original_vertex,
        charts,
        seam_edges,
        seam_length,
        notes,
    })
}

/// Parametrizes every chart with `options.method` and assembles the per-corner layout.
pub fn unwrap_charts(
    mesh: &TriMesh,
    charts: &[Chart],
    options: &UnwrapOptions,
) -> Result<UnwrapResult, UnwrapError> {
    unwrap_charts_cached(mesh, charts, options, &mut ChartCache::new()).map(|(result, _)| result)
}

/// Solved charts by their face list: per-corner UVs (before charts are laid side by side) and
/// diagnostics. Charts whose faces did not change are not solved again.
pub type ChartCache = std::collections::BTreeMap<Vec<u32>, (Vec<DVec2>, Diagnostics)>;

/// [`unwrap_charts`], taking charts already solved from `cache` and adding the new ones; also
/// returns which charts were solved now.
pub fn unwrap_charts_cached(
    mesh: &TriMesh,
    charts: &[Chart],
    options: &UnwrapOptions,
    cache: &mut ChartCache,
) -> Result<(UnwrapResult, Vec<bool>), UnwrapError> {
    for pin in &options.pins {
        if pin.vertex as usize >= mesh.vertex_count() {
            return Err(UnwrapError::PinOutOfRange {
                vertex: pin.vertex,
                count: mesh.vertex_count(),
            });
        }
        if !charts.iter().any(|c| c.local_vertex(pin.vertex).is_some()) {
            return Err(UnwrapError::PinOnUnusedVertex(pin.vertex));
        }
    }
    let start = Instant::now();
    let mut corner_uvs = vec![DVec2::ZERO; 3 * mesh.face_count()];
    let mut face_chart = vec![0u32; mesh.face_count()];
    let mut reports = Vec::with_capacity(charts.len());
    let mut fresh = Vec::with_capacity(charts.len());
    let mut offset_x = 0.0;
    for (index, chart) in charts.iter().enumerate() {
        let local_pins: Vec<Pin> = options
            .pins
            .iter()
            .filter_map(|p| {
                chart.local_vertex(p.vertex).map(|v| Pin {
                    vertex: v,
                    uv: p.uv,
                })
            })
            .collect();
        let fresh_now = !cache.contains_key(&chart.faces);
        if fresh_now {
            let result =
                solve_chart(chart, options, &local_pins).map_err(|source| UnwrapError::Chart {
                    chart: index,
                    faces: chart.faces.len(),
                    source,
                })?;
            let corners: Vec<DVec2> = chart
                .mesh
                .triangles
                .iter()
                .flatten()
                .map(|&v| result.uvs[v as usize])
                .collect();
            let mut diagnostics = result.diagnostics;
            for pin in &mut diagnostics.pins {
                pin.vertex = chart.vertices[pin.vertex as usize];
            }
            cache.insert(chart.faces.clone(), (corners, diagnostics));
        }
        fresh.push(fresh_now);
        let (corners, diagnostics) = &cache[&chart.faces];
        let mut uvs = corners.clone();
        // Until packing places charts, lay charts that carry no user pin side by side so they
        // do not overlap each other.
        if charts.len() > 1 && local_pins.is_empty() {
            let lo = uvs.iter().fold(DVec2::INFINITY, |m, uv| m.min(*uv));
            let hi = uvs.iter().fold(DVec2::NEG_INFINITY, |m, uv| m.max(*uv));
            let shift = DVec2::new(offset_x - lo.x, -lo.y);
            uvs.iter_mut().for_each(|uv| *uv += shift);
            offset_x += (hi.x - lo.x) * 1.05 + 1e-9;
        }
        for (k, &f) in chart.faces.iter().enumerate() {
            face_chart[f as usize] = index as u32;
            for corner in 0..3 {
                corner_uvs[3 * f as usize + corner] = uvs[3 * k + corner];
            }
        }
        let diagnostics = diagnostics.clone();
        reports.push(ChartReport {
            faces: chart.faces.len(),
            vertices: chart.vertices.len(),
            diagnostics,
        });
    }
    let result = UnwrapResult {
        layout: UvLayout {
            corner_uvs,
            face_chart,
            chart_count: charts.len(),
        },
        charts: reports,
        solve_ms: start.elapsed().as_secs_f64() * 1e3,
    };
    Ok((result, fresh))
}

fn solve_chart(
    chart: &Chart,
    options: &UnwrapOptions,
    pins: &[Pin],
) -> Result<param::ParamResult, ParamError> {
    let (mesh, topology) = (&chart.mesh, &chart.topology);
    let (shape, spacing) = (options.boundary, options.spacing);
    let mut result = match options.method {
        Method::Tutte => param::tutte(mesh, topology, shape, spacing)?,
        Method::MeanValue => param::mean_value(mesh, topology, shape, spacing)?,
        Method::Harmonic => param::harmonic(mesh, topology, shape, spacing)?,
        Method::Lscm => param::lscm(mesh, topology, pins)?,
        Method::Scp => param::spectral_conformal(mesh, topology)?,
    };
    if !pins.is_empty() && options.method != Method::Lscm {
        result
            .diagnostics
            .notes
            .push(format!("{} pins ignored: only LSCM uses pins", pins.len()));
    }
    Ok(result)
}

/// Unwraps a mesh without seams: components as charts, then [`unwrap_charts`].
pub fn unwrap(
    mesh: &TriMesh,
    topology: &Topology,
    options: &UnwrapOptions,
) -> Result<UnwrapResult, UnwrapError> {
    let charts = components_as_charts(mesh, topology)?;
    unwrap_charts(mesh, &charts, options)
}

/// Cuts and unwraps: [`cut_into_charts`], then [`unwrap_charts`] on the cut mesh. The layout's
/// faces and corners are those of `mesh` (cutting keeps the face order).
pub fn unwrap_with_seams(
    mesh: &TriMesh,
    topology: &Topology,
    source: &SeamSource,
    options: &UnwrapOptions,
) -> Result<(ChartSet, UnwrapResult), UnwrapError> {
    if let SeamSource::Charts(segmentation) = source {
        return segment_and_unwrap(mesh, topology, segmentation, options);
    }
    let chart_set = cut_into_charts(mesh, topology, source)?;
    let result = unwrap_charts(&chart_set.cut_mesh, &chart_set.charts, options)?;
    Ok((chart_set, result))
}

/// Segmentation, then unwrapping, then splitting in two the charts that fail their checks,
/// until none fails or the rounds run out.
fn segment_and_unwrap(
    mesh: &TriMesh,
    topology: &Topology,
    segmentation: &Segmentation,
    options: &UnwrapOptions,
) -> Result<(ChartSet, UnwrapResult), UnwrapError> {
    use crate::distortion::{Measure, MeasureOptions, overlapping_pairs_among, triangle_maps};
    use crate::seams::segment::{grow_charts, merge_small_charts, split_in_two};
    let all: Vec<u32> = (0..mesh.face_count() as u32).collect();
    let mut labels = grow_charts(mesh, topology, &all, segmentation.max_angle_degrees, 0);
    let min_area = mesh.total_area() * segmentation.min_chart_area_fraction;
    merge_small_charts(
        mesh,
        topology,
        &mut labels,
        min_area,
        segmentation.max_angle_degrees,
    );
    let mut round = 0;
    let mut cache = ChartCache::new();
    let mut solve_ms = 0.0;
    loop {
        let seams: Vec<u32> = (0..topology.edges.len() as u32)
            .filter(|&e| {
                let faces = topology.edge_faces(e);
                faces.len() == 2 && labels[faces[0] as usize] != labels[faces[1] as usize]
            })
            .collect();
        let chart_set = cut_into_charts(mesh, topology, &SeamSource::Edges(seams))?;
        let (mut result, fresh) =
            unwrap_charts_cached(&chart_set.cut_mesh, &chart_set.charts, options, &mut cache)?;
        // Each round solves only the new charts; the time that counts is the sum.
        solve_ms += result.solve_ms;
        result.solve_ms = solve_ms;
        if round >= segmentation.max_rounds {
            return Ok((chart_set, result));
        }
        let checked: Vec<u32> = (0..mesh.face_count() as u32)
            .filter(|&f| fresh[result.layout.face_chart[f as usize] as usize])
            .collect();
        // Which charts fail: flipped triangles, self-overlaps, or too much distortion.
        let layout = &result.layout;
        let mut bad = vec![false; layout.chart_count];
        // For a chart that overlaps itself, the split goes between an overlapping pair.
        let mut split_seeds: Vec<Option<(u32, u32)>> = vec![None; layout.chart_count];
        let mut energy = vec![(0.0, 0.0); layout.chart_count];
        for (f, map) in triangle_maps(mesh, layout).iter().enumerate() {
            let c = layout.face_chart[f] as usize;
            bad[c] |= map.flipped || map.degenerate;
            let value = Measure::SymmetricDirichlet.evaluate(map, MeasureOptions::default());
            if value.is_finite() {
                energy[c].0 += value * map.area;
                energy[c].1 += map.area;
            }
        }
        for (c, &(weighted, area)) in energy.iter().enumerate() {
            bad[c] |= area > 0.0 && weighted / area > segmentation.max_symmetric_dirichlet;
        }
        for (a, b) in overlapping_pairs_among(mesh, layout, &checked) {
            let (ca, cb) = (layout.face_chart[a as usize], layout.face_chart[b as usize]);
            if ca == cb {
                bad[ca as usize] = true;
                split_seeds[ca as usize].get_or_insert((a, b));
            }
        }
        let splittable: Vec<usize> = (0..layout.chart_count)
            .filter(|&c| fresh[c] && bad[c] && chart_set.charts[c].faces.len() > 1)
            .collect();
        if splittable.is_empty() {
            let mut chart_set = chart_set;
            chart_set.notes.push(format!(
                "segmentation: {} charts after {round} rounds of splitting charts that flipped, \
                 overlapped themselves or exceeded symmetric Dirichlet {}",
                layout.chart_count, segmentation.max_symmetric_dirichlet
            ));
            return Ok((chart_set, result));
        }
        round += 1;
        let mut next_label = labels.iter().max().map_or(0, |m| m + 1);
        for c in splittable {
            let faces = &chart_set.charts[c].faces;
            let new = split_in_two(mesh, topology, faces, split_seeds[c], next_label);
            next_label += 2;
            for (&f, &l) in faces.iter().zip(&new) {
                labels[f as usize] = l;
            }
        }
    }
}
