//! `uvlab stats FILE [--json]`: the distortion report of the UVs already in a file.

use std::path::PathBuf;

use serde_json::json;

use crate::distortion::{self, Direction, DistortionReport, MeasureOptions};
use crate::mesh::{Topology, UvLayout};

#[derive(Debug, clap::Args)]
pub struct StatsArgs {
    /// A mesh with UVs (.obj with `vt`, .gltf/.glb with TEXCOORD_0).
    pub file: PathBuf,
    #[arg(long)]
    pub json: bool,
    /// Which map the measures are evaluated on.
    #[arg(long, value_enum, default_value_t = Direction::UvToSurface)]
    pub direction: Direction,
    /// Exponent θ of the area-preserving MIPS energy.
    #[arg(long, default_value_t = 1.0)]
    pub amips_theta: f64,
}

pub fn report_json(report: &DistortionReport) -> serde_json::Value {
    let measures: serde_json::Map<String, serde_json::Value> = report
        .measures
        .iter()
        .map(|(name, summary)| (name.clone(), json!(summary)))
        .collect();
    json!({
        "charts": report.charts,
        "direction": report.direction,
        "flipped_triangles": report.flipped_triangles,
        "degenerate_triangles": report.degenerate_triangles,
        "overlapping_pairs": report.overlapping_pairs,
        "uv_area": report.uv_area,
        "inside_unit_square": report.inside_unit_square,
        "measures": measures,
    })
}

pub fn run(args: &StatsArgs) -> anyhow::Result<()> {
    let surface = crate::io::load(&args.file)?;
    let Some(corner_uvs) = surface.corner_uvs.clone() else {
        anyhow::bail!(
            "{}: the file has no UVs (no `vt` in OBJ, no TEXCOORD_0 in glTF); unwrap it first with `uvlab unwrap`",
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
    if args.json {
        let mut value = report_json(&report);
        value["file"] = json!(args.file.display().to_string());
        value["faces"] = json!(surface.mesh.face_count());
        println!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(());
    }
    println!(
        "{}: {} faces in {} charts",
        args.file.display(),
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
    println!(
        "  {:<20} {:>12} {:>12} {:>12} {:>12}",
        "measure", "mean", "median", "p95", "max"
    );
    for (name, s) in &report.measures {
        println!(
            "  {name:<20} {:>12.6} {:>12.6} {:>12.6} {:>12.6}",
            s.mean, s.median, s.p95, s.max
        );
    }
    Ok(())
}
