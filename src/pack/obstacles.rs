//! Kept charts as obstacles on the placement grid, each chart's cells kept between packs.
//!
//! A chart that stays where it is (pinned, moved or held by the user) covers the same cells of
//! a grid from one pack to the next. The editor's live unwrap holds every island an edit did
//! not touch, so without a cache each edit would clip all of the mesh's triangles against the
//! grid's columns again (30–40 ms of 86k triangles) to place one or two new pieces. So each
//! kept chart's cells (its triangles clipped to every column it spans, dilated by half the
//! margin, merged per column) are kept under the chart's first face and the grid's width, and
//! taken again only while the chart's triangles are the same, corner for corner.
//!
//! The grid is the same whether a chart's cells come from the cache or not: merging per chart
//! first and then per column gives the intervals one merge of every triangle gives, since
//! closing gaps under [`super::placement`]'s smallest gap is the same on a union as on the
//! union of its closed parts.

use std::collections::BTreeMap;

use glam::DVec2;

use super::footprint::clip_to_strip;
use super::placement::Column;

/// One kept chart: its faces, the first of which names it between packs.
pub(super) struct KeptChart {
    pub(super) faces: Vec<u32>,
}

/// The cells each kept chart covered at the last packs, by its first face and grid width.
/// Entries not asked for by a pack are dropped at its end, so the cache holds at most the
/// kept charts of the last pack (at two grid widths).
#[derive(Clone, Default)]
pub struct ObstacleCache {
    rasters: BTreeMap<(u32, usize), Raster>,
    /// Rasters found again, and found anew, since the cache was made (for tests and benches).
    pub reused: usize,
    pub rasterized: usize,
}

#[derive(Clone)]
struct Raster {
    pad: u64,
    triangles: Vec<[DVec2; 3]>,
    /// The first column the chart covers, then one column each.
    first_column: usize,
    columns: Vec<Column>,
    used: bool,
}

impl ObstacleCache {
    /// The grid of `columns` columns with the cells `kept` covers (dilated by `pad`) marked,
    /// where face `f` lies at `triangle(f)`.
    pub(super) fn grid(
        &mut self,
        kept: &[KeptChart],
        triangle: impl Fn(u32) -> [DVec2; 3],
        columns: usize,
        pad: f64,
    ) -> Vec<Column> {
        let mut covered: Vec<Vec<(i64, i64)>> = vec![Vec::new(); columns];
        for chart in kept {
            let key = (chart.faces[0], columns);
            // Compared in place, copied only when rasterized.
            let triangles = || chart.faces.iter().map(|&f| triangle(f));
            let fresh = self.rasters.get(&key).is_some_and(|r| {
                r.pad == pad.to_bits() && r.triangles.iter().copied().eq(triangles())
            });
            if fresh {
                self.reused += 1;
            } else {
                self.rasterized += 1;
                let triangles: Vec<[DVec2; 3]> = triangles().collect();
                let (first_column, cells) = raster(&triangles, columns, pad);
                self.rasters.insert(
                    key,
                    Raster {
                        pad: pad.to_bits(),
                        triangles,
                        first_column,
                        columns: cells,
                        used: false,
                    },
                );
            }
            let raster = self.rasters.get_mut(&key).expect("inserted above");
            raster.used = true;
            for (k, column) in raster.columns.iter().enumerate() {
                covered[raster.first_column + k].extend_from_slice(&column.intervals);
            }
        }
        covered.into_iter().map(Column::merged).collect()
    }

    /// Ends a pack: rasters it did not ask for are dropped.
    pub(super) fn finish(&mut self) {
        self.rasters.retain(|_, r| std::mem::take(&mut r.used));
    }
}

/// The grid of `columns` columns with the cells `obstacles` cover (dilated by `pad`) marked.
#[cfg(test)]
pub(super) fn obstacle_grid(obstacles: &[[DVec2; 3]], columns: usize, pad: f64) -> Vec<Column> {
    let kept = KeptChart {
        faces: (0..obstacles.len() as u32).collect(),
    };
    ObstacleCache::default().grid(&[kept], |f| obstacles[f as usize], columns, pad)
}

/// The cells `triangles` cover on a grid of `columns` columns, dilated by `pad`, merged per
/// column: the first column covered and the columns from there on.
fn raster(triangles: &[[DVec2; 3]], columns: usize, pad: f64) -> (usize, Vec<Column>) {
    // Every triangle's interval per column first, then each column sorted and merged once:
    // inserting them one by one costs a pass over the column each, for the same intervals.
    let cell = 1.0 / columns as f64;
    let rows = columns as i64;
    let column_of = |x: f64| (x / cell).floor().clamp(0.0, (columns - 1) as f64) as usize;
    let spans: Vec<(&[DVec2; 3], usize, usize)> = triangles
        .iter()
        .filter_map(|t| {
            let lo_x = t[0].x.min(t[1].x).min(t[2].x) - pad;
            let hi_x = t[0].x.max(t[1].x).max(t[2].x) + pad;
            // Off the square (or not a number): no cell of the grid.
            (hi_x >= 0.0 && lo_x <= 1.0).then(|| (t, column_of(lo_x), column_of(hi_x)))
        })
        .collect();
    let Some(first) = spans.iter().map(|s| s.1).min() else {
        return (0, Vec::new());
    };
    let last = spans.iter().map(|s| s.2).max().unwrap_or(first);
    let mut covered: Vec<Vec<(i64, i64)>> = vec![Vec::new(); last - first + 1];
    for &(t, from, to) in &spans {
        for column in from..=to {
            let (x0, x1) = (column as f64 * cell - pad, (column + 1) as f64 * cell + pad);
            if let Some((y0, y1)) = clip_to_strip(t, x0, x1) {
                let start = (((y0 - pad) / cell).floor() as i64).clamp(0, rows);
                let end = (((y1 + pad) / cell).ceil() as i64).clamp(0, rows);
                if start < end {
                    covered[column - first].push((start, end));
                }
            }
        }
    }
    (first, covered.into_iter().map(Column::merged).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Scattered small triangles, 20 a chart, and the charts (faces in order).
    fn scattered(charts: usize, seed: u64) -> (Vec<[DVec2; 3]>, Vec<KeptChart>) {
        let mut state = seed;
        let mut noise = || crate::fixtures::noise(&mut state) + 0.5;
        let mut triangles = Vec::new();
        for _ in 0..charts {
            let corner = DVec2::new(noise(), noise()) * 0.9;
            for _ in 0..20 {
                let a = corner + DVec2::new(noise(), noise()) * 0.1;
                triangles.push([
                    a,
                    a + DVec2::new(noise(), 0.0) * 0.05,
                    a + DVec2::new(0.0, noise()) * 0.05,
                ]);
            }
        }
        let kept = (0..charts as u32)
            .map(|c| KeptChart {
                faces: (20 * c..20 * c + 20).collect(),
            })
            .collect();
        (triangles, kept)
    }

    fn intervals(grid: &[Column]) -> Vec<Vec<(i64, i64)>> {
        grid.iter().map(|c| c.intervals.clone()).collect()
    }

    #[test]
    fn the_grid_chart_by_chart_is_the_grid_of_every_triangle_at_once() {
        let (all, kept) = scattered(40, 3);
        for (columns, pad) in [(64, 0.0), (256, 0.004), (1024, 0.002)] {
            let whole = obstacle_grid(&all, columns, pad);
            let by_chart = ObstacleCache::default().grid(&kept, |f| all[f as usize], columns, pad);
            assert!(whole.iter().any(|c| c.intervals.len() > 1), "gaps to merge");
            assert_eq!(intervals(&by_chart), intervals(&whole), "{columns} columns");
        }
    }

    #[test]
    fn kept_rasters_are_reused_only_while_the_chart_is_the_same() {
        let (mut all, mut kept) = scattered(30, 5);
        let mut cache = ObstacleCache::default();
        let first = cache.grid(&kept, |f| all[f as usize], 256, 0.002);
        cache.finish();
        assert_eq!((cache.reused, cache.rasterized), (0, 30));
        // One chart moves, one goes; the others come from the cache.
        for &f in &kept[4].faces {
            for p in &mut all[f as usize] {
                *p += DVec2::new(0.05, 0.0);
            }
        }
        kept.remove(9);
        let second = cache.grid(&kept, |f| all[f as usize], 256, 0.002);
        cache.finish();
        assert_eq!((cache.reused, cache.rasterized), (28, 31));
        let fresh = ObstacleCache::default().grid(&kept, |f| all[f as usize], 256, 0.002);
        assert_eq!(intervals(&second), intervals(&fresh));
        assert_ne!(intervals(&first), intervals(&second));
        // Another margin rasterizes again; the dropped chart's cells went at `finish`.
        cache.grid(&kept, |f| all[f as usize], 256, 0.003);
        assert_eq!(cache.rasterized, 31 + 29);
        assert_eq!(cache.rasters.len(), 29);
    }

    #[test]
    fn obstacles_mark_the_cells_they_cover() {
        let triangle = [
            DVec2::new(0.0, 0.0),
            DVec2::new(0.5, 0.0),
            DVec2::new(0.0, 0.5),
        ];
        let grid = obstacle_grid(&[triangle], 8, 0.0);
        assert_eq!(grid[0].intervals, vec![(0, 4)]);
        assert!(grid[7].intervals.is_empty());
        // Off the square, or not a number: nothing marked, no panic.
        let away = triangle.map(|p| p + DVec2::new(3.0, 0.0));
        let nan = triangle.map(|_| DVec2::NAN);
        let grid = obstacle_grid(&[away, nan], 8, 0.0);
        assert!(grid.iter().all(|c| c.intervals.is_empty()));
    }
}
