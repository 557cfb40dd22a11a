//! `uvlab render IN -o OUT.png [--view 3d|uv|split] [--shading …] [--measure NAME]
//! [--method M] [--seams …] [--size WxH]`: the editor's renderer, headless.
//!
//! Without `--method`, a file with UVs is shown with its own; otherwise (or without UVs) the
//! mesh is unwrapped first (`--seams auto` and LSCM by default), and packed. Same input, same
//! PNG bytes: the solvers, the packer and the software rasterizer are deterministic.

use std::path::PathBuf;

use anyhow::Context as _;

use crate::distortion::Measure;
use crate::io;
use crate::mesh::{Topology, UvLayout};
use crate::render::headless::Headless;
use crate::render::scene::{self, FaceMarks, HeatRange, HeatScale};
use crate::render::{GpuMesh, OrbitCamera, Shading, Style, UvCamera, View, Viewport};
use crate::unwrap::Method;
use crate::unwrap::pipeline::{self, Seams, Settings};

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ViewChoice {
    #[value(name = "3d")]
    Surface,
    Uv,
    Split,
}

#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// The mesh (.obj, .gltf, .glb).
    #[arg(required_unless_present = "session")]
    pub input: Option<PathBuf>,
    /// Render a session (.uvlab): its mesh, seams, pins, method, options and cameras.
    #[arg(long, conflicts_with = "input")]
    pub session: Option<PathBuf>,
    /// The PNG to write.
    #[arg(short, long)]
    pub output: PathBuf,
    #[arg(long, value_enum, default_value_t = ViewChoice::Split)]
    pub view: ViewChoice,
    #[arg(long, value_enum, default_value_t = Shading::Checker)]
    pub shading: Shading,
    /// The measure of the heatmap.
    #[arg(long, value_enum, default_value_t = Measure::ConformalRatio)]
    pub measure: Measure,
    /// Unwrap with this method (default: the file's own UVs when it has them, else LSCM).
    #[arg(long, value_enum)]
    pub method: Option<Method>,
    /// Seams when unwrapping: auto, charts, sharp, or a seams file.
    #[arg(long, default_value = "auto")]
    pub seams: String,
    /// Dihedral angle for --seams sharp, degrees.
    #[arg(long, default_value_t = 60.0)]
    pub angle: f64,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, default_value = "1600x800")]
    pub size: String,
    /// Draw every edge.
    #[arg(long)]
    pub wireframe: bool,
    /// Leave the charts where the method put them (no packing into the unit square).
    #[arg(long)]
    pub no_pack: bool,
}

fn parse_size(text: &str) -> anyhow::Result<(u32, u32)> {
    let parsed = text
        .split_once(['x', 'X'])
        .and_then(|(w, h)| Some((w.trim().parse::<u32>().ok()?, h.trim().parse::<u32>().ok()?)));
    match parsed {
        Some((w, h)) if (16..=8192).contains(&w) && (16..=8192).contains(&h) => Ok((w, h)),
        _ => anyhow::bail!(
            "--size {text}: give WIDTHxHEIGHT in pixels, each 16 to 8192 (for example 1600x800)"
        ),
    }
}

pub fn run(args: &RenderArgs) -> anyhow::Result<()> {
    let (width, height) = parse_size(&args.size)?;
    let mut session_view = None;
    let (surface, topology, outcome) = match (&args.session, &args.input) {
        (Some(session_path), _) => {
            let loaded = crate::unwrap::session::load(session_path)?;
            if let Some(warning) = &loaded.mesh_changed {
                eprintln!("warning: {warning}");
            }
            let outcome = pipeline::compute(
                &loaded.surface.mesh,
                &loaded.topology,
                &loaded.settings,
                &Default::default(),
            )
            .with_context(|| format!("{}: cannot unwrap", session_path.display()))?;
            session_view = loaded.view;
            (loaded.surface, loaded.topology, outcome)
        }
        (None, Some(input)) => {
            let surface = io::load(input)?;
            for warning in &surface.warnings {
                eprintln!("warning: {}: {warning}", input.display());
            }
            let topology = Topology::build(&surface.mesh);
            let outcome = unwrap_for_render(args, input, &surface, &topology)?;
            (surface, topology, outcome)
        }
        (None, None) => anyhow::bail!("give a mesh to render, or --session FILE"),
    };
    let mesh = &surface.mesh;

    let (colors, legend) = match args.shading {
        Shading::Heatmap => {
            let values = scene::face_values(&outcome.maps, args.measure);
            let weights: Vec<f64> = outcome.maps.iter().map(|m| m.area).collect();
            let scale = HeatScale::new(args.measure, &values, &weights, HeatRange::Auto);
            (
                values.iter().map(|&v| scale.color(v)).collect(),
                Some(scale),
            )
        }
        Shading::Charts => (scene::chart_colors(&outcome.layout), None),
        _ => (Vec::new(), None),
    };
    let marks = FaceMarks::new(mesh.face_count(), &outcome.maps, &outcome.overlapping_pairs);
    let vertices = scene::build_vertices(mesh, &topology, &outcome.layout, &colors, &marks);

    let headless = Headless::new()?;
    let gpu_mesh = GpuMesh::new(&headless.device, &vertices);
    let (min, max) = mesh
        .bounding_box()
        .unwrap_or((glam::DVec3::ZERO, glam::DVec3::ONE));
    let mut camera = OrbitCamera::framing(min.as_vec3(), max.as_vec3());
    if let Some(view) = session_view.filter(|v| v.distance > 0.0) {
        camera.target = glam::Vec3::from_array(view.target);
        camera.distance = view.distance;
        camera.yaw = view.yaw;
        camera.pitch = view.pitch;
    }
    let surface_view = View::Surface(camera);
    let uv_view = |viewport: Viewport| {
        let (lo, hi) = outcome.layout.uv_bounds();
        View::Uv(UvCamera::framing(lo, hi, viewport.aspect()))
    };
    let views = match args.view {
        ViewChoice::Surface => vec![(full(width, height), surface_view)],
        ViewChoice::Uv => vec![(full(width, height), uv_view(full(width, height)))],
        ViewChoice::Split => {
            let left = Viewport {
                x: 0,
                y: 0,
                width: width / 2,
                height,
            };
            let right = Viewport {
                x: width / 2,
                y: 0,
                width: width - width / 2,
                height,
            };
            vec![(left, surface_view), (right, uv_view(right))]
        }
    };
    let style = Style {
        shading: args.shading,
        overlays: crate::render::Overlays {
            wireframe: args.wireframe,
            ..Default::default()
        },
        ..Default::default()
    };
    let image = headless.render(&gpu_mesh, width, height, &views, &style)?;
    save_png(&image, &args.output)?;
    let legend = legend
        .map(|s| format!(", {} from {:.4} to {:.4}", s.measure.name(), s.low, s.high))
        .unwrap_or_default();
    println!(
        "{}: {width}×{height}, {} charts, {} flipped, {} overlapping pairs{legend}; {}",
        args.output.display(),
        outcome.layout.chart_count,
        outcome.report.flipped_triangles,
        outcome.overlapping_pairs.len(),
        headless.adapter_info,
    );
    Ok(())
}

/// The file's own UVs when it has them and no method is asked for; otherwise the unwrap the
/// options describe.
fn unwrap_for_render(
    args: &RenderArgs,
    input: &std::path::Path,
    surface: &crate::mesh::SurfaceWithAttributes,
    topology: &Topology,
) -> anyhow::Result<pipeline::Outcome> {
    let mesh = &surface.mesh;
    if let (None, Some(uvs)) = (args.method, &surface.corner_uvs) {
        let layout = UvLayout::from_corner_uvs(mesh, topology, uvs.clone());
        return Ok(pipeline::describe(mesh, layout));
    }
    let seams = match args.seams.as_str() {
        "auto" => Seams::Auto,
        "charts" => Seams::Charts,
        "sharp" => Seams::Sharp(args.angle),
        "none" => anyhow::bail!(
            "--seams none: rendering unwraps the mesh, which needs seams on closed parts; use \
             auto, charts, sharp or a seams file"
        ),
        file => Seams::Edges(io::seams_file::load(
            std::path::Path::new(file),
            topology,
            mesh.vertex_count(),
        )?),
    };
    let settings = Settings {
        method: args.method.unwrap_or(Method::Lscm),
        seams,
        pack: (!args.no_pack).then(Default::default),
        ..Default::default()
    };
    pipeline::compute(mesh, topology, &settings, &Default::default())
        .with_context(|| format!("{}: cannot unwrap", input.display()))
}

fn full(width: u32, height: u32) -> Viewport {
    Viewport {
        x: 0,
        y: 0,
        width,
        height,
    }
}

/// Writes the PNG atomically (a temporary file beside it, then a rename): a failed write never
/// leaves half an image where an old one was.
fn save_png(image: &image::RgbaImage, path: &std::path::Path) -> anyhow::Result<()> {
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .context("encoding the PNG")?;
    io::write_atomically(path, &bytes)
        .with_context(|| format!("{}: cannot write the image", path.display()))?;
    Ok(())
}
