//! uvlab: an interactive UV-unwrapping editor and its headless core.
//!
//! Layers, dependencies pointing down only (see `docs/ARCHITECTURE.md`):
//! - `app` (eframe) and `cli` (clap) on top;
//! - below them, free of egui and wgpu: `param` (one module per method), `linalg` (operators and
//!   factorizations), `mesh` and `io`.

pub mod app;
pub mod cli;
pub mod distortion;
pub mod io;
pub mod linalg;
pub mod mesh;
pub mod param;
pub mod seams;
pub mod unwrap;
