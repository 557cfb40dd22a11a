//! Packing charts into the unit square.
//!
//! After Lévy et al., "Least squares conformal maps for automatic texture atlas generation",
//! 2002, section 5 ("Tetris" packing): charts are placed one by one, largest first, each as low
//! as it goes. Where the paper keeps only a horizon, this keeps every column's occupied
//! intervals, so a chart can also drop into a gap left under an earlier chart's overhang.
//!
//! 1. Each chart is scaled so its UV area equals its 3D area (uniform texel density) and rotated
//!    to its smallest bounding box (rotating calipers over its convex hull).
//! 2. At a trial scale, each chart's outline is measured exactly per column of a grid (the y
//!    range of its triangles clipped to the column), dilated by half the margin on every side,
//!    so charts placed on the horizon can never come closer than the margin.
//! 3. Charts are placed in decreasing area, each in the orientation (0° or 90°) and position
//!    with the lowest top (bottom-left); the largest scale at which everything fits in the square
//!    is found by bisection.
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
    pack_around(mesh, layout, options, &[])
}

/// [`pack`], keeping clear of `obstacles` (UV triangles that stay where they are).
fn pack_around(
    mesh: &TriMesh,
    layout: &mut UvLayout,
    options: PackOptions,
    obstacles: &[[DVec2; 3]],
) -> PackReport {
    let charts = prepare(mesh, layout);
    if charts.is_empty() {
        return PackReport::default();
    }
    let margin = options.margin_texels / options.texture_size.max(1) as f64;
    let columns = (options.texture_size as usize / 2).clamp(128, 1024);
    if charts.len() == 1 && obstacles.is_empty() {
        // One chart: its smallest box, scaled to fill the square inside the margin (in a
        // square, turning it changes nothing).
        let size = charts[0].size;
        let longest = size.x.max(size.y).max(1e-300);
        let scale = (1.0 - margin).max(0.0) / longest;
        let placement = Placement {
            turned: false,
            offset: DVec2::ZERO,
        };
        apply(layout, &charts, &[placement], scale, 0.5 * margin);
        return PackReport {
            utilization: chart_area(&charts[0]) * scale * scale,
            scale,
            grid_columns: 0,
        };
    }
    let total_area: f64 = charts.iter().map(chart_area).sum();
    let coarse_columns = (columns / 4).max(64);
    let fine_grid = obstacle_grid(obstacles, columns, 0.5 * margin);
    let coarse_grid = obstacle_grid(obstacles, coarse_columns, 0.5 * margin);
    let place = |scale: f64, columns: usize| {
        let grid = if columns == coarse_columns {
            &coarse_grid
        } else {
            &fine_grid
        };
        place_all(&charts, scale, margin, grid, options.allow_rotation)
    };

    // The search for the largest scale that fits runs first on a coarse grid, where a round
    // costs about a sixteenth; the fine grid then only refines a narrow bracket above it.
    // Upper bound: area alone fills the square.
    let area_bound = (1.0 / total_area.max(1e-300)).sqrt();
    let coarse = largest_fitting_scale(0.0, area_bound, 1e-2, |s| place(s, coarse_columns));
    let (low, high) = match &coarse {
        Some((scale, _)) => (*scale, (scale * 1.15).min(area_bound)),
        None => (0.0, area_bound),
    };
    let fine = largest_fitting_scale(low, high, 5e-3, |s| place(s, columns));
    let (scale, placements) = match (fine, coarse) {
        (Some((scale, placements)), _) => (scale, placements),
        // Greedy placement on the fine grid can fail where the coarse one succeeded; the
        // coarse placements are a valid layout in their own right.
        (None, Some(coarse)) => coarse,
        (None, None) => {
            // Nothing fits at any scale the bisection tried (when margins alone fill the
            // square, or kept charts leave no room): shrink until it does, and past 40 halvings
            // give up on keeping clear of the kept charts.
            let empty = vec![Column::default(); columns];
            let mut scale = area_bound * 0.5;
            let mut halvings = 0;
            loop {
                scale *= 0.5;
                halvings += 1;
                let placed = if halvings <= 40 {
                    place(scale, columns)
                } else {
                    place_all(&charts, scale, margin, &empty, options.allow_rotation)
                };
                if let Some(p) = placed {
                    break (scale, p);
                }
            }
        }
    };
    apply(layout, &charts, &placements, scale, 0.5 * margin);
    let utilization = total_area * scale * scale;
    PackReport {
        utilization,
        scale,
        grid_columns: columns,
    }
}

/// [`pack`] for the charts with `keep[chart]` false; charts kept (those the user pinned) stay
/// exactly where they are, and the others are packed into the rest of the unit square, around
/// them. Returns `None` for the report when every chart is kept.
pub fn pack_keeping(
    mesh: &TriMesh,
    layout: &mut UvLayout,
    options: PackOptions,
    keep: &[bool],
) -> Option<PackReport> {
    if !keep.iter().any(|&k| k) {
        return Some(pack(mesh, layout, options));
    }
    let moving: Vec<usize> = (0..layout.face_chart.len())
        .filter(|&f| {
            !keep
                .get(layout.face_chart[f] as usize)
                .copied()
                .unwrap_or(false)
        })
        .collect();
    if moving.is_empty() {
        return None;
    }
    // Charts renumbered in order, as a layout of their own.
    let mut new_chart = vec![u32::MAX; layout.chart_count];
    let mut next = 0;
    let mut face_chart = Vec::with_capacity(moving.len());
    let mut corner_uvs = Vec::with_capacity(3 * moving.len());
    let mut triangles = Vec::with_capacity(moving.len());
    for &f in &moving {
        let old = layout.face_chart[f] as usize;
        if new_chart[old] == u32::MAX {
            new_chart[old] = next;
            next += 1;
        }
        face_chart.push(new_chart[old]);
        corner_uvs.extend_from_slice(&layout.corner_uvs[3 * f..3 * f + 3]);
        triangles.push(mesh.triangles[f]);
    }
    let sub_mesh = TriMesh::new(mesh.positions.clone(), triangles);
    let mut sub_layout = UvLayout {
        corner_uvs,
        face_chart,
        chart_count: next as usize,
    };
    let obstacles: Vec<[DVec2; 3]> = (0..layout.face_chart.len())
        .filter(|&f| {
            keep.get(layout.face_chart[f] as usize)
                .copied()
                .unwrap_or(false)
        })
        .map(|f| [0, 1, 2].map(|k| layout.corner_uvs[3 * f + k]))
        .collect();
    let report = pack_around(&sub_mesh, &mut sub_layout, options, &obstacles);
    for (k, &f) in moving.iter().enumerate() {
        layout.corner_uvs[3 * f..3 * f + 3]
            .copy_from_slice(&sub_layout.corner_uvs[3 * k..3 * k + 3]);
    }
    // Utilization counts every chart, kept ones included.
    let uv_area: f64 = layout
        .corner_uvs
        .chunks_exact(3)
        .map(|t| 0.5 * (t[1] - t[0]).perp_dot(t[2] - t[0]).abs())
        .sum();
    Some(PackReport {
        utilization: uv_area,
        ..report
    })
}

/// Search for the largest scale in `(low, high)` at which `place` succeeds, to a relative
/// tolerance; `low` is known to fit (or is 0). Returns the best fitting scale tried and its
/// placements, or `None` if no trial fitted.
///
/// Once the bracket is known, two trials at its thirds run at once, one per thread, and cut
/// it to a third per step instead of a half. The trials depend only on the bracket, never on
/// which thread finishes first, so the result is the same on any number of cores.
fn largest_fitting_scale(
    mut low: f64,
    mut high: f64,
    tolerance: f64,
    place: impl Fn(f64) -> Option<Vec<Placement>> + Sync,
) -> Option<(f64, Vec<Placement>)> {
    let mut best = None;
    for _ in 0..24 {
        if (high - low) / high < tolerance && (best.is_some() || low > 0.0) {
            break;
        }
        if low == 0.0 {
            // From nothing, try half the bound first: most layouts fit there.
            let trial = 0.5 * high;
            match place(trial) {
                Some(placements) => {
                    low = trial;
                    best = Some((trial, placements));
                }
                None => high = trial,
            }
            continue;
        }
        let (near, far) = (low + (high - low) / 3.0, low + 2.0 * (high - low) / 3.0);
        let (at_near, at_far) = std::thread::scope(|scope| {
            let far_trial = scope.spawn(|| place(far));
            let near_trial = place(near);
            (
                near_trial,
                far_trial.join().expect("a packing trial panicked"),
            )
        });
        match (at_near, at_far) {
            (_, Some(placements)) => {
                low = far;
                best = Some((far, placements));
            }
            (Some(placements), None) => {
                low = near;
                high = far;
                best = Some((near, placements));
            }
            (None, None) => high = near,
        }
    }
    best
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

/// The grid's columns with the cells `obstacles` cover (dilated by `pad`) marked occupied.
fn obstacle_grid(obstacles: &[[DVec2; 3]], columns: usize, pad: f64) -> Vec<Column> {
    let mut grid = vec![Column::default(); columns];
    let cell = 1.0 / columns as f64;
    let rows = columns as i64;
    for t in obstacles {
        let lo_x = t[0].x.min(t[1].x).min(t[2].x) - pad;
        let hi_x = t[0].x.max(t[1].x).max(t[2].x) + pad;
        if hi_x < 0.0 || lo_x > 1.0 {
            continue;
        }
        let first = (lo_x / cell).floor().clamp(0.0, (columns - 1) as f64) as usize;
        let last = (hi_x / cell).floor().clamp(0.0, (columns - 1) as f64) as usize;
        for column in first..=last {
            let (x0, x1) = (column as f64 * cell - pad, (column + 1) as f64 * cell + pad);
            if let Some((y0, y1)) = clip_to_strip(t, x0, x1) {
                let start = (((y0 - pad) / cell).floor() as i64).clamp(0, rows);
                let end = (((y1 + pad) / cell).ceil() as i64).clamp(0, rows);
                if start < end {
                    grid[column].insert(start, end);
                }
            }
        }
    }
    grid
}

/// Gaps in a column shorter than this many cells are counted as occupied: few charts fit them,
/// and every gap kept costs each later placement a search step.
const SMALLEST_GAP: i64 = 3;

/// Occupied cells of one grid column: disjoint half-open row intervals, sorted.
#[derive(Clone, Default)]
struct Column {
    intervals: Vec<(i64, i64)>,
}

impl Column {
    /// The end of an occupied interval that overlaps `[start, end)`, if any (the highest one,
    /// so that a placement can jump past it).
    fn blocking(&self, start: i64, end: i64) -> Option<i64> {
        // First interval ending after `start`.
        let first = self.intervals.partition_point(|&(_, e)| e <= start);
        let mut blocked = None;
        for &(s, e) in &self.intervals[first..] {
            if s >= end {
                break;
            }
            blocked = Some(e);
        }
        blocked
    }

    /// The lowest free row: everything below it is occupied.
    fn lowest_free(&self) -> i64 {
        match self.intervals.first() {
            Some(&(s, e)) if s <= 0 => e,
            _ => 0,
        }
    }

    fn insert(&mut self, start: i64, end: i64) {
        let at = self.intervals.partition_point(|&(s, _)| s < start);
        self.intervals.insert(at, (start, end));
        // Merge touching neighbours so the lists stay short.
        let mut merged: Vec<(i64, i64)> = Vec::with_capacity(self.intervals.len());
        for &(s, e) in &self.intervals {
            match merged.last_mut() {
                Some(last) if s <= last.1 + SMALLEST_GAP => last.1 = last.1.max(e),
                _ => merged.push((s, e)),
            }
        }
        self.intervals = merged;
    }
}

/// Places every chart at `scale`; `None` if they do not fit in the unit square.
///
/// Bottom-left placement on a grid: each chart (largest first) goes to the position with the
/// lowest top, then leftmost, where its per-column footprint meets no occupied cell. For each
/// column offset the lowest free height is found by jumping past the blocking intervals, so
/// charts also drop into gaps left under earlier charts.
fn place_all(
    charts: &[PreparedChart],
    scale: f64,
    margin: f64,
    obstacles: &[Column],
    allow_rotation: bool,
) -> Option<Vec<Placement>> {
    let columns = obstacles.len();
    let cell = 1.0 / columns as f64;
    let pad = 0.5 * margin;
    let rows = columns as i64;
    let mut order: Vec<usize> = (0..charts.len()).collect();
    order.sort_by(|&a, &b| {
        chart_area(&charts[b])
            .total_cmp(&chart_area(&charts[a]))
            .then(a.cmp(&b))
    });
    let mut grid = obstacles.to_vec();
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
        let lowest_free: Vec<i64> = grid.iter().map(Column::lowest_free).collect();
        // (top, x, y, orientation)
        let mut best: Option<(i64, usize, i64, usize)> = None;
        for (o, (_, print)) in orientations.iter().enumerate() {
            let width = print.bottom.len();
            if width > columns {
                continue;
            }
            let used: Vec<usize> = (0..width)
                .filter(|&i| print.bottom[i] != i64::MAX)
                .collect();
            let lowest_bottom = used.iter().map(|&i| print.bottom[i]).min().unwrap_or(0);
            let height = used.iter().map(|&i| print.top[i]).max().unwrap_or(0);
            // A few columns spread over the chart, for a quick lower bound on its height.
            let stride = (used.len() / 8).max(1);
            let samples: Vec<usize> = used.iter().copied().step_by(stride).collect();
            for x in 0..=columns - width {
                // Tops must stay inside the square and below the best top found so far (ties
                // go to the leftmost, found first).
                let limit = best.map_or(rows + 1, |b| b.0.min(rows + 1));
                // Most positions lose on a handful of columns: test those first.
                let quick_bound = samples
                    .iter()
                    .map(|&i| lowest_free[x + i] - print.bottom[i])
                    .fold(-lowest_bottom, i64::max);
                if quick_bound + height >= limit {
                    continue;
                }
                // Start where every column clears its solid bottom (cheap, no search), then
                // jump past whatever else blocks the chart.
                let mut y = used
                    .iter()
                    .map(|&i| lowest_free[x + i] - print.bottom[i])
                    .fold(-lowest_bottom, i64::max);
                // Scan the used columns cyclically; a blocked column lifts the chart past its
                // blocking interval, and the scan ends once every column in a row is clear.
                let mut clear = 0;
                let mut k = 0;
                while clear < used.len() {
                    if y + height >= limit {
                        break;
                    }
                    let i = used[k];
                    match grid[x + i].blocking(y + print.bottom[i], y + print.top[i]) {
                        // Lifted past the block; this column is checked again at the new height.
                        Some(end) => {
                            y = end - print.bottom[i];
                            clear = 0;
                        }
                        None => {
                            clear += 1;
                            k = if k + 1 == used.len() { 0 } else { k + 1 };
                        }
                    }
                }
                let top = y + height;
                if top >= limit {
                    continue;
                }
                if best.is_none_or(|b| (top, x) < (b.0, b.1)) {
                    best = Some((top, x, y, o));
                }
            }
        }
        let (_, x, y, o) = best?;
        let (turned, print) = &orientations[o];
        for i in 0..print.bottom.len() {
            if print.bottom[i] != i64::MAX {
                grid[x + i].insert(y + print.bottom[i], y + print.top[i]);
            }
        }
        placements[c] = Placement {
            turned: *turned,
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
