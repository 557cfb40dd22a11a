//! `uvlab pack IN -o OUT`: repacks the charts already in a file (from Blender, xatlas or
//! uvlab) into the unit square without changing their shapes.
//!
//! A chart is a UV island: faces joined through vertices with the same UVs on both sides
//! ([`UvLayout::islands_of_corner_uvs`]), so nothing welded in UV comes apart. Each is moved,
//! turned and scaled as a whole, so angles and proportions inside it stay as they were; by
//! default each is also scaled to its surface area (one texel density for all), which
//! `--keep-scale` leaves out. The mesh is written back as it was read, faces and vertices in
//! the same order, with only the UVs new.

use std::path::PathBuf;

use anyhow::Context as _;
use serde_json::json;

use crate::io::{self, ExportData};
use crate::mesh::UvLayout;
use crate::pack::{PackOptions, pack};

#[derive(Debug, clap::Args)]
pub struct PackArgs {
    /// A mesh with UVs (.obj with `vt`, .gltf/.glb with TEXCOORD_0).
    pub input: PathBuf,
    /// Where to write the mesh with the repacked UVs; the format follows the extension.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Gap between charts, in texels of --texture-size (0 to a quarter of it).
    #[arg(long, default_value_t = 4.0, value_parser = super::settings_args::finite_in(0.0, 16384.0))]
    pub margin: f64,
    /// Texture size the margin is measured in, texels (1 to 65536).
    #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..=65536))]
    pub texture_size: u32,
    /// Keep every chart's orientation (for textures with a direction): no turning.
    #[arg(long)]
    pub no_rotate: bool,
    /// Keep the charts' sizes relative to one another, as the file has them, instead of
    /// giving every chart the same texel density.
    #[arg(long)]
    pub keep_scale: bool,
    /// Write a JSON report (charts, utilization, scale, timings) here.
    #[arg(long)]
    pub report: Option<PathBuf>,
}

pub fn run(args: &PackArgs) -> anyhow::Result<()> {
    let start = std::time::Instant::now();
    let shown_input = super::shown(&args.input);
    let surface = io::load(&args.input)?;
    for warning in &surface.warnings {
        eprintln!("warning: {}: {warning}", shown_input.display());
    }
    let Some(corner_uvs) = surface.corner_uvs.clone() else {
        anyhow::bail!(
            "{}: the file has no UVs to repack (every face corner needs one: `vt` in OBJ, \
             TEXCOORD_0 in glTF); make charts first with `uvlab unwrap`",
            shown_input.display()
        );
    };
    if args.margin > args.texture_size as f64 / 4.0 {
        anyhow::bail!(
            "--margin {} is more than a quarter of --texture-size {}: no chart would fit; give a \
             smaller margin or a larger texture",
            args.margin,
            args.texture_size
        );
    }
    let mesh = &surface.mesh;
    let mut layout = UvLayout::islands_of_corner_uvs(mesh, corner_uvs);
    let options = PackOptions {
        margin_texels: args.margin,
        texture_size: args.texture_size,
        allow_rotation: !args.no_rotate,
        keep_chart_scale: args.keep_scale,
    };
    let pack_start = std::time::Instant::now();
    let packed = pack(mesh, &mut layout, options);
    let pack_ms = pack_start.elapsed().as_secs_f64() * 1e3;
    if let Some(note) = packed.margin_note(&options, layout.chart_count) {
        eprintln!("note: {}: {note}", shown_input.display());
    }
    io::save(
        &args.output,
        &ExportData {
            mesh,
            corner_uvs: Some(&layout.corner_uvs),
            face_charts: Some(&layout.face_chart),
            corner_normals: surface.corner_normals.as_deref(),
        },
    )?;
    let shown_output = super::shown(&args.output);
    println!(
        "{}: {} charts repacked in {:.1} ms (pack {:.1} ms), utilization {:.3}",
        shown_output.display(),
        layout.chart_count,
        start.elapsed().as_secs_f64() * 1e3,
        pack_ms,
        packed.utilization,
    );
    if let Some(path) = &args.report {
        let value = json!({
            "input": shown_input.display().to_string(),
            "output": shown_output.display().to_string(),
            "faces": mesh.face_count(),
            "chart_count": layout.chart_count,
            "options": options,
            "packing": packed,
            "timings_ms": {
                "pack": pack_ms,
                "total": start.elapsed().as_secs_f64() * 1e3,
            },
        });
        io::write_atomically(path, serde_json::to_string_pretty(&value)?.as_bytes())
            .with_context(|| format!("{}: cannot write the report", path.display()))?;
    }
    Ok(())
}
