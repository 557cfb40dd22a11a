//! Charts as the packer sees them: normalized to their 3D area, turned to their smallest box,
//! and measured per grid column (the footprint), dilated by half the margin.

use glam::DVec2;

use super::hull::minimal_box_rotation;
use crate::mesh::{FaceId, TriMesh, UvLayout};

/// A chart normalized to 3D scale and rotated to its smallest bounding box, corner at (0, 0).
pub(super) struct PreparedChart {
    /// Triangles of the chart in the normalized frame.
    pub(super) triangles: Vec<[DVec2; 3]>,
    pub(super) size: DVec2,
}

/// A chart's footprint on the grid: per column, the lowest and highest occupied cell.
pub(super) struct Footprint {
    pub(super) bottom: Vec<i64>,
    pub(super) top: Vec<i64>,
}

/// The chart's UV area (its 3D area after normalization).
pub(super) fn chart_area(chart: &PreparedChart) -> f64 {
    chart
        .triangles
        .iter()
        .map(|[a, b, c]| 0.5 * (*b - *a).perp_dot(*c - *a).abs())
        .sum()
}

/// Per chart: faces' UVs scaled to 3D area, rotated to the minimal-area bounding box.
pub(super) fn prepare(mesh: &TriMesh, layout: &UvLayout) -> Vec<PreparedChart> {
    let mut faces_of = vec![Vec::new(); layout.chart_count];
    for (f, &c) in layout.face_chart.iter().enumerate() {
        faces_of[c as usize].push(f);
    }
    faces_of
        .iter()
        .map(|faces| {
            let area_3d: f64 = faces.iter().map(|&f| mesh.triangle_area(f)).sum();
            let uv = |f: usize, k: usize| layout.uv(FaceId::from_index(f).corner(k));
            let area_uv: f64 = faces
                .iter()
                .map(|&f| 0.5 * (uv(f, 1) - uv(f, 0)).perp_dot(uv(f, 2) - uv(f, 0)).abs())
                .sum();
            let scale = if area_uv > 0.0 {
                (area_3d / area_uv).sqrt()
            } else {
                1.0
            };
            let points: Vec<DVec2> = faces
                .iter()
                .flat_map(|&f| [uv(f, 0), uv(f, 1), uv(f, 2)])
                .map(|p| p * scale)
                .collect();
            let rotation = minimal_box_rotation(&points);
            let rotated: Vec<DVec2> = points.iter().map(|p| rotation.rotate(*p)).collect();
            let lo = rotated.iter().fold(DVec2::INFINITY, |m, p| m.min(*p));
            let hi = rotated.iter().fold(DVec2::NEG_INFINITY, |m, p| m.max(*p));
            let triangles = rotated
                .chunks_exact(3)
                .map(|t| [t[0] - lo, t[1] - lo, t[2] - lo])
                .collect();
            PreparedChart {
                triangles,
                size: hi - lo,
            }
        })
        .collect()
}

/// The footprint of a chart at `scale` on a grid of `cell`-sized cells, dilated by `pad` UV.
pub(super) fn footprint(
    chart: &PreparedChart,
    scale: f64,
    quarter_turns: u8,
    cell: f64,
    pad: f64,
) -> Footprint {
    let map = |p: DVec2| turn(chart.size, quarter_turns, p) * scale + DVec2::splat(pad);
    let size = turned_size(chart.size, quarter_turns) * scale + DVec2::splat(2.0 * pad);
    let width = ((size.x / cell).ceil() as usize).max(1);
    let mut low = vec![f64::INFINITY; width];
    let mut high = vec![f64::NEG_INFINITY; width];
    for t in &chart.triangles {
        let t = t.map(map);
        let lo_x = t[0].x.min(t[1].x).min(t[2].x);
        let hi_x = t[0].x.max(t[1].x).max(t[2].x);
        let first = ((lo_x / cell).floor().max(0.0) as usize).min(width - 1);
        let last = ((hi_x / cell).floor().max(0.0) as usize).min(width - 1);
        for column in first..=last {
            let (x0, x1) = (column as f64 * cell, (column + 1) as f64 * cell);
            if let Some((y0, y1)) = clip_to_strip(&t, x0, x1) {
                low[column] = low[column].min(y0);
                high[column] = high[column].max(y1);
            }
        }
    }
    // Dilate by the padding horizontally too: a column takes the extremes of its neighbours
    // within `pad`.
    let reach = (pad / cell).ceil() as usize;
    let (mut bottom, mut top) = (vec![i64::MAX; width], vec![i64::MIN; width]);
    for column in 0..width {
        let from = column.saturating_sub(reach);
        let to = (column + reach).min(width - 1);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for c in from..=to {
            lo = lo.min(low[c]);
            hi = hi.max(high[c]);
        }
        if lo.is_finite() {
            bottom[column] = ((lo - pad) / cell).floor() as i64;
            top[column] = ((hi + pad) / cell).ceil() as i64;
        }
    }
    // Empty columns (gaps inside a concave chart) neither rest on nor raise the horizon.
    Footprint { bottom, top }
}

/// Point `p` of a chart in the box `[0, size]`, turned `quarter_turns` times by 90°
/// counter-clockwise about the box and moved back into the turned box's corner at the origin.
pub(super) fn turn(size: DVec2, quarter_turns: u8, p: DVec2) -> DVec2 {
    match quarter_turns % 4 {
        0 => p,
        1 => DVec2::new(size.y - p.y, p.x),
        2 => DVec2::new(size.x - p.x, size.y - p.y),
        _ => DVec2::new(p.y, size.x - p.x),
    }
}

/// The size of a box of `size` turned `quarter_turns` times.
pub(super) fn turned_size(size: DVec2, quarter_turns: u8) -> DVec2 {
    if quarter_turns % 2 == 1 {
        DVec2::new(size.y, size.x)
    } else {
        size
    }
}

/// The y range of triangle `t` inside the vertical strip `x0 ≤ x ≤ x1`, if it reaches it.
pub(super) fn clip_to_strip(t: &[DVec2; 3], x0: f64, x1: f64) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut take = |y: f64| {
        lo = lo.min(y);
        hi = hi.max(y);
    };
    for k in 0..3 {
        let (a, b) = (t[k], t[(k + 1) % 3]);
        if a.x >= x0 && a.x <= x1 {
            take(a.y);
        }
        for x in [x0, x1] {
            if (a.x - x) * (b.x - x) < 0.0 {
                take(a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x));
            }
        }
    }
    lo.is_finite().then_some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_triangle_clipped_to_strips() {
        let t = [
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(0.0, 2.0),
        ];
        // Over x in [0, 1], the hypotenuse y = 2 − x is at its highest at x = 0.
        assert_eq!(clip_to_strip(&t, 0.0, 1.0), Some((0.0, 2.0)));
        let (lo, hi) = clip_to_strip(&t, 1.0, 1.5).unwrap();
        assert_eq!((lo, hi), (0.0, 1.0));
        assert_eq!(clip_to_strip(&t, 3.0, 4.0), None);
    }

    #[test]
    fn prepared_charts_have_their_3d_area_and_start_at_the_origin() {
        // A right triangle of area 2 in 3D, mapped at a tenth of its size in UV.
        let mesh = TriMesh::new(
            vec![
                glam::DVec3::ZERO,
                glam::DVec3::new(2.0, 0.0, 0.0),
                glam::DVec3::new(0.0, 2.0, 0.0),
            ],
            vec![[0, 1, 2]],
        );
        let layout = UvLayout::single_chart(
            &mesh,
            &[
                DVec2::new(5.0, 5.0),
                DVec2::new(5.2, 5.0),
                DVec2::new(5.0, 5.2),
            ],
        );
        let charts = prepare(&mesh, &layout);
        assert_eq!(charts.len(), 1);
        assert!((chart_area(&charts[0]) - 2.0).abs() < 1e-9);
        let lo = charts[0].triangles[0]
            .iter()
            .fold(DVec2::INFINITY, |m, p| m.min(*p));
        assert!(lo.length() < 1e-12, "{lo}");
        assert!(charts[0].size.x >= charts[0].size.y, "wider than tall");
    }

    #[test]
    fn footprints_cover_the_chart_and_its_padding() {
        let chart = PreparedChart {
            triangles: vec![[DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0)]],
            size: DVec2::ONE,
        };
        let print = footprint(&chart, 1.0, 0, 0.25, 0.0);
        assert_eq!(print.bottom, vec![0, 0, 0, 0]);
        assert_eq!(print.top, vec![1, 2, 3, 4]);
        let padded = footprint(&chart, 1.0, 0, 0.25, 0.25);
        assert_eq!(padded.bottom.len(), 6, "a cell of padding on each side");
        assert!(padded.bottom.iter().all(|&b| b == -1 || b == 0));
    }
}
