//! Packing charts into the unit square.
//!
//! Lévy et al., "Least squares conformal maps for automatic texture atlas generation", 2002,
//! section 5 ("Tetris" packing): charts are placed one by one, largest first, on top of a
//! horizon, at the position that wastes the least area between the horizon and the chart's
//! lower outline.
//!
//! 1. Each chart is scaled so its UV area equals its 3D area (uniform texel density) and rotated
//!    to its smallest bounding box (rotating calipers over its convex hull).
//! 2. At a trial scale, each chart's outline is measured exactly per column of a grid (the y
//!    range of its triangles clipped to the column), dilated by half the margin on every side,
//!    so charts placed on the horizon can never come closer than the margin.
//! 3. Charts are placed in decreasing height, each in the orientation (0° or 90°) and column that
//!    wastes least; the largest scale at which everything fits in the square is found by
//!    bisection.
//!
//! Everything is ordered by chart index on ties: the same input gives the same layout.

use glam::DVec2;

use crate::mesh::{TriMesh, UvLayout};

#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PackOptions {
    /// Gap between charts in texels; charts keep half of it from the square's edge.
    pub margin_texels: f64,
    /// Texture size the margin is measured in (texels per unit of UV).
    pub texture_size: u32,
    /// Also try each chart turned by 90°.
    pub allow_rotation: bool,
}

impl Default for PackOptions {
    fn default() -> Self {
        Self {
            margin_texels: 4.0,
            texture_size: 1024,
            allow_rotation: true,
        }
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct PackReport {
    /// Chart area over the square's area.
    pub utilization: f64,
    /// Scale from 3D length to UV length.
    pub scale: f64,
    /// Columns of the placement grid.
    pub grid_columns: usize,
}

/// A chart normalized to 3D scale and rotated to its smallest bounding box, corner at (0, 0).
struct PreparedChart {
    /// Triangles of the chart in the normalized frame.
    triangles: Vec<[DVec2; 3]>,
    size: DVec2,
}

/// A chart's footprint on the grid: per column, the lowest and highest occupied cell.
struct Footprint {
    bottom: Vec<i64>,
    top: Vec<i64>,
}

/// Packs all charts of `layout` into [0, 1]² and returns the report. `mesh` supplies the 3D
/// areas; faces and corners are those of the layout.
pub fn pack(mesh: &TriMesh, layout: &mut UvLayout, options: PackOptions) -> PackReport {
    let charts = prepare(mesh, layout);
    if charts.is_empty() {
        return PackReport::default();
    }
    let margin = options.margin_texels / options.texture_size.max(1) as f64;
    let columns = (options.texture_size as usize / 2).clamp(128, 1024);
    let total_area: f64 = charts.iter().map(chart_area).sum();

    // Bisection on the scale: an upper bound where area alone would fill the square, a lower
    // bound where everything fits for sure.
    let mut high = (1.0 / total_area.max(1e-300)).sqrt();
    let mut low = 0.0;
    let mut best: Option<(f64, Vec<Placement>)> = None;
    for _ in 0..18 {
        let trial = if best.is_none() && low == 0.0 {
            high * 0.5
        } else {
            0.5 * (low + high)
        };
        match place_all(&charts, trial, margin, columns, options.allow_rotation) {
            Some(placements) => {
                low = trial;
                best = Some((trial, placements));
            }
            None => high = trial,
        }
        if best.is_some() && (high - low) / high < 2e-3 {
            break;
        }
    }
    let (scale, placements) = best.unwrap_or_else(|| {
        // Bisection found nothing that fits (only when margins alone fill the square):
        // shrink until it does.
        let mut scale = high * 0.5;
        loop {
            scale *= 0.5;
            if let Some(p) = place_all(&charts, scale, margin, columns, options.allow_rotation) {
                return (scale, p);
            }
        }
    });
    apply(layout, &charts, &placements, scale, 0.5 * margin);
    let utilization = total_area * scale * scale;
    PackReport {
        utilization,
        scale,
        grid_columns: columns,
    }
}

fn chart_area(chart: &PreparedChart) -> f64 {
    chart
        .triangles
        .iter()
        .map(|[a, b, c]| 0.5 * (*b - *a).perp_dot(*c - *a).abs())
        .sum()
}

/// Per chart: faces' UVs scaled to 3D area, rotated to the minimal-area bounding box.
fn prepare(mesh: &TriMesh, layout: &UvLayout) -> Vec<PreparedChart> {
    let mut faces_of = vec![Vec::new(); layout.chart_count];
    for (f, &c) in layout.face_chart.iter().enumerate() {
        faces_of[c as usize].push(f);
    }
    faces_of
        .iter()
        .map(|faces| {
            let area_3d: f64 = faces.iter().map(|&f| mesh.triangle_area(f)).sum();
            let uv = |f: usize, k: usize| layout.corner_uvs[3 * f + k];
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

/// The rotation (as a unit complex number) that gives `points` their smallest-area bounding box,
/// wider than tall. Rotating calipers: the best box has a side along a hull edge.
fn minimal_box_rotation(points: &[DVec2]) -> DVec2 {
    let hull = convex_hull(points);
    if hull.len() < 3 {
        return DVec2::X;
    }
    let mut best = (f64::INFINITY, DVec2::X);
    for k in 0..hull.len() {
        let edge = hull[(k + 1) % hull.len()] - hull[k];
        if edge.length_squared() == 0.0 {
            continue;
        }
        let direction = edge.normalize();
        // Rotating by the conjugate of `direction` lays the edge along +u.
        let rotation = DVec2::new(direction.x, -direction.y);
        let (lo, hi) = hull
            .iter()
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
                let q = rotation.rotate(*p);
                (lo.min(q), hi.max(q))
            });
        let size = hi - lo;
        let area = size.x * size.y;
        if area < best.0 * (1.0 - 1e-12) {
            // Wider than tall: fewer, flatter rows on the horizon.
            let rotation = if size.y > size.x {
                rotation.rotate(DVec2::new(0.0, -1.0))
            } else {
                rotation
            };
            best = (area, rotation);
        }
    }
    best.1
}

/// Andrew's monotone chain; counter-clockwise, no collinear points.
fn convex_hull(points: &[DVec2]) -> Vec<DVec2> {
    let mut sorted: Vec<DVec2> = points.to_vec();
    sorted.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    sorted.dedup();
    if sorted.len() < 3 {
        return sorted;
    }
    let mut hull: Vec<DVec2> = Vec::with_capacity(2 * sorted.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &DVec2>> = if pass == 0 {
            Box::new(sorted.iter())
        } else {
            Box::new(sorted.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && (hull[hull.len() - 1] - hull[hull.len() - 2]).perp_dot(p - hull[hull.len() - 2])
                    <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// A chart's place: its orientation and its lower-left corner in UV.
#[derive(Clone, Copy, Debug)]
struct Placement {
    turned: bool,
    offset: DVec2,
}

/// The footprint of a chart at `scale` on a grid of `cell`-sized cells, dilated by `pad` UV.
fn footprint(chart: &PreparedChart, scale: f64, turned: bool, cell: f64, pad: f64) -> Footprint {
    let map = |p: DVec2| {
        let q = if turned {
            DVec2::new(chart.size.y - p.y, p.x)
        } else {
            p
        };
        q * scale + DVec2::splat(pad)
    };
    let size = if turned {
        DVec2::new(chart.size.y, chart.size.x)
    } else {
        chart.size
    } * scale
        + DVec2::splat(2.0 * pad);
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

/// The y range of triangle `t` inside the vertical strip `x0 ≤ x ≤ x1`, if it reaches it.
fn clip_to_strip(t: &[DVec2; 3], x0: f64, x1: f64) -> Option<(f64, f64)> {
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

/// Places every chart at `scale`; `None` if they do not fit in the unit square.
fn place_all(
    charts: &[PreparedChart],
    scale: f64,
    margin: f64,
    columns: usize,
    allow_rotation: bool,
) -> Option<Vec<Placement>> {
    let cell = 1.0 / columns as f64;
    let pad = 0.5 * margin;
    let rows = columns as i64;
    // Tallest first (the taller side after the wide-box rotation is the height).
    let mut order: Vec<usize> = (0..charts.len()).collect();
    order.sort_by(|&a, &b| {
        let (ha, hb) = (
            charts[a].size.y.min(charts[a].size.x),
            charts[b].size.y.min(charts[b].size.x),
        );
        hb.total_cmp(&ha).then(a.cmp(&b))
    });
    // Footprints include their padding, so the first row is free to use.
    let mut horizon = vec![-1i64; columns];
    let mut placements = vec![
        Placement {
            turned: false,
            offset: DVec2::ZERO
        };
        charts.len()
    ];
    for &c in &order {
        let orientations: Vec<(bool, Footprint)> = [false, true]
            .into_iter()
            .filter(|&turned| !turned || allow_rotation)
            .map(|turned| (turned, footprint(&charts[c], scale, turned, cell, pad)))
            .collect();
        let mut best: Option<(f64, i64, usize, usize)> = None;
        for (o, (_, print)) in orientations.iter().enumerate() {
            let width = print.bottom.len();
            if width > columns {
                continue;
            }
            for x in 0..=columns - width {
                // Lowest y where the chart's bottom clears the horizon in every column.
                let mut y = i64::MIN;
                for i in 0..width {
                    if print.bottom[i] != i64::MAX {
                        y = y.max(horizon[x + i] + 1 - print.bottom[i]);
                    }
                }
                let highest = (0..width)
                    .filter(|&i| print.top[i] != i64::MIN)
                    .map(|i| y + print.top[i])
                    .max()
                    .unwrap_or(y);
                if highest > rows {
                    continue;
                }
                let waste: f64 = (0..width)
                    .filter(|&i| print.bottom[i] != i64::MAX)
                    .map(|i| (y + print.bottom[i] - horizon[x + i] - 1) as f64)
                    .sum();
                // Least waste, with a pull towards low placements; ties go to the leftmost.
                let cost = waste + 0.5 * highest as f64 * width as f64 / columns as f64;
                if best.is_none_or(|b| cost < b.0) {
                    best = Some((cost, y, x, o));
                }
            }
        }
        let (_, y, x, o) = best?;
        let (turned, print) = &orientations[o];
        let turned = *turned;
        for i in 0..print.top.len() {
            if print.top[i] != i64::MIN {
                horizon[x + i] = horizon[x + i].max(y + print.top[i] - 1);
            }
        }
        placements[c] = Placement {
            turned,
            offset: DVec2::new(x as f64 * cell, y as f64 * cell),
        };
    }
    Some(placements)
}

/// Writes the packed UVs back into the layout.
fn apply(
    layout: &mut UvLayout,
    charts: &[PreparedChart],
    placements: &[Placement],
    scale: f64,
    pad: f64,
) {
    let mut next_triangle = vec![0usize; charts.len()];
    for f in 0..layout.face_chart.len() {
        let c = layout.face_chart[f] as usize;
        let chart = &charts[c];
        let placement = placements[c];
        let t = chart.triangles[next_triangle[c]];
        next_triangle[c] += 1;
        for k in 0..3 {
            let p = t[k];
            let q = if placement.turned {
                DVec2::new(chart.size.y - p.y, p.x)
            } else {
                p
            };
            layout.corner_uvs[3 * f + k] = placement.offset + q * scale + DVec2::splat(pad);
        }
    }
}
