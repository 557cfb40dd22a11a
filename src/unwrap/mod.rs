//! The unwrap pipeline: seams → charts → per-chart method → packing → UVs and report.
//!
//! - [`settings`]: the one [`Settings`] type every caller fills in;
//! - [`pipeline`]: [`pipeline::compute`], the only entry, from settings to an [`pipeline::Outcome`];
//! - [`charts`]: cutting into disks and solving each with its method;
//! - [`segmentation`]: automatic charts;
//! - [`report`]: the one JSON report schema, built from an outcome;
//! - [`session`]: session files (`.uvlab`).

mod area_parts;
pub mod chart_cache;
mod chart_merging;
mod chart_pieces;
pub mod charts;
mod flaps;
pub mod island_moves;
pub mod iterates;
pub mod kept_uvs;
mod methods;
mod packing_splits;
pub mod pipeline;
pub mod region_cut;
pub mod report;
pub mod segmentation;
pub mod session;
pub mod settings;
pub mod stitch;
pub mod straighten;

pub use charts::{Chart, ChartReport, ChartSet};
pub use settings::{Iterative, Method, SeamChoice, Segmentation, Settings, SettingsError};

use crate::param::ParamError;

#[derive(Debug, thiserror::Error)]
pub enum UnwrapError {
    #[error("{0}")]
    NotDisks(String),
    #[error("pin on vertex {vertex}, but the mesh has {count} vertices")]
    PinOutOfRange {
        vertex: crate::mesh::VertexId,
        count: usize,
    },
    #[error("pin on vertex {0}, which no face uses")]
    PinOnUnusedVertex(crate::mesh::VertexId),
    #[error("island move on face {face}, but the mesh has {count} faces")]
    MoveOutOfRange { face: u32, count: usize },
    #[error("kept UVs on face {face}, but the mesh has {count} faces")]
    KeptOutOfRange { face: u32, count: usize },
    #[error("chart {chart} ({faces} faces): {cause}")]
    Chart {
        chart: usize,
        faces: usize,
        cause: ParamError,
    },
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// The caller cancelled the computation (between charts or between iterations).
    #[error("cancelled")]
    Cancelled,
}
