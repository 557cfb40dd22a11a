//! Solved charts kept between solves, so an edit re-solves only the charts it touched.
//!
//! A chart's solve depends on its own mesh, its pins and the method's options, nothing else
//! (`super::methods`). So a chart is looked up by exactly those: its faces in the whole mesh,
//! its triangles in its own numbering (which fix its cut: a seam inside the chart splits a
//! vertex and changes them) and its pins, bit for bit, under one [`SolveOptions`]. A chart
//! found is the bytes a fresh solve would give, so a layout made from the cache is the layout
//! a fresh [`super::pipeline::compute`] gives.
//!
//! One cache belongs to one mesh: the caller keeps a cache per mesh (the editor's worker drops
//! it with the mesh). Each [`super::pipeline::compute`] is one generation; charts not used in
//! it are dropped at its end, so the cache holds one layout's charts at most (plus, during a
//! segmentation, the charts of its rounds). A chart whose iterations were stopped early by the
//! user is used within its generation only: the next solve runs it in full.

use std::collections::BTreeMap;

use glam::DVec2;

use super::settings::{Iterative, Method, Settings};
use crate::param::{BoundaryShape, BoundarySpacing, Diagnostics, Pin};

/// A solved chart: its per-corner UVs (before charts are laid side by side) and diagnostics.
pub type CachedChart = (Vec<DVec2>, Diagnostics);

/// What a chart's solve depends on besides the chart: the method and its options.
#[derive(Clone, Debug, PartialEq)]
struct SolveOptions {
    method: Method,
    boundary: BoundaryShape,
    spacing: BoundarySpacing,
    iterative: Iterative,
}

impl SolveOptions {
    fn of(settings: &Settings) -> Self {
        Self {
            method: settings.method,
            boundary: settings.boundary,
            spacing: settings.spacing,
            iterative: settings.iterative,
        }
    }
}

/// A chart as its solve sees it: faces, triangles in the chart's numbering, pins (vertex and
/// the bits of its UV).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct ChartKey {
    faces: Vec<u32>,
    triangles: Vec<[u32; 3]>,
    pins: Vec<(u32, u64, u64)>,
}

impl ChartKey {
    pub fn new(chart: &super::Chart, pins: &[Pin]) -> Self {
        Self {
            faces: chart.faces.clone(),
            triangles: chart.mesh.triangles.clone(),
            pins: pins
                .iter()
                .map(|p| (p.vertex.0, p.uv.x.to_bits(), p.uv.y.to_bits()))
                .collect(),
        }
    }
}

struct Entry {
    chart: CachedChart,
    /// The generation that last used it.
    used: u64,
    /// The generation that solved it.
    made: u64,
    /// Its iterations were stopped by the user: not a full solve.
    stopped: bool,
}

/// Solved charts of one mesh under one set of method options.
#[derive(Default)]
pub struct ChartCache {
    options: Option<SolveOptions>,
    entries: BTreeMap<ChartKey, Entry>,
    generation: u64,
    /// Charts solved in this generation, and taken from the cache.
    pub solved: usize,
    pub reused: usize,
    /// The cut of each region of the last seams (`super::region_cut`), whatever the method.
    pub regions: super::region_cut::RegionCuts,
    /// Each chart's own overlaps, under its solved UVs.
    pub overlaps: crate::distortion::chart_overlaps::ChartOverlaps,
    /// The cells of the charts the last pack kept where they were.
    pub obstacles: crate::pack::ObstacleCache,
}

impl ChartCache {
    pub fn new() -> Self {
        Self::default()
    }

    /// Starts a solve under `settings`: other method options than the cache's empty it, and
    /// charts stopped early are forgotten.
    pub fn begin(&mut self, settings: &Settings) {
        let options = SolveOptions::of(settings);
        if self.options.as_ref() != Some(&options) {
            self.entries.clear();
            self.options = Some(options);
        }
        self.entries.retain(|_, e| !e.stopped);
        self.generation += 1;
        self.solved = 0;
        self.reused = 0;
    }

    /// Drops the charts this generation did not use.
    pub fn end(&mut self) {
        let generation = self.generation;
        self.entries.retain(|_, e| e.used == generation);
    }

    pub fn contains(&self, key: &ChartKey) -> bool {
        self.entries.contains_key(key)
    }

    /// The chart, marked used in this generation.
    pub fn get(&mut self, key: &ChartKey) -> Option<&CachedChart> {
        let generation = self.generation;
        self.entries.get_mut(key).map(|e| {
            e.used = generation;
            &e.chart
        })
    }

    /// Whether the chart was solved in this generation (not found from an earlier one).
    pub fn solved_now(&self, key: &ChartKey) -> bool {
        self.entries
            .get(key)
            .is_some_and(|e| e.made == self.generation)
    }

    pub fn insert(&mut self, key: ChartKey, chart: CachedChart, stopped: bool) {
        let used = self.generation;
        self.entries.insert(
            key,
            Entry {
                chart,
                used,
                made: used,
                stopped,
            },
        );
    }
}
