//! The one JSON report schema (`--report FILE`), built from an [`Outcome`].
//!
//! `uvlab unwrap` (with a mesh or a session) writes it; its fields are documented in
//! `docs/REPORT.md`. The settings are echoed, with the `uvlab` version that made the layout, so
//! a report says how to make its layout again.

use serde::Serialize;

use super::Settings;
use super::charts::ChartReport;
use super::pipeline::{Outcome, StageTimings};
use crate::distortion::DistortionReport;
use crate::pack::PackReport;

/// The report's schema version: bumped when a field changes meaning or goes away.
pub const SCHEMA: u32 = 2;

/// Where the layout came from and went.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Files {
    /// The mesh that was unwrapped.
    pub input: String,
    /// The session applied, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub session: Option<String>,
    pub output: String,
}

/// Times outside [`super::pipeline::compute`], in milliseconds.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct IoTimings {
    pub load: f64,
    pub topology: f64,
    pub write: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct Seams {
    pub edges: usize,
    /// Total 3D length of the seams.
    pub length: f64,
    /// The length over √(surface area), comparable across meshes.
    pub length_over_sqrt_area: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct Timings {
    pub load: f64,
    pub topology: f64,
    #[serde(flatten)]
    pub stages: StageTimings,
    pub write: f64,
}

/// The report as written.
#[derive(Clone, Debug, Serialize)]
pub struct Report<'a> {
    pub schema: u32,
    /// The uvlab version that made the layout.
    pub uvlab: &'static str,
    #[serde(flatten)]
    pub files: Files,
    pub settings: &'a Settings,
    /// How many pins the settings held (their positions are in the pins file or session).
    pub pins: usize,
    pub chart_count: usize,
    pub notes: &'a [String],
    pub packing: Option<PackReport>,
    pub seams: Seams,
    pub charts: &'a [ChartReport],
    pub timings_ms: Timings,
    pub distortion: &'a DistortionReport,
}

/// The report of `outcome`, made under `settings`, for a mesh of `surface_area`.
pub fn build<'a>(
    files: Files,
    settings: &'a Settings,
    outcome: &'a Outcome,
    surface_area: f64,
    io: IoTimings,
) -> Report<'a> {
    Report {
        schema: SCHEMA,
        uvlab: env!("CARGO_PKG_VERSION"),
        files,
        settings,
        pins: settings.pins.len(),
        chart_count: outcome.layout.chart_count,
        notes: &outcome.notes,
        packing: outcome.packing,
        seams: Seams {
            edges: outcome.seam_edges.len(),
            length: outcome.seam_length,
            length_over_sqrt_area: outcome.seam_length / surface_area.sqrt().max(1e-300),
        },
        charts: &outcome.charts,
        timings_ms: Timings {
            load: io.load,
            topology: io.topology,
            stages: outcome.timings,
            write: io.write,
        },
        distortion: &outcome.report,
    }
}
