//! The whole unwrap of one mesh, as every caller runs it: seams, charts, method, packing, then
//! the distortion data the views, the statistics and the report show.
//!
//! One function, [`compute`], from a [`Settings`] value to an [`Outcome`] with the time of each
//! stage. The command line's `unwrap` and `render`, sessions and the editor's worker all call
//! it, so for the same settings they give the same UVs, byte for byte. A cancel flag in the
//! [`Progress`] is checked between stages, so a stale request stops early.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use glam::DVec2;

use super::area_parts::edges_between_parts;
use super::chart_cache::ChartCache;
use super::charts::{ChartReport, ChartSet, SolvedCharts, cut_into_charts_reusing, solve_charts};
use super::island_moves::{self, Affine2, IslandMove};
use super::segmentation::segment_and_solve;
use super::{Method, SeamChoice, Settings, UnwrapError};
use crate::distortion::chart_overlaps::ChartOverlaps;
use crate::distortion::{self, DistortionReport, MeasureOptions, TriangleMap};
use crate::mesh::{CutVertexId, SurfaceWithAttributes, Topology, TriMesh, UvLayout, VertexId};
use crate::pack::{self, PackReport};
use crate::param::{Iterate, ParamError, Pin};

/// Per-chart notes shown to the user; the report lists all of them.
const CHARTS_WITH_NOTES_SHOWN: usize = 8;

/// One iterate of an iterative method on one chart, as [`Progress::on_iterate`] hears it.
pub struct ChartIterate<'a> {
    /// Which chart, of how many.
    pub chart: usize,
    pub charts: usize,
    /// The chart's faces (input face ids) and its own mesh, which `iterate.uvs` is per vertex of.
    pub faces: &'a [u32],
    pub chart_mesh: &'a TriMesh,
    /// The iterations the method runs at most.
    pub iterations: usize,
    pub iterate: &'a Iterate<'a>,
}

/// What the caller wants to hear while [`compute`] runs, and how it stops it.
#[derive(Clone, Copy, Default)]
pub struct Progress<'a> {
    /// Set by the caller to stop the computation at the next check (between stages, charts
    /// and iterations): [`compute`] then returns [`PipelineError::Cancelled`].
    pub cancel: Option<&'a AtomicBool>,
    /// Set by the caller to end the iterations early: each iterative method keeps the iterate
    /// it has, and [`compute`] finishes with it.
    pub stop_iterating: Option<&'a AtomicBool>,
    /// Called after every accepted iterate of an iterative method.
    pub on_iterate: Option<&'a dyn Fn(&ChartIterate)>,
    /// Called as charts are solved: how many of the charts to solve in this pass are done, of
    /// how many (a segmentation solves one pass per round).
    pub on_charts_solved: Option<&'a dyn Fn(usize, usize)>,
    /// Called as each stage begins.
    pub on_stage: Option<&'a dyn Fn(Stage)>,
}

/// A stage of [`compute`], as [`Progress::on_stage`] hears it begin.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Cutting the mesh along its seams into charts.
    Cutting,
    /// A round of the segmentation: cutting, solving and checking the charts it changed.
    Segmenting {
        round: usize,
    },
    /// Merging neighbouring charts of the segmentation (each union tried is solved).
    Merging,
    /// Cutting charts that fill their convex hulls poorly in two, for packing (each half
    /// tried is solved).
    CuttingForPacking,
    /// Solving the charts.
    Solving,
    Packing,
    /// Measuring the layout's distortion and overlaps.
    Measuring,
}

impl Stage {
    /// What the status bar says.
    pub fn describe(self) -> String {
        match self {
            Stage::Cutting => "Cutting into charts…".to_string(),
            Stage::Segmenting { round } => format!("Segmenting, round {round}…"),
            Stage::Merging => "Merging charts…".to_string(),
            Stage::CuttingForPacking => "Cutting charts for packing…".to_string(),
            Stage::Solving => "Solving…".to_string(),
            Stage::Packing => "Packing…".to_string(),
            Stage::Measuring => "Measuring distortion…".to_string(),
        }
    }

    /// Whether charts are solved in this stage (so a count of them means something).
    pub fn solves_charts(self) -> bool {
        matches!(self, Stage::Segmenting { .. } | Stage::Solving)
    }
}

impl<'a> Progress<'a> {
    /// No cancellation, no reports.
    pub fn none() -> Self {
        Self::default()
    }

    /// Stops when `flag` is set.
    pub fn cancellable(flag: &'a AtomicBool) -> Self {
        Self {
            cancel: Some(flag),
            ..Default::default()
        }
    }

    pub fn cancelled(&self) -> bool {
        self.cancel.is_some_and(|flag| flag.load(Ordering::Relaxed))
    }

    /// Whether iterations should end now (cancelled, or told to stop).
    pub fn iterations_stopped(&self) -> bool {
        self.cancelled()
            || self
                .stop_iterating
                .is_some_and(|f| f.load(Ordering::Relaxed))
    }

    pub(crate) fn stage(&self, stage: Stage) {
        if let Some(report) = self.on_stage {
            report(stage);
        }
    }

    fn check(&self) -> Result<(), PipelineError> {
        if self.cancelled() {
            Err(PipelineError::Cancelled)
        } else {
            Ok(())
        }
    }
}

/// Wall time of each stage of [`compute`], in milliseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct StageTimings {
    /// Cutting along seams, cut to disk and segmentation (without the solves inside it).
    pub seams: f64,
    /// Every chart's solve (assembly, factorization, back-substitution), summed.
    pub solve: f64,
    pub pack: f64,
    /// Triangle maps, every measure's summary and the overlap check.
    pub distortion: f64,
    /// All of [`compute`].
    pub total: f64,
}

/// A layout and what the views, statistics and report need of it.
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
    /// Notes for the user (cuts added, pins chosen, weights clamped), under one rule: every
    /// note of the seams stage, then the notes of the first charts that have any.
    pub notes: Vec<String>,
    /// Each chart's size and its method's diagnostics (pins numbered as in the input mesh).
    pub charts: Vec<ChartReport>,
    /// The pins each chart was solved with (vertices of the whole mesh), and whether they were
    /// chosen automatically. Empty for a file's own layout.
    pub chart_pins: Vec<ChartPins>,
    /// Each chart's map from its solved UVs to the UVs shown (packing's scale, turn and shift,
    /// or the user's move), when the layout was computed here.
    pub chart_placements: Vec<Affine2>,
    /// The cut mesh and its charts (for live pin drags), when the layout was computed here.
    pub chart_set: Option<Arc<ChartSet>>,
    pub timings: StageTimings,
}

/// The pins of one chart.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ChartPins {
    /// The pins, by vertex of the input mesh.
    pub pins: Vec<Pin<VertexId>>,
    /// The same pins by vertex of the cut mesh: the copy that was pinned, where a seam split
    /// the vertex.
    pub cut_vertices: Vec<CutVertexId>,
    pub automatic: bool,
}

#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    #[error(transparent)]
    Unwrap(UnwrapError),
    #[error("cancelled")]
    Cancelled,
}

impl From<UnwrapError> for PipelineError {
    fn from(error: UnwrapError) -> Self {
        match error {
            UnwrapError::Cancelled => PipelineError::Cancelled,
            error => PipelineError::Unwrap(error),
        }
    }
}

/// A loaded surface made ready for [`compute`]: duplicate faces dropped and faces wound
/// against their neighbours flipped (each with a warning, added to the surface's warnings), and
/// the topology built. Every caller loads through this, so they all unwrap the same faces.
pub fn prepare(surface: SurfaceWithAttributes) -> (SurfaceWithAttributes, Topology) {
    let (surface, dropped) = surface.without_duplicate_faces();
    let (mut surface, flipped) = surface.consistently_oriented();
    surface.warnings.extend(dropped);
    surface.warnings.extend(flipped);
    let topology = Topology::build(&surface.mesh);
    (surface, topology)
}

/// The seams of a file's own UVs (`--seams keep`): the edges whose two sides have different
/// corner UVs.
pub fn seams_of_uvs(
    mesh: &TriMesh,
    topology: &Topology,
    corner_uvs: Vec<glam::DVec2>,
) -> SeamChoice {
    let layout = UvLayout::from_corner_uvs(mesh, topology, corner_uvs);
    SeamChoice::Edges {
        edges: layout.seam_edges(mesh, topology),
    }
}

/// Unwraps `mesh` under `settings`: seams, charts, each chart's method, packing, distortion.
///
/// Errors: settings out of range, pins on missing vertices, parts that are not disks under
/// [`SeamChoice::None`], a chart its method cannot solve; [`PipelineError::Cancelled`] when
/// `progress` says stop.
pub fn compute(
    mesh: &TriMesh,
    topology: &Topology,
    settings: &Settings,
    progress: &Progress,
) -> Result<Outcome, PipelineError> {
    compute_reusing(mesh, topology, settings, progress, &mut ChartCache::new())
}

/// [`compute`], taking the charts an earlier solve of the same mesh left in `cache` instead of
/// solving them again (the same bytes: `super::chart_cache`), and leaving this solve's charts
/// there. The editor keeps one cache per mesh, so an edit re-solves only the charts it
/// touched.
pub fn compute_reusing(
    mesh: &TriMesh,
    topology: &Topology,
    settings: &Settings,
    progress: &Progress,
    cache: &mut ChartCache,
) -> Result<Outcome, PipelineError> {
    let start = Instant::now();
    settings.validate().map_err(UnwrapError::from)?;
    if let Some(m) = settings
        .moves
        .iter()
        .find(|m| m.face as usize >= mesh.face_count())
    {
        return Err(PipelineError::Unwrap(UnwrapError::MoveOutOfRange {
            face: m.face,
            count: mesh.face_count(),
        }));
    }
    if let Some(k) = settings
        .kept
        .faces()
        .last()
        .filter(|k| k.face as usize >= mesh.face_count())
    {
        return Err(PipelineError::Unwrap(UnwrapError::KeptOutOfRange {
            face: k.face,
            count: mesh.face_count(),
        }));
    }
    cache.begin(settings);
    let (chart_set, mut solved) = match &settings.seams {
        SeamChoice::Charts(segmentation) => {
            segment_and_solve(mesh, topology, segmentation, settings, progress, cache)?
        }
        seams => cut_and_solve(mesh, topology, seams, settings, progress, cache)?,
    };
    cache.end();
    let seams_ms = elapsed_ms(start) - solved.solve_ms;
    progress.check()?;

    let pack_start = Instant::now();
    if settings.pack.is_some() {
        progress.stage(Stage::Packing);
    }
    // Charts moved by hand take their placement, and packing leaves them (and pinned charts)
    // where they are.
    let solved_uvs = std::mem::take(&mut solved.solved_uvs);
    let moved = island_moves::apply(&mut solved.layout, &solved_uvs, &settings.moves);
    let keep: Vec<bool> = pinned_charts(settings.method, &solved.charts)
        .iter()
        .zip(&moved)
        .map(|(&pinned, &moved)| pinned || moved)
        .collect();
    let packing = settings.pack.and_then(|options| {
        pack::pack_keeping(
            mesh,
            &mut solved.layout,
            options,
            &keep,
            &mut cache.obstacles,
        )
    });
    let chart_placements = placements(&solved.layout, &solved_uvs, &moved, &settings.moves);
    let pack_ms = elapsed_ms(pack_start);
    progress.check()?;

    let distortion_start = Instant::now();
    progress.stage(Stage::Measuring);
    let mut outcome = describe_charts(mesh, solved.layout, &solved_uvs, &mut cache.overlaps);
    let distortion_ms = elapsed_ms(distortion_start);
    outcome.seam_edges = chart_set.seam_edges.clone();
    outcome.seam_length = chart_set.seam_length;
    outcome.packing = packing;
    outcome.notes = chart_set.notes.clone();
    if let (Some(report), Some(options)) = (&outcome.packing, settings.pack)
        && let Some(note) = report.margin_note(&options, outcome.layout.chart_count)
    {
        outcome.notes.push(note);
    }
    // Before the charts' notes: the editor shows the first few.
    if let Some(hint) = folding_hint(settings, &outcome) {
        outcome.notes.push(hint);
    }
    let with_notes: Vec<(usize, &ChartReport)> = solved
        .charts
        .iter()
        .enumerate()
        .filter(|(_, c)| !c.diagnostics.notes.is_empty())
        .collect();
    for (i, chart) in with_notes.iter().take(CHARTS_WITH_NOTES_SHOWN) {
        for note in &chart.diagnostics.notes {
            outcome.notes.push(format!("chart {i}: {note}"));
        }
    }
    if with_notes.len() > CHARTS_WITH_NOTES_SHOWN {
        outcome.notes.push(format!(
            "{} more charts have notes; the report (--report) lists them",
            with_notes.len() - CHARTS_WITH_NOTES_SHOWN
        ));
    }
    outcome.chart_pins = solved
        .charts
        .iter()
        .map(|c| ChartPins {
            pins: c
                .diagnostics
                .pins
                .iter()
                .zip(&c.pin_copies)
                .map(|(p, &copy)| Pin {
                    vertex: chart_set.input_vertex(copy),
                    uv: p.uv,
                })
                .collect(),
            cut_vertices: c.pin_copies.clone(),
            automatic: c.diagnostics.automatic_pins,
        })
        .collect();
    outcome.charts = solved.charts;
    outcome.chart_placements = chart_placements;
    outcome.chart_set = Some(Arc::new(chart_set));
    outcome.timings = StageTimings {
        seams: seams_ms,
        solve: solved.solve_ms,
        pack: pack_ms,
        distortion: distortion_ms,
        total: elapsed_ms(start),
    };
    Ok(outcome)
}

/// Each chart's map from `solved_uvs` to the layout's UVs: the move itself for a chart moved by
/// hand, the fitted one for the others.
fn placements(
    layout: &UvLayout,
    solved_uvs: &[DVec2],
    moved: &[bool],
    moves: &[IslandMove],
) -> Vec<Affine2> {
    let mut placements = island_moves::chart_placements(layout, solved_uvs);
    for m in moves {
        let chart = layout.face_chart[m.face as usize] as usize;
        if moved[chart] {
            placements[chart] = m.transform;
        }
    }
    placements
}

/// Which charts the user pinned: those stay where their pins put them when packing. Only
/// methods that use pins honour them.
pub fn pinned_charts(method: Method, charts: &[ChartReport]) -> Vec<bool> {
    charts
        .iter()
        .map(|c| {
            method.uses_pins() && !c.diagnostics.automatic_pins && !c.diagnostics.pins.is_empty()
        })
        .collect()
}

/// Cuts the mesh along `seams` (and the kept charts' borders) into disks and solves them.
/// Charts whose triangles with area meet only through triangles with no area are cut there
/// and solved again (`super::area_parts`; unless the seams are `None`, which asks for no cut).
fn cut_and_solve(
    mesh: &TriMesh,
    topology: &Topology,
    seams: &SeamChoice,
    settings: &Settings,
    progress: &Progress,
    cache: &mut ChartCache,
) -> Result<(ChartSet, SolvedCharts), PipelineError> {
    progress.stage(Stage::Cutting);
    let mut extra = settings.kept.seams(mesh, topology);
    let mut chart_set = cut_into_charts_reusing(mesh, topology, seams, &extra, &mut cache.regions)?;
    progress.check()?;
    progress.stage(Stage::Solving);
    let solve = |chart_set: &ChartSet, cache: &mut ChartCache| {
        solve_charts(
            &chart_set.cut_mesh,
            &chart_set.charts,
            settings,
            cache,
            progress,
        )
    };
    let solved = match solve(&chart_set, cache) {
        Err(UnwrapError::Chart {
            cause: ParamError::JoinedByNoArea { .. },
            ..
        }) if *seams != SeamChoice::None => {
            let (apart, charts_cut) = edges_between_parts(topology, &chart_set.charts);
            extra.extend_from_slice(&apart);
            extra.sort_unstable();
            extra.dedup();
            // The cut's own notes (non-manifold edges) come again with the new cut.
            chart_set = cut_into_charts_reusing(mesh, topology, seams, &extra, &mut cache.regions)?;
            let (whose, they) = if charts_cut == 1 {
                ("a chart's".to_string(), "it was")
            } else {
                (format!("{charts_cut} charts'"), "they were")
            };
            chart_set.notes.push(format!(
                "{whose} triangles with area met only through triangles with no area, which \
                 hold nothing in place: {they} cut there ({} edge{}), making {} charts in all",
                apart.len(),
                if apart.len() == 1 { "" } else { "s" },
                chart_set.charts.len()
            ));
            solve(&chart_set, cache)?
        }
        other => other?,
    };
    Ok((chart_set, solved.0))
}

/// A note for a layout whose charts fold over themselves (flipped triangles, or pairs of one
/// chart that overlap) when the seams were not chosen by segmenting, which splits charts until
/// none does: LSCM on a disk with a spike, say, is not injective, and the defaults say only
/// how many pairs overlap.
fn folding_hint(settings: &Settings, outcome: &Outcome) -> Option<String> {
    if matches!(settings.seams, SeamChoice::Charts(_)) {
        return None;
    }
    let chart = |f: u32| outcome.layout.face_chart[f as usize];
    let folded_pairs = outcome
        .overlapping_pairs
        .iter()
        .filter(|&&(a, b)| chart(a) == chart(b))
        .count();
    let flipped = outcome.report.flipped_triangles;
    if folded_pairs == 0 && flipped == 0 {
        return None;
    }
    let plural = |n: usize| if n == 1 { "" } else { "s" };
    Some(format!(
        "{flipped} flipped triangle{} and {folded_pairs} overlapping pair{} inside charts: {} \
         folded them over themselves; segmenting into charts (--seams charts, or Segment in \
         the editor) splits charts until none flips or overlaps",
        plural(flipped),
        plural(folded_pairs),
        settings.method.name()
    ))
}

/// The distortion data of an existing layout (a file's own UVs).
pub fn describe(mesh: &TriMesh, layout: UvLayout) -> Outcome {
    let start = Instant::now();
    let overlapping_pairs = distortion::overlapping_pairs(mesh, &layout);
    let (maps, report) = measured(mesh, &layout);
    describe_measured(layout, maps, report, overlapping_pairs, start)
}

/// [`describe`] for a layout of charts solved as `solved` (per corner), its overlaps found chart
/// by chart, those of charts found before taken from `overlaps`. The overlaps are searched on
/// one thread while the triangles are measured on another: neither depends on the other.
fn describe_charts(
    mesh: &TriMesh,
    layout: UvLayout,
    solved: &[DVec2],
    overlaps: &mut ChartOverlaps,
) -> Outcome {
    let start = Instant::now();
    let (overlapping_pairs, (maps, report)) = std::thread::scope(|scope| {
        let measuring = scope.spawn(|| measured(mesh, &layout));
        let pairs = overlaps.pairs(mesh, &layout, solved);
        (pairs, measuring.join().expect("measuring does not panic"))
    });
    describe_measured(layout, maps, report, overlapping_pairs, start)
}

/// The triangle maps of `layout` and every measure's summary.
fn measured(mesh: &TriMesh, layout: &UvLayout) -> (Vec<TriangleMap>, DistortionReport) {
    let maps = distortion::triangle_maps(mesh, layout);
    let report = distortion::report_from_maps(mesh, layout, &maps, MeasureOptions::default());
    (maps, report)
}

/// The outcome of a layout measured since `start`, with no seams, charts or packing of its own.
fn describe_measured(
    layout: UvLayout,
    maps: Vec<TriangleMap>,
    mut report: DistortionReport,
    overlapping_pairs: Vec<(u32, u32)>,
    start: Instant,
) -> Outcome {
    report.overlapping_pairs = Some(overlapping_pairs.len());
    let distortion_ms = elapsed_ms(start);
    Outcome {
        layout,
        seam_edges: Vec::new(),
        seam_length: 0.0,
        maps,
        overlapping_pairs,
        report,
        packing: None,
        notes: Vec::new(),
        charts: Vec::new(),
        chart_pins: Vec::new(),
        chart_placements: Vec::new(),
        chart_set: None,
        timings: StageTimings {
            distortion: distortion_ms,
            total: distortion_ms,
            ..Default::default()
        },
    }
}

fn elapsed_ms(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e3
}
