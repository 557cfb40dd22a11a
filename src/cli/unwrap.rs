//! `uvlab unwrap IN -o OUT [--method …] [--boundary …] [--spacing …] [--pins FILE] [--report FILE]`

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context as _;
use serde_json::json;

use crate::distortion::{self, Measure, MeasureOptions};
use crate::io::{self, ExportData};
use crate::mesh::Topology;
use crate::pack;
use crate::param::{BoundaryShape, BoundarySpacing};
use crate::unwrap::pipeline;
use crate::unwrap::{self, Method, SeamSource, UnwrapOptions};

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
    #[arg(long, value_enum, default_value_t = Method::Lscm)]
    pub method: Method,
    /// Boundary shape of the fixed-boundary methods.
    #[arg(long, value_enum, default_value_t = BoundaryShape::Circle)]
    pub boundary: BoundaryShape,
    /// Boundary spacing of the fixed-boundary methods.
    #[arg(long, value_enum, default_value_t = BoundarySpacing::ArcLength)]
    pub spacing: BoundarySpacing,
    /// Seams: none, auto (cut to disks), charts (segment into near-flat charts), sharp (edges
    /// sharper than --angle, then auto), keep (the input's UV seams, then auto), or a file with
    /// one edge `VA VB` a line (then auto).
    #[arg(long, default_value = "none")]
    pub seams: String,
    /// Dihedral angle in degrees above which an edge counts as sharp (--seams sharp).
    #[arg(long, default_value_t = 60.0)]
    pub angle: f64,
    /// Pack all charts into the unit square (scaled to uniform texel density).
    #[arg(long)]
    pub pack: bool,
    /// Gap between packed charts, in texels of --texture-size.
    #[arg(long, default_value_t = 4.0)]
    pub margin: f64,
    /// Texture size the margin is measured in.
    #[arg(long, default_value_t = 1024)]
    pub texture_size: u32,
    /// Pins for LSCM: one `VERTEX U V` a line, vertices 0-based in the input's order.
    #[arg(long)]
    pub pins: Option<PathBuf>,
    /// Write a JSON report (timings, charts, distortion) here.
    #[arg(long)]
    pub report: Option<PathBuf>,
}

/// Drops duplicate faces, saying so on stderr.
fn drop_duplicate_faces(
    surface: crate::mesh::SurfaceWithAttributes,
    input: &std::path::Path,
) -> crate::mesh::SurfaceWithAttributes {
    let (surface, warning) = surface.without_duplicate_faces();
    if let Some(warning) = warning {
        eprintln!("warning: {}: {warning}", input.display());
    }
    surface
}

/// The seams the user asked for.
fn seam_source(
    args: &UnwrapArgs,
    input: &std::path::Path,
    surface: &crate::mesh::SurfaceWithAttributes,
    topology: &Topology,
) -> anyhow::Result<SeamSource> {
    Ok(match args.seams.as_str() {
        "none" => SeamSource::None,
        "auto" => SeamSource::Auto,
        "sharp" => SeamSource::Sharp(args.angle),
        "charts" => SeamSource::Charts(unwrap::Segmentation::default()),
        "keep" => {
            let Some(uvs) = surface.corner_uvs.clone() else {
                anyhow::bail!(
                    "{}: --seams keep needs UVs in the input, and it has none",
                    input.display()
                );
            };
            let layout = crate::mesh::UvLayout::from_corner_uvs(&surface.mesh, topology, uvs);
            SeamSource::Edges(layout.seam_edges(&surface.mesh, topology))
        }
        file => SeamSource::Edges(io::seams_file::load(
            std::path::Path::new(file),
            topology,
            surface.mesh.vertex_count(),
        )?),
    })
}

pub fn run(args: &UnwrapArgs) -> anyhow::Result<()> {
    let input = match (&args.session, &args.input) {
        (Some(session), _) => return run_session(args, session),
        (None, Some(input)) => input,
        (None, None) => anyhow::bail!("give a mesh to unwrap, or --session FILE"),
    };
    let total = Instant::now();
    let surface = io::load(input)?;
    for warning in &surface.warnings {
        eprintln!("warning: {}: {warning}", input.display());
    }
    let load_ms = total.elapsed().as_secs_f64() * 1e3;
    let surface = drop_duplicate_faces(surface, input);
    let mesh = &surface.mesh;
    let topology_start = Instant::now();
    let topology = Topology::build(mesh);
    let topology_ms = topology_start.elapsed().as_secs_f64() * 1e3;
    let pins = match &args.pins {
        Some(path) => io::pins::load(path, mesh.vertex_count())?,
        None => Vec::new(),
    };
    let source = seam_source(args, input, &surface, &topology)?;
    let options = UnwrapOptions {
        method: args.method,
        boundary: args.boundary,
        spacing: args.spacing,
        pins,
    };
    let (chart_set, mut result) = unwrap::unwrap_with_seams(mesh, &topology, &source, &options)
        .with_context(|| format!("{}: cannot unwrap", input.display()))?;
    let pack_start = Instant::now();
    let packing = args.pack.then(|| {
        let pack_options = pack::PackOptions {
            margin_texels: args.margin,
            texture_size: args.texture_size,
            allow_rotation: true,
        };
        pack::pack_keeping(
            mesh,
            &mut result.layout,
            pack_options,
            &pipeline::pinned_charts(args.method, &result.charts),
        )
    });
    let pack_ms = pack_start.elapsed().as_secs_f64() * 1e3;
    for note in &chart_set.notes {
        eprintln!("note: {}: {note}", input.display());
    }

    let distortion_start = Instant::now();
    let report = distortion::report(mesh, &result.layout, MeasureOptions::default(), true);
    let distortion_ms = distortion_start.elapsed().as_secs_f64() * 1e3;

    let write_start = Instant::now();
    io::save(
        &args.output,
        &ExportData {
            mesh,
            corner_uvs: Some(&result.layout.corner_uvs),
            face_charts: Some(&result.layout.face_chart),
            corner_normals: surface.corner_normals.as_deref(),
        },
    )?;
    let write_ms = write_start.elapsed().as_secs_f64() * 1e3;
    let total_ms = total.elapsed().as_secs_f64() * 1e3;

    // Per-chart notes, unless there are many charts (then the report has them).
    if result.charts.len() <= 8 {
        for (i, chart) in result.charts.iter().enumerate() {
            for note in &chart.diagnostics.notes {
                eprintln!("note: chart {i}: {note}");
            }
        }
    }
    println!(
        "{}: {} charts with {} in {:.1} ms (solve {:.1} ms); {} flipped, {} overlapping pairs, \
         mean conformal ratio {:.4}, mean symmetric Dirichlet {:.4}",
        args.output.display(),
        result.charts.len(),
        args.method.name(),
        total_ms,
        result.solve_ms,
        report.flipped_triangles,
        report.overlapping_pairs.unwrap_or(0),
        report.measure(Measure::ConformalRatio).mean,
        report.measure(Measure::SymmetricDirichlet).mean,
    );
    if let Some(path) = &args.report {
        let value = json!({
            "input": input.display().to_string(),
            "output": args.output.display().to_string(),
            "options": options,
            "timings_ms": {
                "load": load_ms,
                "topology": topology_ms,
                "solve": result.solve_ms,
                "pack": pack_ms,
                "distortion": distortion_ms,
                "write": write_ms,
                "total": total_ms,
            },
            "chart_count": result.charts.len(),
            "notes": chart_set.notes,
            "packing": packing,
            "seams": {
                "edges": chart_set.seam_edges.len(),
                "length": chart_set.seam_length,
                "length_over_sqrt_area": chart_set.seam_length / mesh.total_area().sqrt(),
            },
            "charts": result.charts,
            "distortion": super::stats::report_json(&report),
        });
        io::write_atomically(path, serde_json::to_string_pretty(&value)?.as_bytes())
            .with_context(|| format!("{}: cannot write the report", path.display()))?;
    }
    Ok(())
}

/// `uvlab unwrap --session FILE -o OUT`: the session's mesh and settings through the same
/// pipeline as the editor, so the UVs are the editor's.
fn run_session(args: &UnwrapArgs, session_path: &std::path::Path) -> anyhow::Result<()> {
    let start = Instant::now();
    let loaded = crate::unwrap::session::load(session_path)?;
    if let Some(warning) = &loaded.mesh_changed {
        eprintln!("warning: {warning}");
    }
    let mesh = &loaded.surface.mesh;
    let outcome = pipeline::compute(
        mesh,
        &loaded.topology,
        &loaded.settings,
        &Default::default(),
    )
    .with_context(|| format!("{}: cannot unwrap", session_path.display()))?;
    for note in &outcome.notes {
        eprintln!("note: {}: {note}", session_path.display());
    }
    io::save(
        &args.output,
        &ExportData {
            mesh,
            corner_uvs: Some(&outcome.layout.corner_uvs),
            face_charts: Some(&outcome.layout.face_chart),
            corner_normals: loaded.surface.corner_normals.as_deref(),
        },
    )?;
    let report = &outcome.report;
    println!(
        "{}: {} charts with {} from {} in {:.1} ms; {} pins, {} flipped, {} overlapping pairs, \
         mean conformal ratio {:.4}",
        args.output.display(),
        outcome.layout.chart_count,
        loaded.settings.method.name(),
        session_path.display(),
        start.elapsed().as_secs_f64() * 1e3,
        loaded.settings.pins.len(),
        report.flipped_triangles,
        outcome.overlapping_pairs.len(),
        report.measure(Measure::ConformalRatio).mean,
    );
    if let Some(path) = &args.report {
        let value = json!({
            "session": session_path.display().to_string(),
            "output": args.output.display().to_string(),
            "chart_count": outcome.layout.chart_count,
            "notes": outcome.notes,
            "packing": outcome.packing,
            "seams": { "edges": outcome.seam_edges.len(), "length": outcome.seam_length },
            "timings_ms": { "solve": outcome.solve_ms, "total": outcome.total_ms },
            "distortion": super::stats::report_json(report),
        });
        io::write_atomically(path, serde_json::to_string_pretty(&value)?.as_bytes())
            .with_context(|| format!("{}: cannot write the report", path.display()))?;
    }
    Ok(())
}
