//! `uvlab unwrap IN -o OUT [settings…] [--report FILE]`, or `uvlab unwrap --session S -o OUT`.
//!
//! Both load the mesh the same way, run [`pipeline::compute`] and write one report schema
//! ([`crate::unwrap::report`]).

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context as _;

use super::settings_args::SettingsArgs;
use crate::distortion::Measure;
use crate::io::{self, ExportData};
use crate::unwrap::pipeline::{self, Progress};
use crate::unwrap::report::{self, Files, IoTimings};

#[derive(Debug, clap::Args)]
pub struct UnwrapArgs {
    /// The mesh to unwrap (.obj, .gltf, .glb).
    #[arg(required_unless_present = "session")]
    pub input: Option<PathBuf>,
    /// Apply a session file (.uvlab): its mesh, seams, pins, method and options; the other
    /// unwrap options are then ignored.
    #[arg(long, conflicts_with = "input")]
    pub session: Option<PathBuf>,
    /// Where to write the mesh with UVs; the format follows the extension.
    #[arg(short, long)]
    pub output: PathBuf,
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Write a JSON report (settings, timings, charts, distortion) here.
    #[arg(long)]
    pub report: Option<PathBuf>,
}

pub fn run(args: &UnwrapArgs) -> anyhow::Result<()> {
    let total = Instant::now();
    let loaded = super::load_input(
        args.input.as_deref(),
        args.session.as_deref(),
        &args.settings,
    )?;
    let shown = loaded.shown_path();
    let mesh = &loaded.surface.mesh;
    let outcome = pipeline::compute(mesh, &loaded.topology, &loaded.settings, &Progress::none())
        .with_context(|| format!("{}: cannot unwrap", shown.display()))?;
    for note in &outcome.notes {
        eprintln!("note: {}: {note}", shown.display());
    }
    let write_start = Instant::now();
    io::save(
        &args.output,
        &ExportData {
            mesh,
            corner_uvs: Some(&outcome.layout.corner_uvs),
            face_charts: Some(&outcome.layout.face_chart),
            corner_normals: loaded.surface.corner_normals.as_deref(),
        },
    )?;
    let write_ms = write_start.elapsed().as_secs_f64() * 1e3;
    let report = &outcome.report;
    println!(
        "{}: {} charts with {} in {:.1} ms (solve {:.1} ms); {} pins, {} flipped, {} overlapping \
         pairs, mean conformal ratio {:.4}, mean symmetric Dirichlet {:.4}",
        super::shown(&args.output).display(),
        outcome.layout.chart_count,
        loaded.settings.method.name(),
        total.elapsed().as_secs_f64() * 1e3,
        outcome.timings.solve,
        loaded.settings.pins.len(),
        report.flipped_triangles,
        outcome.overlapping_pairs.len(),
        report.measure(Measure::ConformalRatio).mean,
        report.measure(Measure::SymmetricDirichlet).mean,
    );
    if let Some(path) = &args.report {
        let files = Files {
            input: loaded.mesh_name.clone(),
            session: args
                .session
                .as_deref()
                .map(|p| super::shown(p).display().to_string()),
            output: super::shown(&args.output).display().to_string(),
        };
        let io_timings = IoTimings {
            load: loaded.load_ms,
            topology: loaded.topology_ms,
            write: write_ms,
        };
        let value = report::build(
            files,
            &loaded.settings,
            &outcome,
            mesh.total_area(),
            io_timings,
        );
        io::write_atomically(path, serde_json::to_string_pretty(&value)?.as_bytes())
            .with_context(|| format!("{}: cannot write the report", path.display()))?;
    }
    Ok(())
}
