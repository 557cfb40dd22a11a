//! `uvlab lesson NAME -o DIR`: a lesson's figures and numbers, headless, for slides. Each
//! figure becomes `DIR/NN-caption.png` (the 3D view and the UV layout side by side, its heatmap
//! with the legend, the caption on top); `DIR/numbers.json` holds every figure's measures,
//! flips, overlaps and seam length, and `DIR/lesson.md` the lesson's text with a table of
//! them. The cuts lesson adds `DIR/distortion-vs-seams.png`. `uvlab lesson --list` names them.

use std::path::PathBuf;

use anyhow::Context as _;

use super::render::{ViewChoice, save_png, views_of};
use crate::distortion::Measure;
use crate::lessons::{self, Figure, Lesson};
use crate::render::headless::Headless;
use crate::render::heat_scale::format_value;
use crate::render::scene::{self, FaceMarks, HeatRange};
use crate::render::{GpuMesh, OrbitCamera, Shading, Style};
use crate::unwrap::pipeline::Outcome;

#[derive(Debug, clap::Args)]
pub struct LessonArgs {
    /// The lesson (see --list).
    #[arg(required_unless_present = "list")]
    pub name: Option<String>,
    /// The folder to write into (made if missing).
    #[arg(short, long, required_unless_present = "list")]
    pub output: Option<PathBuf>,
    /// Name the lessons and stop.
    #[arg(long)]
    pub list: bool,
}

/// The measures every figure reports.
const REPORTED: [Measure; 4] = [
    Measure::ConformalRatio,
    Measure::AreaRatio,
    Measure::SymmetricDirichlet,
    Measure::AngleDistortion,
];

const WIDTH: u32 = 1200;
const HEIGHT: u32 = 600;

pub fn run(args: &LessonArgs) -> anyhow::Result<()> {
    if args.list {
        for name in lessons::NAMES {
            let lesson = lessons::lesson(name).expect("every listed lesson exists");
            println!("{name:18} {}", lesson.title);
        }
        return Ok(());
    }
    let name = args.name.as_deref().unwrap_or_default();
    let lesson = lessons::lesson(name).with_context(|| {
        format!(
            "there is no lesson \"{name}\"; the lessons are: {}",
            lessons::NAMES.join(", ")
        )
    })?;
    let dir = args.output.clone().unwrap_or_default();
    std::fs::create_dir_all(&dir)
        .with_context(|| format!("{}: cannot make the folder", super::shown(&dir).display()))?;
    let headless = Headless::new()?;
    let mut rows = Vec::new();
    for (k, figure) in lesson.figures.iter().enumerate() {
        let outcome = figure
            .compute()
            .with_context(|| format!("figure \"{}\" cannot be made", figure.caption))?;
        let image = picture(&headless, figure, &outcome)?;
        let file = dir.join(format!("{:02}-{}.png", k + 1, slug(&figure.caption)));
        save_png(&image, &file)?;
        rows.push(numbers(figure, &outcome, &file));
    }
    if lesson.name == "cuts" {
        let image = seams_plot(&headless, &rows)?;
        save_png(&image, &dir.join("distortion-vs-seams.png"))?;
    }
    let json = serde_json::json!({
        "lesson": lesson.name,
        "title": lesson.title,
        "figures": rows,
    });
    let numbers_file = dir.join("numbers.json");
    std::fs::write(&numbers_file, serde_json::to_string_pretty(&json)? + "\n")
        .with_context(|| format!("{}: cannot write", super::shown(&numbers_file).display()))?;
    std::fs::write(dir.join("lesson.md"), markdown(&lesson, &rows))
        .with_context(|| format!("{}: cannot write lesson.md", super::shown(&dir).display()))?;
    println!(
        "{}: {} figures of \"{}\" in {}",
        lesson.name,
        lesson.figures.len(),
        lesson.title,
        super::shown(&dir).display()
    );
    Ok(())
}

/// A caption as a file name: lower case, words joined by dashes.
fn slug(caption: &str) -> String {
    let words: Vec<String> = caption
        .split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(str::to_lowercase)
        .collect();
    words.join("-")
}

/// The figure drawn: both views, its heatmap and legend, the caption on top.
fn picture(
    headless: &Headless,
    figure: &Figure,
    outcome: &Outcome,
) -> anyhow::Result<image::RgbaImage> {
    let mesh = &*figure.mesh;
    let topology = crate::mesh::Topology::build(mesh);
    let (colors, legend) = scene::face_colors(
        &outcome.maps,
        &outcome.layout,
        Shading::Heatmap,
        figure.measure,
        HeatRange::Auto,
    );
    let marks = FaceMarks::new(mesh.face_count(), &outcome.maps, &outcome.overlapping_pairs);
    let vertices = scene::build_vertices(mesh, &topology, &outcome.layout, &colors, &marks);
    let gpu_mesh = GpuMesh::new(&headless.device, &vertices);
    let (min, max) = mesh
        .bounding_box()
        .unwrap_or((glam::DVec3::ZERO, glam::DVec3::ONE));
    let camera = OrbitCamera::framing(min.as_vec3(), max.as_vec3());
    let views = views_of(ViewChoice::Split, WIDTH, HEIGHT, camera, &outcome.layout);
    let style = Style {
        shading: Shading::Heatmap,
        ..Default::default()
    };
    let canvas =
        egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(WIDTH as f32, HEIGHT as f32));
    let caption = format!(
        "{}: {} flipped, {} overlapping pairs",
        figure.caption,
        outcome.report.flipped_triangles,
        outcome.overlapping_pairs.len()
    );
    Ok(
        headless.render_painted(&gpu_mesh, WIDTH, HEIGHT, &views, &style, &[], |painter| {
            painter.text(
                egui::pos2(12.0, 10.0),
                egui::Align2::LEFT_TOP,
                &caption,
                egui::FontId::proportional(18.0),
                egui::Color32::from_gray(235),
            );
            if let Some(scale) = &legend {
                crate::render::legend::paint_panel(painter, canvas, scale);
            }
        })?,
    )
}

/// One figure's numbers, as `numbers.json` holds them.
fn numbers(figure: &Figure, outcome: &Outcome, file: &std::path::Path) -> serde_json::Value {
    let mut measures = serde_json::Map::new();
    for measure in REPORTED {
        let s = outcome.report.measure(measure);
        measures.insert(
            measure.name().into(),
            serde_json::json!({"mean": s.mean, "median": s.median, "p95": s.p95, "max": s.max}),
        );
    }
    serde_json::json!({
        "caption": figure.caption,
        "picture": file.file_name().map(|f| f.to_string_lossy().to_string()),
        "faces": figure.mesh.face_count(),
        "charts": outcome.layout.chart_count,
        "flipped": outcome.report.flipped_triangles,
        "overlapping_pairs": outcome.overlapping_pairs.len(),
        "seam_length": outcome.seam_length,
        "measures": measures,
    })
}

/// The lesson's text and a table of its figures' numbers, in Markdown.
fn markdown(lesson: &Lesson, rows: &[serde_json::Value]) -> String {
    let mut text = format!("# {}\n\n{}\n\n", lesson.title, lesson.text);
    text += "| figure | charts | flipped | overlapping pairs | seam length | conformal ratio (mean / max) | area ratio (mean / max) | symmetric Dirichlet (mean / max) |\n";
    text += "|---|---|---|---|---|---|---|---|\n";
    for row in rows {
        let pair = |name: &str| {
            let m = &row["measures"][name];
            let value = |key: &str| format_value(m[key].as_f64().unwrap_or(f64::NAN));
            format!("{} / {}", value("mean"), value("max"))
        };
        text += &format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
            row["caption"].as_str().unwrap_or_default(),
            row["charts"],
            row["flipped"],
            row["overlapping_pairs"],
            format_value(row["seam_length"].as_f64().unwrap_or(0.0)),
            pair("conformal-ratio"),
            pair("area-ratio"),
            pair("symmetric-dirichlet"),
        );
    }
    text
}

/// Mean symmetric Dirichlet against seam length, one point per figure, as a picture.
fn seams_plot(headless: &Headless, rows: &[serde_json::Value]) -> anyhow::Result<image::RgbaImage> {
    let points: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| {
            let seams = r["seam_length"].as_f64().unwrap_or(0.0);
            let distortion = r["measures"]["symmetric-dirichlet"]["mean"]
                .as_f64()
                .unwrap_or(f64::NAN);
            (seams, distortion)
        })
        .collect();
    let (width, height) = (800u32, 500u32);
    let empty = GpuMesh::new(&headless.device, &[]);
    let image =
        headless.render_painted(&empty, width, height, &[], &Style::default(), &[], |p| {
            super::lesson_plot::paint(p, width as f32, height as f32, &points)
        })?;
    Ok(image)
}
