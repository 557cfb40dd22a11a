//! Charts as the packer sees them: normalized to their 3D area, turned to their smallest box,
//! and measured per grid column (the footprint), dilated by half the margin.

use glam::DVec2;

use super::PackOptions;
use super::hull::minimal_box_rotation;
use crate::mesh::{FaceId, TriMesh, UvLayout};

/// A chart normalized to 3D scale and rotated to its smallest bounding box, corner at (0, 0).
pub(super) struct PreparedChart {
    /// Triangles of the chart in the normalized frame.
    pub(super) triangles: Vec<[DVec2; 3]>,
    pub(super) size: DVec2,
}

/// A chart's footprint on the grid: per column, the occupied rows as disjoint half-open
/// intervals, lowest first (a concave chart's column can have several, and another chart may
/// sit in the gap between them).
pub(super) struct Footprint {
    /// Column `i`'s intervals are `spans[starts[i]..starts[i + 1]]`.
    spans: Vec<(i64, i64)>,
    starts: Vec<usize>,
    /// Per column, the lowest occupied row, `i64::MAX` where the column is empty.
    pub(super) bottom: Vec<i64>,
    /// Per column, the row above the highest occupied one, `i64::MIN` where it is empty.
    pub(super) top: Vec<i64>,
}

impl Footprint {
    /// Columns the footprint spans, empty ones included.
    pub(super) fn width(&self) -> usize {
        self.bottom.len()
    }

    /// The occupied intervals of column `i`, lowest first.
    pub(super) fn column(&self, i: usize) -> &[(i64, i64)] {
        &self.spans[self.starts[i]..self.starts[i + 1]]
    }
}

/// The chart's UV area (its 3D area after normalization).
pub(super) fn chart_area(chart: &PreparedChart) -> f64 {
    chart
        .triangles
        .iter()
        .map(|[a, b, c]| 0.5 * (*b - *a).perp_dot(*c - *a).abs())
        .sum()
}

/// Per chart: faces' UVs scaled to 3D area (unless `options` keep the charts' scale), rotated
/// to the minimal-area bounding box (if `options` allow rotation).
pub(super) fn prepare(
    mesh: &TriMesh,
    layout: &UvLayout,
    options: PackOptions,
) -> Vec<PreparedChart> {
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
            let scale = if options.keep_chart_scale || area_uv <= 0.0 {
                1.0
            } else {
                (area_3d / area_uv).sqrt()
            };
            let points: Vec<DVec2> = faces
                .iter()
                .flat_map(|&f| [uv(f, 0), uv(f, 1), uv(f, 2)])
                .map(|p| p * scale)
                .collect();
            let rotated: Vec<DVec2> = if options.allow_rotation {
                let rotation = minimal_box_rotation(&points);
                points.iter().map(|p| rotation.rotate(*p)).collect()
            } else {
                points
            };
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

/// The footprint of a chart at `scale` on a grid of `cell`-sized cells, dilated by `pad` UV,
/// or `None` if it spans more than `limit` cells either way (it cannot fit the grid).
///
/// The true shape: each triangle's y range in each column it crosses (exact, by clipping),
/// widened by `pad`, marks those cells; each column then takes the marks of its neighbours
/// within `pad`, and its runs of marked cells are its intervals. The dilation is by a box, so
/// two charts whose footprints do not meet keep at least the margin between them.
pub(super) fn footprint(
    chart: &PreparedChart,
    scale: f64,
    quarter_turns: u8,
    cell: f64,
    pad: f64,
    limit: usize,
) -> Option<Footprint> {
    let map = |p: DVec2| turn(chart.size, quarter_turns, p) * scale + DVec2::splat(pad);
    let size = turned_size(chart.size, quarter_turns) * scale + DVec2::splat(2.0 * pad);
    let width = ((size.x / cell).ceil() as usize).max(1);
    let rows = ((size.y / cell).ceil() as usize).max(1) + 1;
    if width > limit || rows > limit + 1 {
        return None;
    }
    // Marked cells, column after column.
    let mut marked = vec![false; width * rows];
    for t in &chart.triangles {
        let t = t.map(map);
        let lo_x = t[0].x.min(t[1].x).min(t[2].x);
        let hi_x = t[0].x.max(t[1].x).max(t[2].x);
        let first = ((lo_x / cell).floor().max(0.0) as usize).min(width - 1);
        let last = ((hi_x / cell).floor().max(0.0) as usize).min(width - 1);
        for column in first..=last {
            let (x0, x1) = (column as f64 * cell, (column + 1) as f64 * cell);
            if let Some((y0, y1)) = clip_to_strip(&t, x0, x1) {
                let low = (((y0 - pad) / cell).floor().max(0.0) as usize).min(rows - 1);
                let high = (((y1 + pad) / cell).ceil().max(0.0) as usize).clamp(low + 1, rows);
                marked[column * rows + low..column * rows + high].fill(true);
            }
        }
    }
    // Dilate by the padding horizontally too: a column takes the marks of its neighbours
    // within `pad`.
    let reach = (pad / cell).ceil() as usize;
    let mut spans = Vec::new();
    let mut starts = Vec::with_capacity(width + 1);
    let (mut bottom, mut top) = (vec![i64::MAX; width], vec![i64::MIN; width]);
    let mut dilated = vec![false; rows];
    for column in 0..width {
        starts.push(spans.len());
        let from = column.saturating_sub(reach);
        let to = (column + reach).min(width - 1);
        dilated.fill(false);
        for c in from..=to {
            for (d, &m) in dilated.iter_mut().zip(&marked[c * rows..(c + 1) * rows]) {
                *d |= m;
            }
        }
        let mut row = 0;
        while row < rows {
            if !dilated[row] {
                row += 1;
                continue;
            }
            let start = row;
            while row < rows && dilated[row] {
                row += 1;
            }
            spans.push((start as i64, row as i64));
        }
        // Something pushed for this column: its first interval and the last one pushed.
        if let (Some(&(lowest, _)), Some(&(_, highest))) = (spans.get(starts[column]), spans.last())
        {
            bottom[column] = lowest;
            top[column] = highest;
        }
    }
    starts.push(spans.len());
    // Empty columns (gaps inside a concave chart) neither rest on nor raise the horizon.
    Some(Footprint {
        spans,
        starts,
        bottom,
        top,
    })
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
        let charts = prepare(&mesh, &layout, PackOptions::default());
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
        let print = footprint(&chart, 1.0, 0, 0.25, 0.0, 100).unwrap();
        assert_eq!(print.bottom, vec![0, 0, 0, 0]);
        assert_eq!(print.top, vec![1, 2, 3, 4]);
        assert_eq!(print.column(2), &[(0, 3)]);
        let padded = footprint(&chart, 1.0, 0, 0.25, 0.25, 100).unwrap();
        assert_eq!(padded.width(), 6, "a cell of padding on each side");
        assert!(padded.bottom.iter().all(|&b| b == 0));
        assert!(
            footprint(&chart, 1.0, 0, 0.25, 0.0, 3).is_none(),
            "four columns do not fit in three"
        );
    }

    #[test]
    fn a_concave_chart_leaves_its_gap_free() {
        // A U: two posts of width 0.9 and height 2 on a base of height 1, 3 wide.
        let quad = |x0: f64, y0: f64, x1: f64, y1: f64| {
            let (a, b, c, d) = (
                DVec2::new(x0, y0),
                DVec2::new(x1, y0),
                DVec2::new(x1, y1),
                DVec2::new(x0, y1),
            );
            [[a, b, c], [a, c, d]]
        };
        let mut triangles = Vec::new();
        triangles.extend(quad(0.0, 0.0, 3.0, 1.0));
        triangles.extend(quad(0.0, 1.0, 0.9, 3.0));
        triangles.extend(quad(2.1, 1.0, 3.0, 3.0));
        let u = PreparedChart {
            triangles,
            size: DVec2::new(3.0, 3.0),
        };
        let print = footprint(&u, 1.0, 0, 0.5, 0.0, 100).unwrap();
        assert_eq!(print.column(0), &[(0, 6)]);
        assert_eq!(print.column(2), &[(0, 2)], "the gap of the U is free");
        // A quarter turn makes it a C open to the left: its columns over the posts have two
        // intervals, with room between them.
        let turned = footprint(&u, 1.0, 1, 0.5, 0.0, 100).unwrap();
        assert_eq!(turned.column(0), &[(0, 2), (4, 6)]);
        assert_eq!((turned.bottom[0], turned.top[0]), (0, 6));
        assert_eq!(turned.column(5), &[(0, 6)], "the base");
    }
}
