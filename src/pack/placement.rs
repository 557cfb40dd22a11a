//! The packing grid and bottom-left placement: occupied row intervals per column (kept charts
//! are marked on it by [`super::obstacles`]), and each chart dropped to the lowest top it can
//! reach.

use glam::DVec2;

use super::footprint::{Footprint, PreparedChart, chart_area, footprint};

/// A chart's place: its orientation and its lower-left corner in UV.
#[derive(Clone, Copy, Debug)]
pub(super) struct Placement {
    /// Quarter turns (counter-clockwise) from the chart's smallest box.
    pub(super) quarter_turns: u8,
    pub(super) offset: DVec2,
}

/// Gaps in a column shorter than this many cells are counted as occupied: few charts fit them,
/// and every gap kept costs each later placement a search step.
const SMALLEST_GAP: i64 = 3;

/// Occupied cells of one grid column: disjoint half-open row intervals, sorted.
#[derive(Clone, Default)]
pub(super) struct Column {
    pub(super) intervals: Vec<(i64, i64)>,
}

impl Column {
    /// The end of an occupied interval that overlaps `[start, end)`, if any (the highest one,
    /// so that a placement can jump past it).
    pub(super) fn blocking(&self, start: i64, end: i64) -> Option<i64> {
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
    pub(super) fn lowest_free(&self) -> i64 {
        match self.intervals.first() {
            Some(&(s, e)) if s <= 0 => e,
            _ => 0,
        }
    }

    pub(super) fn insert(&mut self, start: i64, end: i64) {
        let at = self.intervals.partition_point(|&(s, _)| s < start);
        self.intervals.insert(at, (start, end));
        *self = Self::merged(std::mem::take(&mut self.intervals));
    }

    /// The column covering `intervals` (in any order), touching neighbours merged so the
    /// lists stay short: the same column as inserting them one by one.
    pub(super) fn merged(mut intervals: Vec<(i64, i64)>) -> Self {
        intervals.sort_unstable();
        let mut merged: Vec<(i64, i64)> = Vec::with_capacity(intervals.len());
        for (s, e) in intervals {
            match merged.last_mut() {
                Some(last) if s <= last.1 + SMALLEST_GAP => last.1 = last.1.max(e),
                _ => merged.push((s, e)),
            }
        }
        Self { intervals: merged }
    }
}

/// Places every chart at `scale`; `None` if they do not fit in the unit square.
///
/// Bottom-left placement on a grid: each chart (largest first) goes to the position with the
/// lowest top, then leftmost, where its per-column footprint meets no occupied cell. For each
/// column offset the lowest free height is found by jumping past the blocking intervals, so
/// charts also drop into gaps left under earlier charts.
pub(super) fn place_all(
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
            quarter_turns: 0,
            offset: DVec2::ZERO
        };
        charts.len()
    ];
    for &c in &order {
        // Each quarter turn: a chart's concave side may face where another's bulge fits.
        let turns: &[u8] = if allow_rotation { &[0, 1, 2, 3] } else { &[0] };
        let orientations: Vec<(u8, Footprint)> = turns
            .iter()
            .filter_map(|&turns| {
                footprint(&charts[c], scale, turns, cell, pad, columns).map(|p| (turns, p))
            })
            .collect();
        let lowest_free: Vec<i64> = grid.iter().map(Column::lowest_free).collect();
        // (top, x, y, orientation)
        let mut best: Option<(i64, usize, i64, usize)> = None;
        for (o, (_, print)) in orientations.iter().enumerate() {
            let width = print.width();
            let used: Vec<usize> = (0..width)
                .filter(|&i| print.bottom[i] != i64::MAX)
                .collect();
            // Every occupied interval, column by column: (column, start, end).
            let spans: Vec<(usize, i64, i64)> = used
                .iter()
                .flat_map(|&i| print.column(i).iter().map(move |&(s, e)| (i, s, e)))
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
                // Scan the intervals cyclically; a blocked one lifts the chart past its
                // blocking interval, and the scan ends once every interval in a row is clear.
                let mut clear = 0;
                let mut k = 0;
                while clear < spans.len() {
                    if y + height >= limit {
                        break;
                    }
                    let (i, start, end) = spans[k];
                    match grid[x + i].blocking(y + start, y + end) {
                        // Lifted past the block; this interval is checked again at the new
                        // height.
                        Some(blocked_to) => {
                            y = blocked_to - start;
                            clear = 0;
                        }
                        None => {
                            clear += 1;
                            k = if k + 1 == spans.len() { 0 } else { k + 1 };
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
        let (quarter_turns, print) = &orientations[o];
        for i in 0..print.width() {
            for &(start, end) in print.column(i) {
                grid[x + i].insert(y + start, y + end);
            }
        }
        placements[c] = Placement {
            quarter_turns: *quarter_turns,
            offset: DVec2::new(x as f64 * cell, y as f64 * cell),
        };
    }
    Some(placements)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(side: f64) -> PreparedChart {
        let (a, b, c, d) = (
            DVec2::ZERO,
            DVec2::new(side, 0.0),
            DVec2::new(side, side),
            DVec2::new(0.0, side),
        );
        PreparedChart::new(vec![[a, b, c], [a, c, d]], DVec2::splat(side))
    }

    #[test]
    fn column_intervals_merge_block_and_report_the_lowest_free_row() {
        let mut column = Column::default();
        column.insert(0, 4);
        column.insert(10, 12);
        assert_eq!(column.lowest_free(), 4);
        assert_eq!(column.blocking(4, 10), None);
        assert_eq!(column.blocking(3, 11), Some(12));
        // A gap under SMALLEST_GAP rows closes.
        column.insert(13, 20);
        assert_eq!(column.intervals, vec![(0, 4), (10, 20)]);
    }

    #[test]
    fn a_column_merged_at_once_is_the_column_inserted_one_by_one() {
        let mut state = 11;
        let intervals: Vec<(i64, i64)> = (0..300)
            .map(|_| {
                let start = ((crate::fixtures::noise(&mut state) + 0.5) * 2000.0) as i64;
                let length = ((crate::fixtures::noise(&mut state) + 0.5) * 12.0) as i64 + 1;
                (start, start + length)
            })
            .collect();
        let mut one_by_one = Column::default();
        for &(s, e) in &intervals {
            one_by_one.insert(s, e);
        }
        assert!(one_by_one.intervals.len() > 20);
        assert_eq!(Column::merged(intervals).intervals, one_by_one.intervals);
    }

    #[test]
    fn four_squares_fill_the_square_without_overlap() {
        let charts = vec![square(0.5), square(0.5), square(0.5), square(0.5)];
        let placements = place_all(&charts, 0.99, 0.0, &vec![Column::default(); 200], true)
            .expect("four half squares fit");
        for (i, a) in placements.iter().enumerate() {
            for b in &placements[i + 1..] {
                let apart = (a.offset - b.offset).abs();
                assert!(apart.x >= 0.49 || apart.y >= 0.49, "{a:?} {b:?}");
            }
        }
        // Too large: they no longer fit.
        assert!(place_all(&charts, 1.2, 0.0, &vec![Column::default(); 200], true).is_none());
    }

    #[test]
    fn placement_keeps_clear_of_obstacles() {
        let obstacle = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 0.5),
        ];
        let grid = super::super::obstacles::obstacle_grid(
            &[obstacle, [obstacle[0], obstacle[2], DVec2::new(0.0, 0.5)]],
            100,
            0.0,
        );
        let placements = place_all(&[square(0.4)], 1.0, 0.0, &grid, false).unwrap();
        assert!(placements[0].offset.y >= 0.5 - 1e-9, "{:?}", placements[0]);
    }
}
