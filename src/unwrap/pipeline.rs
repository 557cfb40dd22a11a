//! The whole unwrap of one mesh as the editor and `uvlab render` run it: seams, charts,
//! method, packing, then the distortion data the views show.
//!
//! One function, [`compute`], from a [`Settings`] value (small, comparable: what undo and the
//! worker's "newest request wins" compare) to an [`Outcome`]. A cancel flag is checked
//! between stages, so a stale request stops early.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use super::{
    ChartReport, ChartSet, Method, SeamSource, Segmentation, UnwrapError, UnwrapOptions,
    unwrap_with_seams,
};
use crate::distortion::{self, DistortionReport, MeasureOptions, TriangleMap};
use crate::mesh::{Topology, TriMesh, UvLayout};
use crate::pack::{self, PackOptions, PackReport};
use crate::param::{BoundaryShape, BoundarySpacing, Pin};

/// Where seams come from, as the user chooses them.
#[derive(Clone, Debug, PartialEq)]
pub enum Seams {
    /// Cut only what is needed to make disks.
    Auto,
    /// Sharp edges above the angle (degrees), then what else is needed.
    Sharp(f64),
    /// Segmentation into charts.
    Charts,
    /// These edges (topology ids), then what else is needed.
    Edges(Vec<u32>),
}

/// Everything that determines the layout.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub method: Method,
    pub boundary: BoundaryShape,
    pub spacing: BoundarySpacing,
    pub seams: Seams,
    pub pins: Vec<Pin>,
    /// Pack into the unit square after unwrapping.
    pub pack: Option<PackOptions>,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            method: Method::Lscm,
            boundary: BoundaryShape::Circle,
            spacing: BoundarySpacing::ArcLength,
            seams: Seams::Auto,
            pins: Vec::new(),
            pack: Some(PackOptions::default()),
        }
    }
}

/// A layout and what the views and statistics need of it.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub layout: UvLayout,
    /// Seam edges of the mesh (topology ids), sorted.
    pub seam_edges: Vec<u32>,
    pub seam_length: f64,
    pub maps: Vec<TriangleMap>,
    pub overlapping_pairs: Vec<(u32, u32)>,
    pub report: DistortionReport,
    pub packing: Option<PackReport>,
    /// Notes for the user (cuts added, pins chosen, weights clamped).
    pub notes: Vec<String>,
    /// The pins each chart was solved with (vertices of the whole mesh), and whether they were
    /// chosen automatically. Empty for a file's own layout.
    pub chart_pins: Vec<ChartPins>,
    /// The cut mesh and its charts (for live pin drags), when the layout was computed here.
    pub chart_set: Option<Arc<ChartSet>>,
    pub solve_ms: f64,
    pub total_ms: f64,
}

/// The pins of one chart.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ChartPins {
    /// The pins, by vertex of the whole mesh.
    pub pins: Vec<Pin>,
    /// The same pins by vertex of the cut mesh: the copy that was pinned, where a seam split
    /// the vertex.
    pub cut_vertices: Vec<u32>,
    pub automatic: bool,
}

#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    #[error(transparent)]
    Unwrap(#[from] UnwrapError),
    #[error("cancelled")]
    Cancelled,
}

/// Unwraps `mesh` under `settings`. `cancel` is polled between stages.
pub fn compute(
    mesh: &TriMesh,
    topology: &Topology,
    settings: &Settings,
    cancel: &AtomicBool,
) -> Result<Outcome, PipelineError> {
    let start = Instant::now();
    let check = || {
        if cancel.load(Ordering::Relaxed) {
            Err(PipelineError::Cancelled)
        } else {
            Ok(())
        }
    };
    let source = match &settings.seams {
        Seams::Auto => SeamSource::Auto,
        Seams::Sharp(angle) => SeamSource::Sharp(*angle),
        Seams::Charts => SeamSource::Charts(Segmentation::default()),
        Seams::Edges(edges) => SeamSource::Edges(edges.clone()),
    };
    let options = UnwrapOptions {
        method: settings.method,
        boundary: settings.boundary,
        spacing: settings.spacing,
        pins: settings.pins.clone(),
    };
    let (chart_set, mut result) = unwrap_with_seams(mesh, topology, &source, &options)?;
    check()?;
    let keep = pinned_charts(settings.method, &result.charts);
    let packing = settings
        .pack
        .and_then(|options| pack::pack_keeping(mesh, &mut result.layout, options, &keep));
    check()?;
    let mut outcome = describe(mesh, result.layout);
    outcome.seam_edges = chart_set.seam_edges.clone();
    outcome.seam_length = chart_set.seam_length;
    outcome.packing = packing;
    outcome.notes = chart_set.notes.clone();
    outcome.chart_pins = result
        .charts
        .iter()
        .map(|c| ChartPins {
            pins: c
                .diagnostics
                .pins
                .iter()
                .map(|p| Pin {
                    vertex: chart_set.original_vertex[p.vertex as usize],
                    uv: p.uv,
                })
                .collect(),
            cut_vertices: c.diagnostics.pins.iter().map(|p| p.vertex).collect(),
            automatic: c.diagnostics.automatic_pins,
        })
        .collect();
    outcome.chart_set = Some(Arc::new(chart_set));
    for (i, chart) in result.charts.iter().enumerate().take(8) {
        for note in &chart.diagnostics.notes {
            outcome.notes.push(format!("chart {i}: {note}"));
        }
    }
    outcome.solve_ms = result.solve_ms;
    outcome.total_ms = start.elapsed().as_secs_f64() * 1e3;
    Ok(outcome)
}

/// Which charts the user pinned: those stay where their pins put them when packing. Only LSCM
/// honours pins.
pub fn pinned_charts(method: Method, charts: &[ChartReport]) -> Vec<bool> {
    charts
        .iter()
        .map(|c| {
            method == Method::Lscm
                && !c.diagnostics.automatic_pins
                && !c.diagnostics.pins.is_empty()
        })
        .collect()
}

/// The distortion data of an existing layout (a file's own UVs).
pub fn describe(mesh: &TriMesh, layout: UvLayout) -> Outcome {
    let maps = distortion::triangle_maps(mesh, &layout);
    let overlapping_pairs = distortion::overlapping_pairs(mesh, &layout);
    let mut report = distortion::report_from_maps(mesh, &layout, &maps, MeasureOptions::default());
    report.overlapping_pairs = Some(overlapping_pairs.len());
    Outcome {
        layout,
        seam_edges: Vec::new(),
        seam_length: 0.0,
        maps,
        overlapping_pairs,
        report,
        packing: None,
        notes: Vec::new(),
        chart_pins: Vec::new(),
        chart_set: None,
        solve_ms: 0.0,
        total_ms: 0.0,
    }
}
