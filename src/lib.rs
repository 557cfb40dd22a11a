//! uvlab: an interactive UV-unwrapping editor and its headless core.
//!
//! Layers, dependencies pointing down only (see `docs/ARCHITECTURE.md`):
//! - `app` (eframe) and `cli` (clap) on top;
//! - below them, free of egui and wgpu: `unwrap` (the pipeline), `param` (one module per
//!   method), `seams` (cutting, paths), `distortion` (measures, flips, overlaps), `linalg`
//!   (operators and factorizations), `mesh` and `io`.

// Mesh code walks parallel arrays by index (faces, corners, charts); iterator chains over
// several zipped arrays read worse than the index loop clippy would replace.
#![allow(clippy::needless_range_loop)]

pub mod app;
pub mod choice;
pub mod cli;
pub mod distortion;
pub mod fixtures;
pub mod io;
pub mod lessons;
pub mod linalg;
pub mod mesh;
pub mod pack;
pub mod parallel;
pub mod param;
pub mod render;
pub mod seams;
pub mod unwrap;
