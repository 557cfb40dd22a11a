//! Packing charts into the unit square.
//!
//! After Lévy et al., "Least squares conformal maps for automatic texture atlas generation",
//! 2002, section 5 ("Tetris" packing): charts are placed one by one, largest first, each as low
//! as it goes. Where the paper keeps only a horizon, this keeps every column's occupied
//! intervals, so a chart can also drop into a gap left under an earlier chart's overhang.
//!
//! 1. Each chart is scaled so its UV area equals its 3D area (uniform texel density) and rotated
//!    to its smallest bounding box (rotating calipers over its convex hull).
//! 2. At a trial scale, each chart's true shape is measured per column of a grid (the y range
//!    of each triangle clipped to the column marks its cells), dilated by half the margin on
//!    every side, so charts can never come closer than the margin. A column of a concave
//!    chart keeps each of its runs of cells, so a smaller chart can sit in the gap between.
//!    A chart whose triangles all turn one way is measured from its outline alone (the same
//!    cells, in time of its border).
//! 3. Charts are placed in decreasing area, each in the turn (of 16, every 22.5°) and
//!    position with the lowest top; if they do not all fit, by the lowest centre of gravity
//!    (which drops concave charts into each other's hollows), then in orders near the first
//!    with neighbours swapped. How many turns, scores and orders are tried is set by the number
//!    of charts ([`placement::Effort`]): few charts get all of them, where each chart's shape
//!    decides most of the waste; a thousand get the quarter turns and one order. The largest
//!    scale at which everything fits in the square is found by a bracket search, on a coarse
//!    grid and then on the fine one; from 100 charts on, aimed by how high each fitting
//!    layout reaches (many charts' height grows smoothly with the scale).
//!
//! Everything is ordered by chart index on ties: the same input gives the same layout.
//!
//! The parts, one file each: [`footprint`] (charts normalized and measured per column),
//! [`hull`] (convex hull and the minimal box), [`placement`] (the grid and greedy
//! placement), [`occupied_bits`] (the grid's occupied rows as bits, for the placement's
//! innermost test), [`obstacles`] (kept charts' cells on the grid, kept between packs),
//! [`scale_search`] (the largest scale that fits).

mod footprint;
mod hull;
mod obstacles;
mod occupied_bits;
mod placement;
mod scale_search;

use glam::DVec2;

use crate::mesh::{FaceId, TriMesh, UvLayout};
use footprint::{PreparedChart, chart_area, prepare};
pub use hull::convex_hull_area;
use obstacles::KeptChart;
pub use obstacles::ObstacleCache;
use placement::{Column, Effort, Placed, Placement, place_all};
use scale_search::{largest_fitting_scale, largest_fitting_scale_by_height};

#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PackOptions {
    /// Gap between charts in texels; charts keep half of it from the square's edge.
    pub margin_texels: f64,
    /// Texture size the margin is measured in (texels per unit of UV).
    pub texture_size: u32,
    /// Turn charts: each to its smallest bounding box, then by whichever of 16 turns (every
    /// 22.5°) fits best. Off, every chart keeps its orientation (for textures with a
    /// direction).
    pub allow_rotation: bool,
    /// Keep the charts' sizes relative to one another, as the layout has them, instead of
    /// scaling each to its surface area (one texel density for all).
    #[serde(default)]
    pub keep_chart_scale: bool,
}

impl Default for PackOptions {
    fn default() -> Self {
        Self {
            margin_texels: 4.0,
            texture_size: 1024,
            allow_rotation: true,
            keep_chart_scale: false,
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
    /// The gap kept between charts, in texels: the one asked for, unless so many charts with
    /// it cannot fit the square at any scale; then the largest half, quarter, … of it that
    /// fits (0 when the charts are laid out on a plain grid of cells instead).
    pub margin_texels: f64,
}

impl PackReport {
    /// What to tell the user when the margin kept is less than `options` asked for (`charts`
    /// too many for it at any scale), or `None`.
    pub fn margin_note(&self, options: &PackOptions, charts: usize) -> Option<String> {
        // The margin asked for, as the packer takes it (at most a quarter of the square).
        let asked = options
            .margin_texels
            .clamp(0.0, 0.25 * options.texture_size as f64);
        (self.margin_texels < asked * (1.0 - 1e-9)).then(|| {
            format!(
                "packing: {charts} charts do not fit the square with {} texels between them \
                 on a {}-texel texture, at any scale; they were packed {} texels apart (a \
                 larger texture size or a smaller margin keeps the margin)",
                options.margin_texels, options.texture_size, self.margin_texels
            )
        })
    }
}

/// Packs all charts of `layout` into [0, 1]² and returns the report. `mesh` supplies the 3D
/// areas; faces and corners are those of the layout.
pub fn pack(mesh: &TriMesh, layout: &mut UvLayout, options: PackOptions) -> PackReport {
    pack_around(
        mesh,
        layout,
        options,
        &Obstacles::none(),
        &mut ObstacleCache::default(),
        None,
    )
}

/// The charts that stay where they are, and the layout they lie in.
struct Obstacles<'a> {
    charts: &'a [KeptChart],
    layout: &'a UvLayout,
}

impl Obstacles<'static> {
    fn none() -> Self {
        static NO_LAYOUT: UvLayout = UvLayout {
            corner_uvs: Vec::new(),
            face_chart: Vec::new(),
            chart_count: 0,
        };
        Self {
            charts: &[],
            layout: &NO_LAYOUT,
        }
    }
}

impl Obstacles<'_> {
    fn grid(&self, cache: &mut ObstacleCache, columns: usize, pad: f64) -> Vec<Column> {
        let triangle = |f: u32| self.layout.face_uvs(FaceId::from_index(f as usize));
        cache.grid(self.charts, triangle, columns, pad)
    }
}

/// [`pack`], keeping clear of the `kept` charts (their cells from `obstacles` where it has
/// them), at the scale `first_try` if everything fits at it (otherwise at the largest that
/// fits).
fn pack_around(
    mesh: &TriMesh,
    layout: &mut UvLayout,
    options: PackOptions,
    kept: &Obstacles,
    obstacles: &mut ObstacleCache,
    first_try: Option<f64>,
) -> PackReport {
    let charts = prepare(mesh, layout, options);
    if charts.is_empty() {
        return PackReport::default();
    }
    // Settings are validated before they get here; a direct caller's NaN or negative margin
    // still must not loop or write garbage.
    let texels = options.texture_size.max(1) as f64;
    let margin = options.margin_texels / texels;
    let margin = if margin.is_finite() {
        margin.clamp(0.0, 0.25)
    } else {
        0.0
    };
    let columns = (options.texture_size as usize / 2).clamp(128, 1024);
    if charts.len() == 1 && kept.charts.is_empty() {
        // One chart: its smallest box, scaled to fill the square inside the margin (in a
        // square, turning it changes nothing).
        let size = charts[0].size();
        let longest = size.x.max(size.y).max(1e-300);
        let scale = (1.0 - margin).max(0.0) / longest;
        let placement = Placement {
            orientation: 0,
            offset: DVec2::ZERO,
        };
        apply(layout, &charts, &[placement], scale, 0.5 * margin);
        return PackReport {
            utilization: chart_area(&charts[0]) * scale * scale,
            scale,
            grid_columns: 0,
            margin_texels: margin * texels,
        };
    }
    let total_area: f64 = charts.iter().map(chart_area).sum();
    let effort = Effort::for_charts(charts.len(), options.allow_rotation);
    let coarse_columns = (columns / 4).max(64);
    let fine_grid = kept.grid(obstacles, columns, 0.5 * margin);
    if let Some(scale) = first_try
        && let Some(placed) = place_all(&charts, scale, margin, &fine_grid, effort)
    {
        apply(layout, &charts, &placed.placements, scale, 0.5 * margin);
        return PackReport {
            utilization: total_area * scale * scale,
            scale,
            grid_columns: columns,
            margin_texels: margin * texels,
        };
    }
    let coarse_grid = kept.grid(obstacles, coarse_columns, 0.5 * margin);
    let place = |scale: f64, columns: usize| {
        let grid = if columns == coarse_columns {
            &coarse_grid
        } else {
            &fine_grid
        };
        place_all(&charts, scale, margin, grid, effort)
    };

    // Upper bound: area alone fills the square.
    let area_bound = (1.0 / total_area.max(1e-300)).sqrt();
    let (fine, coarse) = if kept.charts.is_empty() && charts.len() >= SMOOTH_GROWTH_CHARTS {
        search_by_height(&place, coarse_columns, columns, area_bound)
    } else {
        search_by_bracket(&place, coarse_columns, columns, area_bound)
    };
    let (scale, placements) = match (fine, coarse) {
        (Some((scale, placed)), _) => (scale, placed.placements),
        // Greedy placement on the fine grid can fail where the coarse one succeeded; the
        // coarse placements are a valid layout in their own right.
        (None, Some((scale, placed))) => (scale, placed.placements),
        (None, None) => {
            // Nothing fits at any scale the bisection tried: the kept charts leave no room, or
            // the margins alone fill the square. Shrink until it fits; past 40 halvings keep
            // clear of no kept chart, and halve the margin until it fits.
            let mut scale = area_bound * 0.5;
            let mut placed = None;
            for _ in 0..40 {
                scale *= 0.5;
                if let Some(p) = place(scale, columns) {
                    placed = Some((scale, p.placements));
                    break;
                }
            }
            match placed {
                Some(found) => found,
                None => {
                    let (scale, placements, kept_margin) =
                        fit_by_smaller_margins(&charts, margin, columns, area_bound, effort);
                    apply(layout, &charts, &placements, scale, 0.5 * kept_margin);
                    return PackReport {
                        utilization: total_area * scale * scale,
                        scale,
                        grid_columns: columns,
                        margin_texels: kept_margin * texels,
                    };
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
        margin_texels: margin * texels,
    }
}

/// From this many charts on, a layout's height grows smoothly enough with the scale to aim
/// the scale search ([`search_by_height`]); fewer charts jump (one large chart more or less
/// on a row), and the bracket search's evenly spread trials find larger fits among them.
const SMOOTH_GROWTH_CHARTS: usize = 100;

/// A scale search's outcome on the fine grid and on the coarse one.
type Searched = (Option<(f64, Placed)>, Option<(f64, Placed)>);

/// The largest scale that fits, with nothing kept: first on a coarse grid, where a trial
/// costs about a sixteenth, then on the fine one from the coarse result, each search aimed
/// by how high its layouts reach ([`largest_fitting_scale_by_height`]).
fn search_by_height(
    place: &(impl Fn(f64, usize) -> Option<Placed> + Sync),
    coarse_columns: usize,
    columns: usize,
    area_bound: f64,
) -> Searched {
    let coarse = largest_fitting_scale_by_height(
        0.5 * area_bound,
        0.75 * area_bound,
        area_bound,
        1e-2,
        |s| place(s, coarse_columns),
    );
    // The coarse grid rounds every chart and margin up to its larger cells, so the fine one
    // fits a little more (many small charts, far more): its first round tries the coarse
    // scale and one above it.
    let (start, second) = match &coarse {
        Some((scale, _)) => (*scale, (scale * 1.08).min(area_bound)),
        None => (0.5 * area_bound, 0.75 * area_bound),
    };
    let fine =
        largest_fitting_scale_by_height(start, second, area_bound, 5e-3, |s| place(s, columns));
    (fine, coarse)
}

/// The largest scale that fits for few charts, or around kept charts (whose cells make the
/// layouts' heights say little): a bracket search on a coarse grid, then on the fine grid
/// within 15 % above the coarse result (further while the bracket's top still fits).
fn search_by_bracket(
    place: &(impl Fn(f64, usize) -> Option<Placed> + Sync),
    coarse_columns: usize,
    columns: usize,
    area_bound: f64,
) -> Searched {
    let coarse = largest_fitting_scale(0.0, area_bound, 1e-2, |s| place(s, coarse_columns));
    let (low, high) = match &coarse {
        Some((scale, _)) => (*scale, (scale * 1.15).min(area_bound)),
        None => (0.0, area_bound),
    };
    let mut fine = largest_fitting_scale(low, high, 5e-3, |s| place(s, columns));
    // The coarse grid rounds every chart and margin up to its larger cells, which costs many
    // small charts far more than 15 %: when the bracket's top still fits, the largest scale
    // lies above it, and the search goes on from there.
    let mut high = high;
    while let Some((scale, _)) = &fine
        && high < area_bound
        && *scale >= high * (1.0 - 1e-2)
    {
        // One trial just above first: most often nothing fits there, and the search ends.
        let step = (*scale * 1.02).min(area_bound);
        let Some(placed) = place(step, columns) else {
            break;
        };
        high = (high * 1.5).min(area_bound);
        let found = largest_fitting_scale(step, high, 5e-3, |s| place(s, columns));
        fine = Some(found.unwrap_or((step, placed)));
    }
    (fine, coarse)
}

/// When `charts` do not fit the square even as points with `margin` between them (too many
/// charts for the margin): the largest of `margin` / 2, / 4, … with which they fit at a
/// tiny scale, then the largest scale that fits with it, on an empty grid of `columns`;
/// returns the scale, the placements and the margin kept. If they do not fit even without a
/// margin (more charts than the grid has cells), each chart is laid in a cell of a plain
/// `k` × `k` grid, all at the one scale at which the largest fits its cell.
fn fit_by_smaller_margins(
    charts: &[PreparedChart],
    margin: f64,
    columns: usize,
    area_bound: f64,
    effort: Effort,
) -> (f64, Vec<Placement>, f64) {
    let empty = vec![Column::default(); columns];
    let tiny = area_bound * 1e-9;
    // Halvings of the margin: below a millionth of a cell it is none.
    let mut kept = margin;
    while kept > 0.0 && place_all(charts, tiny, kept, &empty, effort).is_none() {
        kept = if kept * columns as f64 > 1e-6 {
            0.5 * kept
        } else {
            0.0
        };
    }
    if let Some((scale, placed)) = largest_fitting_scale(tiny, area_bound, 5e-3, |s| {
        place_all(charts, s, kept, &empty, effort)
    }) {
        return (scale, placed.placements, kept);
    }
    let k = (charts.len() as f64).sqrt().ceil().max(1.0);
    let longest = charts
        .iter()
        .map(|c| c.size().max_element())
        .fold(1e-300, f64::max);
    let placements = (0..charts.len())
        .map(|i| Placement {
            orientation: 0,
            offset: DVec2::new((i as f64 % k).floor(), (i as f64 / k).floor()) / k,
        })
        .collect();
    (1.0 / (k * longest), placements, 0.0)
}

/// [`pack`] for the charts with `keep[chart]` false; charts kept (pinned, moved or held by the
/// user) stay exactly where they are, and the others are packed into the rest of the unit
/// square, around them: at the kept charts' texel density (their UV area over their surface
/// area) where they all fit so, as large as fits otherwise. Returns `None` for the report when
/// every chart is kept. `obstacles` keeps the kept charts' cells on the grid for the next
/// call (a fresh one is fine; the layout is the same with or without it).
pub fn pack_keeping(
    mesh: &TriMesh,
    layout: &mut UvLayout,
    options: PackOptions,
    keep: &[bool],
    obstacles: &mut ObstacleCache,
) -> Option<PackReport> {
    if !keep.iter().any(|&k| k) {
        return Some(pack(mesh, layout, options));
    }
    let is_kept = |f: usize| {
        keep.get(layout.face_chart[f] as usize)
            .copied()
            .unwrap_or(false)
    };
    let moving: Vec<usize> = (0..layout.face_chart.len())
        .filter(|&f| !is_kept(f))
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
        corner_uvs.extend_from_slice(&layout.face_uvs(FaceId::from_index(f)));
        triangles.push(mesh.triangles[f]);
    }
    let sub_mesh = TriMesh::new(mesh.positions.clone(), triangles);
    let mut sub_layout = UvLayout {
        corner_uvs,
        face_chart,
        chart_count: next as usize,
    };
    // The kept charts' faces, chart by chart in order of their first faces.
    let mut kept_index = vec![usize::MAX; layout.chart_count];
    let mut kept_charts: Vec<KeptChart> = Vec::new();
    for f in (0..layout.face_chart.len()).filter(|&f| is_kept(f)) {
        let chart = layout.face_chart[f] as usize;
        if kept_index[chart] == usize::MAX {
            kept_index[chart] = kept_charts.len();
            kept_charts.push(KeptChart { faces: Vec::new() });
        }
        kept_charts[kept_index[chart]].faces.push(f as u32);
    }
    // The kept charts' density, as a scale of the packer's (each chart normalized to its
    // surface area, then scaled): √(UV area / surface area).
    let (kept_uv_area, kept_area) =
        (0..layout.face_chart.len())
            .filter(|&f| is_kept(f))
            .fold((0.0, 0.0), |(uv, area), f| {
                let [a, b, c] = layout.face_uvs(FaceId::from_index(f));
                (
                    uv + 0.5 * (b - a).perp_dot(c - a).abs(),
                    area + mesh.triangle_area(f),
                )
            });
    let density = (kept_uv_area / kept_area).sqrt();
    let density = (density.is_finite() && density > 0.0).then_some(density);
    let kept = Obstacles {
        charts: &kept_charts,
        layout,
    };
    let report = pack_around(
        &sub_mesh,
        &mut sub_layout,
        options,
        &kept,
        obstacles,
        density,
    );
    obstacles.finish();
    for (k, &f) in moving.iter().enumerate() {
        let packed = sub_layout.face_uvs(FaceId::from_index(k));
        layout
            .face_uvs_mut(FaceId::from_index(f))
            .copy_from_slice(&packed);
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
            let q = chart.orientations[placement.orientation].apply(p);
            layout.face_uvs_mut(FaceId::from_index(f))[k] =
                placement.offset + q * scale + DVec2::splat(pad);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// Two unit right triangles in 3D, as two charts side by side in UV.
    fn two_charts() -> (TriMesh, UvLayout) {
        let mesh = TriMesh::new(
            vec![
                DVec3::ZERO,
                DVec3::X,
                DVec3::Y,
                DVec3::new(5.0, 0.0, 0.0),
                DVec3::new(6.0, 0.0, 0.0),
                DVec3::new(5.0, 1.0, 0.0),
            ],
            vec![[0, 1, 2], [3, 4, 5]],
        );
        let layout = UvLayout {
            corner_uvs: vec![
                DVec2::ZERO,
                DVec2::X,
                DVec2::Y,
                DVec2::new(3.0, 0.0),
                DVec2::new(4.0, 0.0),
                DVec2::new(3.0, 1.0),
            ],
            face_chart: vec![0, 1],
            chart_count: 2,
        };
        (mesh, layout)
    }

    /// `count` unit right triangles in 3D, each its own chart, side by side in UV.
    fn triangles(count: usize) -> (TriMesh, UvLayout) {
        let mut positions = Vec::new();
        let mut corner_uvs = Vec::new();
        for i in 0..count {
            let x = 2.0 * i as f64;
            positions.extend([DVec3::new(x, 0.0, 0.0), DVec3::new(x + 1.0, 0.0, 0.0)]);
            positions.push(DVec3::new(x, 1.0, 0.0));
            corner_uvs.extend([DVec2::new(x, 0.0), DVec2::new(x + 1.0, 0.0)]);
            corner_uvs.push(DVec2::new(x, 1.0));
        }
        let triangles = (0..count as u32)
            .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
            .collect();
        let layout = UvLayout {
            corner_uvs,
            face_chart: (0..count as u32).collect(),
            chart_count: count,
        };
        (TriMesh::new(positions, triangles), layout)
    }

    #[test]
    fn too_many_charts_for_the_margin_are_packed_with_a_smaller_one_and_said_so() {
        // 4 texels of 32 are an eighth of the square: 80 charts cannot keep them at any
        // scale (this looped for ever).
        let (mesh, mut layout) = triangles(80);
        let options = PackOptions {
            margin_texels: 4.0,
            texture_size: 32,
            ..PackOptions::default()
        };
        let report = pack(&mesh, &mut layout, options);
        assert!(
            report.margin_texels > 0.0 && report.margin_texels < 4.0,
            "{report:?}"
        );
        let note = report.margin_note(&options, 80).expect("a note");
        assert!(
            note.contains("80 charts") && note.contains("4 texels"),
            "{note}"
        );
        assert!(report.utilization > 0.05, "{report:?}");
        assert!(
            layout
                .corner_uvs
                .iter()
                .all(|uv| (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y))
        );
        assert!(crate::distortion::overlapping_pairs(&mesh, &layout).is_empty());
        // With a margin that fits, no note.
        let fitting = PackOptions {
            margin_texels: 0.5,
            ..options
        };
        let report = pack(&mesh, &mut layout, fitting);
        assert_eq!(report.margin_texels, 0.5);
        assert_eq!(report.margin_note(&fitting, 80), None);
    }

    #[test]
    fn charts_too_many_for_the_grid_are_laid_out_cell_by_cell() {
        let (mesh, layout) = triangles(20);
        let charts = prepare(&mesh, &layout, PackOptions::default());
        // A grid of 2 × 2 cells holds 20 charts at no scale and no margin.
        let effort = Effort::for_charts(20, true);
        let (scale, placements, margin) = fit_by_smaller_margins(&charts, 0.1, 2, 1.0, effort);
        assert_eq!(margin, 0.0);
        let mut placed = layout.clone();
        apply(&mut placed, &charts, &placements, scale, 0.0);
        assert!(
            placed.corner_uvs.iter().all(
                |uv| (0.0..=1.0 + 1e-12).contains(&uv.x) && (0.0..=1.0 + 1e-12).contains(&uv.y)
            )
        );
        assert!(crate::distortion::overlapping_pairs(&mesh, &placed).is_empty());
    }

    #[test]
    fn packed_charts_lie_in_the_square_with_their_margin() {
        let (mesh, mut layout) = two_charts();
        let options = PackOptions {
            margin_texels: 16.0,
            texture_size: 256,
            allow_rotation: true,
            keep_chart_scale: false,
        };
        let report = pack(&mesh, &mut layout, options);
        let pad = 0.5 * 16.0 / 256.0;
        for uv in &layout.corner_uvs {
            assert!(uv.x >= pad - 1e-9 && uv.x <= 1.0 - pad + 1e-9, "{uv}");
            assert!(uv.y >= pad - 1e-9 && uv.y <= 1.0 - pad + 1e-9, "{uv}");
        }
        assert!(report.utilization > 0.3, "{report:?}");
    }

    /// Many small charts, where the margin is a large part of each: the coarse grid of the
    /// scale search rounds each chart up to a few of its cells, and a search kept within 15 %
    /// above the coarse scale left a fifth of the square empty at the top (a noisy scan of
    /// 2,560 charts: utilization 0.26, 0.35 once the search goes on above the bracket).
    #[test]
    fn many_small_charts_fill_the_square_up_to_its_top() {
        let count = 600;
        let mut positions = Vec::new();
        let mut triangles = Vec::new();
        let mut corner_uvs = Vec::new();
        let mut face_chart = Vec::new();
        for c in 0..count {
            // Triangles of a few sizes and shapes, each its own chart.
            let size = 1.0 + (c % 7) as f64 * 0.3;
            let lean = (c % 5) as f64 * 0.2;
            let corners = [
                DVec2::ZERO,
                DVec2::new(size, 0.0),
                DVec2::new(lean * size, size),
            ];
            let base = positions.len() as u32;
            positions.extend(corners.map(|q| DVec3::new(q.x, q.y, c as f64)));
            triangles.push([base, base + 1, base + 2]);
            corner_uvs.extend(corners.map(|q| q + DVec2::new(3.0 * c as f64, 0.0)));
            face_chart.push(c as u32);
        }
        let mesh = TriMesh::new(positions, triangles);
        let mut layout = UvLayout {
            corner_uvs,
            face_chart,
            chart_count: count,
        };
        let report = pack(&mesh, &mut layout, PackOptions::default());
        let top = layout.corner_uvs.iter().map(|uv| uv.y).fold(0.0, f64::max);
        let right = layout.corner_uvs.iter().map(|uv| uv.x).fold(0.0, f64::max);
        assert!(top > 0.97 && right > 0.97, "top {top}, right {right}");
        assert!(report.utilization > 0.3, "{report:?}");
    }

    #[test]
    fn bad_margins_from_a_direct_caller_neither_hang_nor_write_nan() {
        for margin in [f64::NAN, f64::INFINITY, -50.0, 1e308] {
            let (mesh, mut layout) = two_charts();
            let options = PackOptions {
                margin_texels: margin,
                texture_size: 0,
                allow_rotation: true,
                keep_chart_scale: false,
            };
            pack(&mesh, &mut layout, options);
            assert!(
                layout.corner_uvs.iter().all(|uv| uv.is_finite()),
                "margin {margin}"
            );
        }
    }

    #[test]
    fn huge_uvs_and_a_chart_with_no_surface_area_are_packed_at_a_size() {
        let area = |uvs: &[DVec2]| -> f64 {
            uvs.chunks_exact(3)
                .map(|t| 0.5 * (t[1] - t[0]).perp_dot(t[2] - t[0]).abs())
                .sum()
        };
        // UVs of 1e300 square to infinity: measured so, every chart would be a point.
        let (mesh, mut layout) = two_charts();
        for uv in &mut layout.corner_uvs {
            *uv *= 1e300;
        }
        let report = pack(&mesh, &mut layout, PackOptions::default());
        assert!(report.utilization > 0.2, "{report:?}");
        assert!(area(&layout.corner_uvs[..3]) > 0.05 && area(&layout.corner_uvs[3..]) > 0.05);
        // The second chart collapsed to a point on the surface: it takes the first's density
        // instead of vanishing.
        let (mut mesh, mut layout) = two_charts();
        mesh.positions[4] = mesh.positions[3];
        pack(&mesh, &mut layout, PackOptions::default());
        let (first, second) = (area(&layout.corner_uvs[..3]), area(&layout.corner_uvs[3..]));
        assert!((second / first - 1.0).abs() < 1e-6, "{first} {second}");
    }

    /// A chart that is a segment (a triangle with two corners at one point, as a chart with no
    /// area is laid out) is packed inside the square, in every turn and length: its two edges
    /// that cancel must not leave it with a footprint of one cell.
    #[test]
    fn a_chart_that_is_a_segment_is_packed_inside_the_square() {
        let square =
            [(0.0, 0.0), (6.0, 0.0), (6.0, 6.0), (0.0, 6.0)].map(|(x, y)| DVec2::new(x, y));
        for turn in [0.0, 45.0, 90.0, 123.0, 180.0, 270.0] {
            for length in [1.0, 3.6, 6.0] {
                let direction = DVec2::from_angle(f64::to_radians(turn));
                let [a, b] = [
                    DVec2::new(8.0, 1.0),
                    DVec2::new(8.0, 1.0) + length * direction,
                ];
                let uvs = [
                    square[0], square[1], square[2], square[0], square[2], square[3], a, b, b,
                ];
                let mesh = TriMesh::new(
                    uvs.iter().map(|p| DVec3::new(p.x, p.y, 0.0)).collect(),
                    vec![[0, 1, 2], [3, 4, 5], [6, 7, 8]],
                );
                let mut layout = UvLayout {
                    corner_uvs: uvs.to_vec(),
                    face_chart: vec![0, 0, 1],
                    chart_count: 2,
                };
                pack(&mesh, &mut layout, PackOptions::default());
                for uv in &layout.corner_uvs {
                    let inside = (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y);
                    assert!(inside, "turned {turn}°, length {length}: {uv}");
                }
            }
        }
    }

    #[test]
    fn kept_charts_stay_and_the_others_avoid_them() {
        let (mesh, mut layout) = two_charts();
        let kept = layout.corner_uvs[..3].to_vec();
        let report = pack_keeping(
            &mesh,
            &mut layout,
            PackOptions::default(),
            &[true, false],
            &mut ObstacleCache::default(),
        );
        assert!(report.is_some());
        assert_eq!(&layout.corner_uvs[..3], kept.as_slice());
    }
}
