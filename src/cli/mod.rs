//! The command line: `uvlab info|unwrap|stats|pack|render …`, or the editor when no subcommand is
//! given. Errors from the core reach the user here as one `error: …` line and exit status 2.

mod compare;
mod info;
mod lesson;
mod lesson_plot;
mod pack;
pub mod render;
pub mod settings_args;
mod stats;
mod unwrap;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use crate::mesh::{SurfaceWithAttributes, Topology};
use crate::unwrap::Settings;
use crate::unwrap::session::{self, SessionView};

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
    /// Repack the charts already in a file into the unit square, keeping their shapes.
    Pack(pack::PackArgs),
    /// Render the 3D view, the UV layout or both to a PNG, headless.
    Render(render::RenderArgs),
    /// Write a lesson's figures (PNG) and numbers (JSON, Markdown) into a folder, for slides.
    Lesson(lesson::LessonArgs),
}

/// Runs the command line; returns the process exit status (2 on any error).
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Info(args)) => info::run(&args),
        Some(Command::Unwrap(args)) => unwrap::run(&args),
        Some(Command::Stats(args)) => stats::run(&args),
        Some(Command::Pack(args)) => pack::run(&args),
        Some(Command::Render(args)) => render::run(&args),
        Some(Command::Lesson(args)) => lesson::run(&args),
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

/// `path` as messages show it: `.` and `..` resolved lexically (`a/../b/m.obj` is `b/m.obj`).
pub fn shown(path: &Path) -> PathBuf {
    crate::io::normalized_path(path)
}

/// A mesh loaded for `unwrap` or `render`, from a mesh file or from a session.
pub struct LoadedInput {
    /// The mesh file as the user named it (or the session's name for it).
    pub mesh_name: String,
    /// The session file, when the input came from one.
    pub session: Option<PathBuf>,
    pub surface: SurfaceWithAttributes,
    pub topology: Topology,
    pub settings: Settings,
    /// The session's cameras and look.
    pub view: Option<SessionView>,
    pub load_ms: f64,
    pub topology_ms: f64,
}

impl LoadedInput {
    /// The file messages name: the session when there is one, else the mesh.
    pub fn shown_path(&self) -> PathBuf {
        match &self.session {
            Some(session) => shown(session),
            None => PathBuf::from(&self.mesh_name),
        }
    }
}

/// Loads `input` (settings from `settings_args`) or `session` (its own settings) the one way
/// both commands do: warnings on stderr, duplicate faces dropped, topology built.
pub fn load_input(
    input: Option<&Path>,
    session_path: Option<&Path>,
    settings_args: &settings_args::SettingsArgs,
) -> anyhow::Result<LoadedInput> {
    let start = Instant::now();
    if let Some(session_path) = session_path {
        let loaded = session::load(session_path)?;
        if let Some(warning) = &loaded.mesh_changed {
            eprintln!("warning: {warning}");
        }
        let mesh_name = match &loaded.mesh_path {
            Some(path) => shown(path).display().to_string(),
            None => session::BUILTIN_MESH.to_string(),
        };
        for warning in &loaded.surface.warnings {
            eprintln!("warning: {mesh_name}: {warning}");
        }
        return Ok(LoadedInput {
            mesh_name,
            session: Some(session_path.to_path_buf()),
            surface: loaded.surface,
            topology: loaded.topology,
            settings: loaded.settings,
            view: loaded.view,
            load_ms: start.elapsed().as_secs_f64() * 1e3,
            topology_ms: 0.0,
        });
    }
    let Some(input) = input else {
        anyhow::bail!("give a mesh, or --session FILE");
    };
    let surface = crate::io::load(input)?;
    let load_ms = start.elapsed().as_secs_f64() * 1e3;
    let topology_start = Instant::now();
    let (surface, topology) = crate::unwrap::pipeline::prepare(surface);
    let topology_ms = topology_start.elapsed().as_secs_f64() * 1e3;
    let mesh_name = shown(input).display().to_string();
    for warning in &surface.warnings {
        eprintln!("warning: {mesh_name}: {warning}");
    }
    let settings = settings_args.settings(input, &surface, &topology)?;
    Ok(LoadedInput {
        mesh_name,
        session: None,
        surface,
        topology,
        settings,
        view: None,
        load_ms,
        topology_ms,
    })
}
