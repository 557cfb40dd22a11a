//! `uvlab render IN -o OUT.png [--view 3d|uv|split] [--shading …] [--measure NAME]
//! [--method M] [--seams …] [--size WxH]`: the editor's renderer, headless.
//!
//! Without `--method`, a file with UVs is shown with its own; otherwise (or without UVs) the
//! mesh is unwrapped first (`--seams auto` and LSCM by default), and packed. Same input, same
//! PNG bytes: the solvers, the packer and the software rasterizer are deterministic.

use std::path::PathBuf;

use anyhow::Context as _;

use super::settings_args::{SettingsArgs, choice};
use crate::distortion::Measure;
use crate::distortion::tissot::TissotOptions;
use crate::mesh::UvLayout;
use crate::render::headless::Headless;
use crate::render::scene::{self, FaceMarks, HeatRange};
use crate::render::tissot_geometry;
use crate::render::{GpuMesh, OrbitCamera, Shading, Style, UvCamera, View, Viewport};
use crate::unwrap::pipeline::{self, Progress};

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
    /// Render a session (.uvlab): its mesh, seams, pins, method, options, cameras and look.
    #[arg(long, conflicts_with = "input")]
    pub session: Option<PathBuf>,
    /// The PNG to write.
    #[arg(short, long)]
    pub output: PathBuf,
    #[arg(long, value_enum, default_value_t = ViewChoice::Split)]
    pub view: ViewChoice,
    /// Face colouring [default: a session's own, else checker].
    #[arg(long, value_parser = choice::<Shading>())]
    pub shading: Option<Shading>,
    /// The measure of the heatmap [default: a session's own, else conformal-ratio].
    #[arg(long, value_parser = choice::<Measure>())]
    pub measure: Option<Measure>,
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, default_value = "1600x800")]
    pub size: String,
    /// Draw every edge.
    #[arg(long)]
    pub wireframe: bool,
    /// Leave the heatmap's legend out of the image (it is drawn in the bottom-left corner).
    #[arg(long)]
    pub no_legend: bool,
    /// Draw Tissot's indicatrix on about N evenly spread triangles (1 to 5000), coloured by
    /// the measure: the image of a small circle in UV, the preimage of one on the surface.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=5000))]
    pub tissot: Option<u32>,
    /// Compare with a second layout made the same way but with this method: both layouts on
    /// one colour range, the difference heatmap and both summaries (a 3 × 2 grid).
    #[arg(long, value_name = "METHOD", value_parser = choice::<crate::unwrap::Method>())]
    pub compare: Option<crate::unwrap::Method>,
    /// The indicatrices' circle radius, as a share of the spacing between them.
    #[arg(long, default_value_t = 0.35, value_name = "SHARE")]
    pub tissot_size: f64,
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
    let loaded = super::load_input(
        args.input.as_deref(),
        args.session.as_deref(),
        &args.settings,
    )?;
    let shown = loaded.shown_path();
    let mesh = &loaded.surface.mesh;
    let topology = &loaded.topology;
    // A file's own UVs, when it has them and no method is asked for (and no session gives one).
    let own_uvs = loaded
        .surface
        .corner_uvs
        .clone()
        .filter(|_| args.settings.method.is_none() && loaded.session.is_none());
    let name_a = if own_uvs.is_some() {
        "the file's own UVs".to_string()
    } else {
        loaded.settings.method.label().to_string()
    };
    let outcome = match own_uvs {
        Some(uvs) => pipeline::describe(mesh, UvLayout::from_corner_uvs(mesh, topology, uvs)),
        None => pipeline::compute(mesh, topology, &loaded.settings, &Progress::none())
            .with_context(|| format!("{}: cannot unwrap", shown.display()))?,
    };
    let session_view = loaded.view.clone();
    let look = session_view.as_ref();
    if let Some(method) = args.compare {
        let measure = args
            .measure
            .or_else(|| look?.measure)
            .unwrap_or(Measure::ConformalRatio);
        let a = (&outcome, name_a);
        return run_compare(args, &loaded, a, method, measure, (width, height));
    }
    let shading = args
        .shading
        .or_else(|| look?.shading.as_deref()?.parse().ok())
        .unwrap_or_default();
    let measure = args
        .measure
        .or_else(|| look?.measure)
        .unwrap_or(Measure::ConformalRatio);
    let range = match look.and_then(|v| v.fixed_range) {
        Some([low, high]) => HeatRange::Fixed { low, high },
        None => HeatRange::Auto,
    };
    let (colors, legend) =
        scene::face_colors(&outcome.maps, &outcome.layout, shading, measure, range);
    let marks = FaceMarks::new(mesh.face_count(), &outcome.maps, &outcome.overlapping_pairs);
    let vertices = scene::build_vertices(mesh, topology, &outcome.layout, &colors, &marks);

    let headless = Headless::new()?;
    let gpu_mesh = GpuMesh::new(&headless.device, &vertices);
    let (min, max) = mesh
        .bounding_box()
        .unwrap_or((glam::DVec3::ZERO, glam::DVec3::ONE));
    let mut camera = OrbitCamera::framing(min.as_vec3(), max.as_vec3());
    if let Some(view) = session_view.as_ref().filter(|v| v.distance > 0.0) {
        camera.target = glam::Vec3::from_array(view.target);
        camera.distance = view.distance;
        camera.yaw = view.yaw;
        camera.pitch = view.pitch;
    }
    let views = views_of(args.view, width, height, camera, &outcome.layout);
    let style = Style {
        shading,
        pattern_scale: look
            .and_then(|v| v.pattern_scale)
            .unwrap_or(Style::default().pattern_scale),
        overlays: crate::render::Overlays {
            wireframe: args.wireframe,
            ..Default::default()
        },
        ..Default::default()
    };
    if !(args.tissot_size > 0.0 && args.tissot_size <= 2.0) {
        anyhow::bail!(
            "--tissot-size {}: give a share of the spacing between ellipses, above 0 and at most 2",
            args.tissot_size
        );
    }
    // Tissot's indicatrices: the UV set over the UV view, the surface set over the 3D view.
    let tissot = args.tissot.map(|samples| {
        let options = TissotOptions {
            samples: samples as usize,
            size: args.tissot_size,
        };
        let [uv, surface] = tissot_geometry::for_outcome(mesh, &outcome, measure, range, options);
        [
            GpuMesh::new(&headless.device, &uv),
            GpuMesh::new(&headless.device, &surface),
        ]
    });
    let overlays: Vec<Option<&GpuMesh>> = views
        .iter()
        .map(|(_, view)| {
            let [uv, surface] = tissot.as_ref()?;
            Some(if matches!(view, View::Surface(_)) {
                surface
            } else {
                uv
            })
        })
        .collect();
    let canvas =
        egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(width as f32, height as f32));
    let shown_legend = legend.filter(|_| !args.no_legend);
    let image = headless.render_painted(
        &gpu_mesh,
        width,
        height,
        &views,
        &style,
        &overlays,
        |painter| {
            if let Some(scale) = &shown_legend {
                crate::render::legend::paint_panel(painter, canvas, scale);
            }
        },
    )?;
    save_png(&image, &args.output)?;
    let legend = legend
        .map(|s| format!(", {} from {:.4} to {:.4}", s.measure.name(), s.low, s.high))
        .unwrap_or_default();
    println!(
        "{}: {width}×{height}, {} charts, {} flipped, {} overlapping pairs{legend}; {}",
        super::shown(&args.output).display(),
        outcome.layout.chart_count,
        outcome.report.flipped_triangles,
        outcome.overlapping_pairs.len(),
        headless.adapter_info,
    );
    Ok(())
}

/// `--compare`: B made with `method`, then the comparison written and its table printed.
fn run_compare(
    args: &RenderArgs,
    loaded: &super::LoadedInput,
    (a, name_a): (&pipeline::Outcome, String),
    method: crate::unwrap::Method,
    measure: Measure,
    (width, height): (u32, u32),
) -> anyhow::Result<()> {
    let mesh = &loaded.surface.mesh;
    let shown = loaded.shown_path();
    let settings_b = crate::unwrap::Settings {
        method,
        ..loaded.settings.clone()
    };
    let b = pipeline::compute(mesh, &loaded.topology, &settings_b, &Progress::none())
        .with_context(|| format!("{}: cannot unwrap with {}", shown.display(), method.label()))?;
    let names = [name_a, method.label().to_string()];
    let headless = Headless::new()?;
    let (image, table) = super::compare::picture(
        &headless,
        mesh,
        &loaded.topology,
        [a, &b],
        names,
        measure,
        width,
        height,
    )?;
    save_png(&image, &args.output)?;
    println!("{}: A against B", super::shown(&args.output).display());
    for row in table {
        println!("{:24} {:>20} {:>20}", row[0], row[1], row[2]);
    }
    println!(
        "{:24} {:>17.0} ms {:>17.0} ms",
        "time", a.timings.total, b.timings.total
    );
    Ok(())
}

/// The views of `choice` in a `width` × `height` image: the 3D view from `camera`, the UV
/// layout framed whole, or both side by side.
pub(super) fn views_of(
    choice: ViewChoice,
    width: u32,
    height: u32,
    camera: OrbitCamera,
    layout: &UvLayout,
) -> Vec<(Viewport, View)> {
    let surface_view = View::Surface(camera);
    let uv_view = |viewport: Viewport| {
        let (lo, hi) = layout.uv_bounds();
        View::Uv(UvCamera::framing(lo, hi, viewport.aspect()))
    };
    match choice {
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
    }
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
pub(super) fn save_png(image: &image::RgbaImage, path: &std::path::Path) -> anyhow::Result<()> {
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .context("encoding the PNG")?;
    crate::io::write_atomically(path, &bytes)
        .with_context(|| format!("{}: cannot write the image", path.display()))?;
    Ok(())
}
