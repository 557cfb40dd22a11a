//! `uvlab render IN -o OUT.png --compare METHOD`: two layouts of one mesh side by side, A made
//! with the given settings and B with the same settings but METHOD. One row each (3D view and
//! UV layout) on one shared colour range; beside them the difference heatmap on the surface
//! (per triangle `ln(B / A)` of the measure, diverging around 0: purple where B is lower,
//! orange where it is higher) and a table of both summaries. The times go to standard output,
//! not into the picture, so that the same input gives the same PNG bytes.

use super::render::{ViewChoice, views_of};
use crate::distortion::Measure;
use crate::mesh::{Topology, TriMesh};
use crate::render::comparison::{self, Compared};
use crate::render::headless::Headless;
use crate::render::heat_scale::HeatRange;
use crate::render::scene::{self, FaceMarks};
use crate::render::{GpuMesh, OrbitCamera, Shading, Style, View, Viewport};
use crate::unwrap::pipeline::Outcome;

/// Draws the comparison into a `width` × `height` image, and gives its summary table too;
/// `names` are A's and B's labels.
#[allow(clippy::too_many_arguments)]
pub fn picture(
    headless: &Headless,
    mesh: &TriMesh,
    topology: &Topology,
    [a, b]: [&Outcome; 2],
    names: [String; 2],
    measure: Measure,
    width: u32,
    height: u32,
) -> anyhow::Result<(image::RgbaImage, Vec<[String; 3]>)> {
    let compared = Compared::new([&a.maps, &b.maps], measure, HeatRange::Auto);
    let scales = compared.scales;
    let mesh_of = |outcome: &Outcome, colors: &[[f32; 3]]| {
        let marks = FaceMarks::new(mesh.face_count(), &outcome.maps, &outcome.overlapping_pairs);
        let vertices = scene::build_vertices(mesh, topology, &outcome.layout, colors, &marks);
        GpuMesh::new(&headless.device, &vertices)
    };
    let meshes = [
        mesh_of(a, &compared.colors[0]),
        mesh_of(b, &compared.colors[1]),
    ];
    let difference = mesh_of(a, &compared.difference_colors);
    let (column, row) = (width / 3, height / 2);
    let (min, max) = mesh
        .bounding_box()
        .unwrap_or((glam::DVec3::ZERO, glam::DVec3::ONE));
    let camera = OrbitCamera::framing(min.as_vec3(), max.as_vec3());
    let style = Style {
        shading: Shading::Heatmap,
        ..Default::default()
    };
    // Each cell is drawn on its own and pasted into the whole.
    let mut whole = image::RgbaImage::from_pixel(width, height, image::Rgba([28, 28, 31, 255]));
    for (k, outcome) in [a, b].into_iter().enumerate() {
        let views = views_of(ViewChoice::Split, 2 * column, row, camera, &outcome.layout);
        let scale = scales[k];
        let label = format!("{}: {}", ["A", "B"][k], names[k]);
        let cell = headless.render_painted(
            &meshes[k],
            2 * column,
            row,
            &views,
            &style,
            &[],
            |painter| {
                paint_label(painter, &label);
                let canvas = egui::Rect::from_min_size(
                    egui::Pos2::ZERO,
                    egui::vec2(column as f32, row as f32),
                );
                crate::render::legend::paint_panel(painter, canvas, &scale);
            },
        )?;
        image::imageops::replace(&mut whole, &cell, 0, (k as u32 * row) as i64);
    }
    let whole_cell = Viewport {
        x: 0,
        y: 0,
        width: column,
        height: row,
    };
    let surface = [(whole_cell, View::Surface(camera))];
    let label = compared.difference_caption(measure);
    // The difference alone: no boundary or seam lines, whose blue would read as a value.
    let plain = Style {
        overlays: crate::render::Overlays::NONE,
        ..style
    };
    let cell = headless.render_painted(&difference, column, row, &surface, &plain, &[], |p| {
        paint_label(p, &label)
    })?;
    image::imageops::replace(&mut whole, &cell, 2 * column as i64, 0);
    let table = comparison::summary_rows([a, b], &names, &scales, measure, None);
    let empty = GpuMesh::new(&headless.device, &[]);
    let cell = headless.render_painted(&empty, column, row, &[], &style, &[], |p| {
        paint_table(p, column as f32, row as f32, &table)
    })?;
    image::imageops::replace(&mut whole, &cell, 2 * column as i64, row as i64);
    Ok((whole, table))
}

fn paint_label(painter: &egui::Painter, text: &str) {
    painter.text(
        egui::pos2(10.0, 8.0),
        egui::Align2::LEFT_TOP,
        text,
        egui::FontId::proportional(15.0),
        egui::Color32::from_gray(235),
    );
}

fn paint_table(painter: &egui::Painter, width: f32, height: f32, rows: &[[String; 3]]) {
    let canvas = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(width, height));
    painter.rect_filled(canvas, 0.0, egui::Color32::from_rgb(28, 28, 31));
    let font = egui::FontId::proportional(14.0);
    let ink = egui::Color32::from_gray(230);
    let columns = [12.0, 0.45 * width, 0.72 * width];
    for (i, row) in rows.iter().enumerate() {
        let y = 14.0 + 22.0 * i as f32;
        for (text, x) in row.iter().zip(columns) {
            painter.text(
                egui::pos2(x, y),
                egui::Align2::LEFT_TOP,
                text,
                font.clone(),
                ink,
            );
        }
    }
}
