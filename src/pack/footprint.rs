//! Charts as the packer sees them: normalized to their 3D area, turned to their smallest box,
//! and measured per grid column (the footprint), dilated by half the margin.

use glam::DVec2;

use super::PackOptions;
use super::hull::{convex_hull, minimal_box_rotation};
use crate::mesh::{FaceId, TriMesh, UvLayout};

/// A chart normalized to 3D scale and rotated to its smallest bounding box, corner at (0, 0).
pub(super) struct PreparedChart {
    /// Triangles of the chart in the normalized frame.
    pub(super) triangles: Vec<[DVec2; 3]>,
    /// The chart's outline, as directed edges, when all its triangles turn the same way: then
    /// the outline alone tells which cells the triangles cover (see [`footprint`]).
    outline: Option<Vec<[DVec2; 2]>>,
    /// The chart turned by each of [`ORIENTATIONS`] angles, evenly spaced over the full turn.
    pub(super) orientations: Vec<Orientation>,
}

/// Turns tried per chart: every 22.5°. Charts are curved and concave; a turn between the
/// quarter turns often lets one chart's bulge into another's hollow.
pub(super) const ORIENTATIONS: usize = 16;

/// A chart turned by one angle, moved back to the first quadrant.
#[derive(Clone, Copy, Debug)]
pub(super) struct Orientation {
    /// The turn, as a unit complex number (exact for the quarter turns).
    rotation: DVec2,
    /// The turned chart's lowest corner, subtracted so it starts at the origin.
    lowest: DVec2,
    /// The turned chart's box.
    pub(super) size: DVec2,
}

impl Orientation {
    /// Point `p` of the chart's frame in this orientation's frame.
    pub(super) fn apply(&self, p: DVec2) -> DVec2 {
        self.rotation.rotate(p) - self.lowest
    }
}

impl PreparedChart {
    pub(super) fn new(triangles: Vec<[DVec2; 3]>) -> Self {
        let outline = outline(&triangles);
        let points: Vec<DVec2> = triangles.iter().flatten().copied().collect();
        let hull = convex_hull(&points);
        let orientations = (0..ORIENTATIONS)
            .map(|o| {
                let rotation = if (4 * o) % ORIENTATIONS == 0 {
                    [DVec2::X, DVec2::Y, -DVec2::X, -DVec2::Y][4 * o / ORIENTATIONS]
                } else {
                    DVec2::from_angle(o as f64 * std::f64::consts::TAU / ORIENTATIONS as f64)
                };
                if hull.is_empty() {
                    return Orientation {
                        rotation,
                        lowest: DVec2::ZERO,
                        size: DVec2::ZERO,
                    };
                }
                let (lo, hi) =
                    hull.iter()
                        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
                            let q = rotation.rotate(*p);
                            (lo.min(q), hi.max(q))
                        });
                Orientation {
                    rotation,
                    lowest: lo,
                    size: hi - lo,
                }
            })
            .collect();
        Self {
            triangles,
            outline,
            orientations,
        }
    }

    /// The chart's box, in its own orientation (the first).
    pub(super) fn size(&self) -> DVec2 {
        self.orientations[0].size
    }
}

/// The edges of `triangles` that no other triangle's edge cancels (an edge shared in UV is
/// walked once each way), directed as their triangle walks them; `None` if the triangles do
/// not all turn the same way (a fold), where the outline would not tell what they cover, or
/// when one has no area: two corners at one point make its other two edges cancel each other,
/// and the segment it covers would be left out.
///
/// With one orientation, the winding number of the outline at a point is the number of
/// triangles over it, so "winding number not zero" is "covered", overlaps included.
fn outline(triangles: &[[DVec2; 3]]) -> Option<Vec<[DVec2; 2]>> {
    let (mut positive, mut negative) = (false, false);
    for t in triangles {
        let sign = (t[1] - t[0]).perp_dot(t[2] - t[0]);
        if sign == 0.0 || sign.is_nan() {
            return None;
        }
        positive |= sign > 0.0;
        negative |= sign < 0.0;
    }
    if positive && negative {
        return None;
    }
    // Each edge under its endpoints' bits, lower first, +1 walked from the lower end.
    type Bits = (u64, u64);
    let bits = |p: DVec2| -> Bits { (p.x.to_bits(), p.y.to_bits()) };
    let mut edges: Vec<(Bits, Bits, i32, [DVec2; 2])> = triangles
        .iter()
        .flat_map(|t| (0..3).map(move |k| [t[k], t[(k + 1) % 3]]))
        .map(|[a, b]| {
            if bits(a) < bits(b) {
                (bits(a), bits(b), 1, [a, b])
            } else {
                (bits(b), bits(a), -1, [b, a])
            }
        })
        .collect();
    edges.sort_unstable_by_key(|e| (e.0, e.1, e.2));
    let mut outline = Vec::new();
    for run in edges.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)) {
        let net: i32 = run.iter().map(|e| e.2).sum();
        let [low, high] = run[0].3;
        let directed = if net > 0 { [low, high] } else { [high, low] };
        outline.extend(std::iter::repeat_n(directed, net.unsigned_abs() as usize));
    }
    Some(outline)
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
    // UVs far from unit size (1e300 in a file) are divided by the layout's extent first, so
    // that their areas neither overflow nor vanish.
    let (lo, hi) = layout
        .corner_uvs
        .iter()
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(*p), hi.max(*p))
        });
    let extent = (hi - lo).max_element();
    let unit = if (1e-100..=1e100).contains(&extent) || !extent.is_finite() || extent <= 0.0 {
        1.0
    } else {
        1.0 / extent
    };
    let uv = |f: usize, k: usize| layout.uv(FaceId::from_index(f).corner(k)) * unit;
    // Each chart's scale to its surface area; a chart with no area on the surface or in UV
    // (where its own would make it a point, or infinite) takes the median of the others'.
    let densities: Vec<Option<f64>> = faces_of
        .iter()
        .map(|faces| {
            let area_3d: f64 = faces.iter().map(|&f| mesh.triangle_area(f)).sum();
            let area_uv: f64 = faces
                .iter()
                .map(|&f| 0.5 * (uv(f, 1) - uv(f, 0)).perp_dot(uv(f, 2) - uv(f, 0)).abs())
                .sum();
            let density = (area_3d / area_uv).sqrt();
            (density.is_finite() && density > 0.0).then_some(density)
        })
        .collect();
    let mut valid: Vec<f64> = densities.iter().flatten().copied().collect();
    valid.sort_by(f64::total_cmp);
    let median = valid.get(valid.len() / 2).copied().unwrap_or(1.0);
    faces_of
        .iter()
        .zip(&densities)
        .map(|(faces, density)| {
            let scale = if options.keep_chart_scale {
                1.0
            } else {
                density.unwrap_or(median)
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
            let triangles = rotated
                .chunks_exact(3)
                .map(|t| [t[0] - lo, t[1] - lo, t[2] - lo])
                .collect();
            PreparedChart::new(triangles)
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
///
/// A chart with an outline marks the same cover from the outline alone, in time that grows
/// with its border instead of its triangles: each outline edge marks the cells it crosses,
/// and each column the runs where the outline winds around the column's centre line. A
/// covered point's cell is marked either way: the row from it to the centre line either
/// stays covered (a run) or crosses the outline in that cell.
pub(super) fn footprint(
    chart: &PreparedChart,
    scale: f64,
    orientation: usize,
    cell: f64,
    pad: f64,
    limit: usize,
) -> Option<Footprint> {
    let orientation = chart.orientations[orientation];
    let map = |p: DVec2| orientation.apply(p) * scale + DVec2::splat(pad);
    let size = orientation.size * scale + DVec2::splat(2.0 * pad);
    let width = ceil_to_index(size.x / cell).max(1);
    let rows = ceil_to_index(size.y / cell).max(1) + 1;
    if width > limit || rows > limit + 1 {
        return None;
    }
    // Marked cells, column after column.
    let mut marked = vec![false; width * rows];
    // Rows from y0 to y1 (widened by the pad) in a column: at least one, unless `thin` is a
    // line along a row's border (an outline edge there; the cells beside it are marked
    // through the triangle it bounds).
    let mut mark = |column: usize, y0: f64, y1: f64, thin: bool| {
        let low = floor_to_index((y0 - pad) / cell).min(rows - 1);
        let high = ceil_to_index((y1 + pad) / cell);
        if thin && high <= low {
            return;
        }
        let high = high.clamp(low + 1, rows);
        marked[column * rows + low..column * rows + high].fill(true);
    };
    let columns_of = |lo_x: f64, hi_x: f64| {
        let first = floor_to_index(lo_x / cell).min(width - 1);
        let last = floor_to_index(hi_x / cell).min(width - 1);
        first..=last
    };
    if let Some(outline) = &chart.outline {
        // (column, y, +1 or −1): where the outline crosses a column's centre line.
        let mut crossings: Vec<(usize, f64, i32)> = Vec::new();
        for edge in outline {
            let [a, b] = edge.map(map);
            for column in columns_of(a.x.min(b.x), a.x.max(b.x)) {
                let (x0, x1) = (column as f64 * cell, (column + 1) as f64 * cell);
                if let Some((y0, y1)) = clip_segment_to_strip(a, b, x0, x1) {
                    mark(column, y0, y1, true);
                }
                let centre = x0 + 0.5 * cell;
                if (a.x <= centre) != (b.x <= centre) {
                    let y = a.y + (b.y - a.y) * (centre - a.x) / (b.x - a.x);
                    crossings.push((column, y, if b.x > a.x { 1 } else { -1 }));
                }
            }
        }
        crossings.sort_unstable_by(|p, q| p.0.cmp(&q.0).then(p.1.total_cmp(&q.1)));
        for column_crossings in crossings.chunk_by(|p, q| p.0 == q.0) {
            let mut winding = 0;
            let mut from = 0.0;
            for &(column, y, direction) in column_crossings {
                if winding == 0 {
                    from = y;
                }
                winding += direction;
                if winding == 0 {
                    mark(column, from, y, false);
                }
            }
        }
    } else {
        for t in &chart.triangles {
            let t = t.map(map);
            let lo_x = t[0].x.min(t[1].x).min(t[2].x);
            let hi_x = t[0].x.max(t[1].x).max(t[2].x);
            for column in columns_of(lo_x, hi_x) {
                let (x0, x1) = (column as f64 * cell, (column + 1) as f64 * cell);
                if let Some((y0, y1)) = clip_to_strip(&t, x0, x1) {
                    mark(column, y0, y1, false);
                }
            }
        }
    }
    // Dilate by the padding horizontally too: a column takes the marks of its neighbours
    // within `pad`.
    let reach = ceil_to_index(pad / cell);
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

/// `x.floor().max(0.0) as usize`, without the call to libm's `floor` that the baseline
/// x86-64 target makes (it has no rounding instruction): `as` truncates toward zero, which is
/// the floor from 0 up, and below 0 (or for NaN) both give 0.
fn floor_to_index(x: f64) -> usize {
    x.max(0.0) as usize
}

/// `x.ceil().max(0.0) as usize`, as [`floor_to_index`] does it: the truncation, plus one when
/// it fell short of `x`.
fn ceil_to_index(x: f64) -> usize {
    let truncated = x.max(0.0) as usize;
    if (truncated as f64) < x {
        truncated.saturating_add(1)
    } else {
        truncated
    }
}

/// The y range of segment `a`–`b` inside the vertical strip `x0 ≤ x ≤ x1`, if it reaches it.
fn clip_segment_to_strip(a: DVec2, b: DVec2, x0: f64, x1: f64) -> Option<(f64, f64)> {
    let (lo_x, hi_x) = (a.x.min(b.x), a.x.max(b.x));
    if hi_x < x0 || lo_x > x1 {
        return None;
    }
    let y_at = |x: f64| {
        if b.x == a.x {
            a.y
        } else {
            a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x)
        }
    };
    let (y0, y1) = if b.x == a.x {
        (a.y, b.y)
    } else {
        (y_at(lo_x.max(x0)), y_at(hi_x.min(x1)))
    };
    Some((y0.min(y1), y0.max(y1)))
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

/// The triangles of an `n` × `n` grid of quads whose corner `(i, j)` is at `point(i, j)`, two
/// per quad, for the tests' charts.
#[cfg(test)]
pub(super) fn grid_triangles(n: usize, point: impl Fn(usize, usize) -> DVec2) -> Vec<[DVec2; 3]> {
    let mut triangles = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let (a, b, c, d) = (
                point(i, j),
                point(i + 1, j),
                point(i + 1, j + 1),
                point(i, j + 1),
            );
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    triangles
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_from_floor_and_ceil_without_libm_are_theirs() {
        let values = [
            -1e300,
            -2.5,
            -1.0,
            -0.5,
            -0.0,
            0.0,
            1e-300,
            0.25,
            0.5,
            1.0,
            1.0 + 1e-15,
            2.999,
            3.0,
            4096.5,
            1e15 + 0.5,
            1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        for x in values {
            assert_eq!(
                floor_to_index(x),
                x.floor().max(0.0) as usize,
                "floor of {x}"
            );
            assert_eq!(ceil_to_index(x), x.ceil().max(0.0) as usize, "ceil of {x}");
        }
    }

    /// The orientation a quarter turn counter-clockwise from the chart's own.
    const QUARTER: usize = ORIENTATIONS / 4;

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
        assert!(charts[0].size().x >= charts[0].size().y, "wider than tall");
    }

    #[test]
    fn footprints_cover_the_chart_and_its_padding() {
        let chart = PreparedChart::new(vec![[
            DVec2::ZERO,
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
        ]]);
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

    /// A mesh of `n` × `n` quads bent into a C and wrinkled, as a chart.
    fn bent_chart(n: usize) -> PreparedChart {
        let point = |i: usize, j: usize| {
            let (s, t) = (i as f64 / n as f64, j as f64 / n as f64);
            let angle = 0.3 + 4.5 * s;
            let radius = 1.0 + 0.6 * t + 0.05 * (17.0 * s).sin();
            DVec2::new(2.0 + radius * angle.cos(), 2.0 + radius * angle.sin())
        };
        PreparedChart::new(grid_triangles(n, point))
    }

    #[test]
    fn the_outline_marks_the_cells_the_triangles_cover() {
        let chart = bent_chart(24);
        assert!(chart.outline.as_ref().is_some_and(|o| o.len() == 4 * 24));
        let by_triangles = PreparedChart {
            outline: None,
            ..PreparedChart::new(chart.triangles.clone())
        };
        for (cell, pad, turns) in [
            (0.05, 0.0, 0),
            (0.13, 0.02, 1),
            (0.5, 0.3, 3),
            (0.2, 0.1, QUARTER),
        ] {
            let fast = footprint(&chart, 1.0, turns, cell, pad, 1000).unwrap();
            let exact = footprint(&by_triangles, 1.0, turns, cell, pad, 1000).unwrap();
            // Every triangle's cells are marked, corners and centres (the cover, dilated).
            let rows_of = |print: &Footprint, column: usize| -> Vec<i64> {
                print
                    .column(column)
                    .iter()
                    .flat_map(|&(s, e)| s..e)
                    .collect()
            };
            for column in 0..exact.width() {
                assert_eq!(
                    rows_of(&fast, column),
                    rows_of(&exact, column),
                    "column {column} at cell {cell}, pad {pad}"
                );
            }
        }
    }

    #[test]
    fn a_folded_chart_is_measured_by_its_triangles() {
        let mut chart = bent_chart(4);
        chart.triangles[3].swap(0, 1);
        let folded = PreparedChart::new(chart.triangles);
        assert!(folded.outline.is_none());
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
        let u = PreparedChart::new(triangles);
        let print = footprint(&u, 1.0, 0, 0.5, 0.0, 100).unwrap();
        assert_eq!(print.column(0), &[(0, 6)]);
        assert_eq!(print.column(2), &[(0, 2)], "the gap of the U is free");
        // A quarter turn makes it a C open to the left: its columns over the posts have two
        // intervals, with room between them.
        let turned = footprint(&u, 1.0, QUARTER, 0.5, 0.0, 100).unwrap();
        assert_eq!(turned.column(0), &[(0, 2), (4, 6)]);
        assert_eq!((turned.bottom[0], turned.top[0]), (0, 6));
        assert_eq!(turned.column(5), &[(0, 6)], "the base");
    }
}
