//! `uvlab stats FILE [--json]`: the distortion report of the UVs already in a file.

use std::path::PathBuf;

use serde_json::json;

use super::settings_args::choice;
use crate::distortion::{self, Direction, MeasureOptions};
use crate::mesh::{Topology, UvLayout};

#[derive(Debug, clap::Args)]
pub struct StatsArgs {
    /// A mesh with UVs (.obj with `vt`, .gltf/.glb with TEXCOORD_0).
    pub file: PathBuf,
    #[arg(long)]
    pub json: bool,
    /// Which map the measures are evaluated on.
    #[arg(long, value_parser = choice::<Direction>(), default_value = "uv-to-surface")]
    pub direction: Direction,
    /// Exponent θ of the area-preserving MIPS energy.
    #[arg(long, default_value_t = 1.0)]
    pub amips_theta: f64,
}

pub fn run(args: &StatsArgs) -> anyhow::Result<()> {
    let surface = crate::io::load(&args.file)?;
    // Before anything else: a warning may say why there are no UVs (they were not finite).
    for warning in &surface.warnings {
        eprintln!("warning: {}: {warning}", args.file.display());
    }
    let Some(corner_uvs) = surface.corner_uvs.clone() else {
        anyhow::bail!(
            "{}: the file has no UVs (every face corner needs one: `vt` in OBJ, TEXCOORD_0 in glTF); unwrap it first with `uvlab unwrap`",
            args.file.display()
        );
    };
    let topology = Topology::build(&surface.mesh);
    let layout = UvLayout::from_corner_uvs(&surface.mesh, &topology, corner_uvs);
    let options = MeasureOptions {
        direction: args.direction,
        amips_theta: args.amips_theta,
    };
    let report = distortion::report(&surface.mesh, &layout, options, true);
    let seams = crate::seams::visibility::seam_visibility(&surface.mesh, &layout.corner_uvs);
    if args.json {
        let mut value = serde_json::to_value(&report)?;
        value["seams"] = serde_json::to_value(seams)?;
        value["file"] = json!(args.file.display().to_string());
        value["faces"] = json!(surface.mesh.face_count());
        println!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(());
    }
    println!(
        "{}: {} faces in {} charts",
        super::shown(&args.file).display(),
        surface.mesh.face_count(),
        report.charts
    );
    println!(
        "  {} flipped, {} degenerate, {} overlapping pairs; UV area {:.4}{}",
        report.flipped_triangles,
        report.degenerate_triangles,
        report.overlapping_pairs.unwrap_or(0),
        report.uv_area,
        if report.inside_unit_square {
            ", inside the unit square"
        } else {
            ""
        }
    );
    if seams.seam_length > 0.0 {
        println!(
            "  seams {:.2} × √area long, seen from {:.0} % of directions on average (the surface: {:.0} %)",
            seams.seam_length,
            100.0 * seams.seam_visibility,
            100.0 * seams.surface_visibility
        );
    } else {
        println!("  no seams");
    }
    println!(
        "  {:<20} {:>12} {:>12} {:>12} {:>12}",
        "measure", "mean", "median", "p95", "max"
    );
    for (measure, s) in &report.measures {
        println!(
            "  {:<20} {:>12.6} {:>12.6} {:>12.6} {:>12.6}",
            measure.name(),
            s.mean,
            s.median,
            s.p95,
            s.max
        );
    }
    Ok(())
}
