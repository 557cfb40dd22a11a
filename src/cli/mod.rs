//! The command line: `uvlab info|unwrap|stats|render …`, or the editor when no subcommand is
//! given. Errors from the core reach the user here as one `error: …` line and exit status 2.

mod info;
pub mod render;
mod stats;
mod unwrap;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// uvlab: UV unwrapping with hand-painted seams, pins, live distortion heatmaps.
#[derive(Debug, Parser)]
#[command(name = "uvlab", version, about, args_conflicts_with_subcommands = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// A mesh (.obj, .gltf, .glb) to open in the editor; without one, the built-in mug opens.
    pub file: Option<PathBuf>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print a mesh's topology and every validation finding.
    Info(info::InfoArgs),
    /// Unwrap a mesh: parametrize each chart and write the mesh with UVs.
    Unwrap(unwrap::UnwrapArgs),
    /// Print the distortion report of the UVs in a file.
    Stats(stats::StatsArgs),
    /// Render the 3D view, the UV layout or both to a PNG, headless.
    Render(render::RenderArgs),
}

/// Runs the command line; returns the process exit status (2 on any error).
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Info(args)) => info::run(&args),
        Some(Command::Unwrap(args)) => unwrap::run(&args),
        Some(Command::Stats(args)) => stats::run(&args),
        Some(Command::Render(args)) => render::run(&args),
        None => crate::app::run(cli.file),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::from(2)
        }
    }
}
