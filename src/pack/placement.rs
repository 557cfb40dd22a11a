//! The packing grid and greedy placement: occupied row intervals per column (kept charts are
//! marked on it by [`super::obstacles`]), and each chart dropped to the position and turn with
//! the lowest score it can reach (its top, or its centre of gravity).
//!
//! The search is exact but mostly skips: per column, the lowest free run of each power-of-two
//! length ([`Column::first_gaps`]) bounds from below where a chart's interval of that length
//! can sit. Every position's bound is one pass over the columns' entries, level by level
//! ([`GapTable`], contiguous so that it vectorizes); blocks of [`BLOCK`] positions, lowest
//! bound first, and then single positions are dropped as soon as their bound cannot beat the
//! best position found. Only the rest are tested interval by interval (on the grid's bits,
//! [`super::occupied_bits`]). The choice is the one trying every position makes
//! (`the_bounded_search_takes_the_position_trying_every_one_takes`).

use std::cell::OnceCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

use glam::DVec2;

use super::footprint::{Footprint, ORIENTATIONS, PreparedChart, chart_area, footprint};
use super::occupied_bits::OccupiedBits;

/// A chart's place: its orientation and its lower-left corner in UV.
#[derive(Clone, Copy, Debug)]
pub(super) struct Placement {
    /// Which of the chart's orientations (counter-clockwise turns from its smallest box).
    pub(super) orientation: usize,
    pub(super) offset: DVec2,
}

/// Every chart's place at one scale, and how high they reach.
pub(super) struct Placed {
    pub(super) placements: Vec<Placement>,
    /// The highest row the charts' footprints reach (their margins included), as a fraction
    /// of the grid's rows: how much of the square's height the layout needs.
    pub(super) height: f64,
}

/// Levels of [`Column::first_gaps`]: runs of 1, 2, 4, … 1,024 rows and more.
pub(super) const GAP_LEVELS: usize = 11;

/// The level of [`Column::first_gaps`] a run of `length` rows needs.
fn gap_level(length: i64) -> usize {
    ((63 - length.max(1).leading_zeros()) as usize).min(GAP_LEVELS - 1)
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
    #[cfg(test)]
    pub(super) fn lowest_free(&self) -> i64 {
        self.first_gaps()[0]
    }

    /// Per level `k`, the lowest row where a free run of at least 2^k rows starts (the run
    /// above the column's top is endless): a chart's interval of `n` rows in this column can
    /// start no lower than the entry of level ⌊log₂ n⌋.
    pub(super) fn first_gaps(&self) -> [i64; GAP_LEVELS] {
        let mut first = [i64::MAX; GAP_LEVELS];
        let mut free_from = 0;
        for &(s, e) in &self.intervals {
            let length = s - free_from;
            if length > 0 {
                for (k, entry) in first.iter_mut().enumerate() {
                    if *entry == i64::MAX && length >= 1 << k {
                        *entry = free_from;
                    }
                }
            }
            free_from = free_from.max(e);
        }
        for entry in &mut first {
            if *entry == i64::MAX {
                *entry = free_from;
            }
        }
        first
    }

    #[cfg(test)]
    pub(super) fn insert(&mut self, start: i64, end: i64) {
        let at = self.intervals.partition_point(|&(s, _)| s < start);
        self.intervals.insert(at, (start, end));
        *self = Self::merged(std::mem::take(&mut self.intervals));
    }

    /// The column covering `intervals` (in any order), touching neighbours merged so the
    /// lists stay short: the same column as inserting them one by one.
    pub(super) fn merged(mut intervals: Vec<(i64, i64)>) -> Self {
        intervals.sort_unstable();
        // In place: the first `kept` entries are the merged intervals so far.
        let mut kept = 0;
        for k in 0..intervals.len() {
            let (s, e) = intervals[k];
            if kept > 0 && s <= intervals[kept - 1].1 + SMALLEST_GAP {
                intervals[kept - 1].1 = intervals[kept - 1].1.max(e);
            } else {
                intervals[kept] = (s, e);
                kept += 1;
            }
        }
        intervals.truncate(kept);
        Self { intervals }
    }
}

/// Positions searched together first: their bound is the lowest of their own bounds.
const BLOCK: usize = 8;

/// Every column's [`Column::first_gaps`], level by level (`level(k)[c]` is column `c`'s entry
/// of level `k`), so that a chart's bound at every position is a pass over contiguous entries
/// that the compiler vectorizes.
struct GapTable {
    columns: usize,
    /// `GAP_LEVELS` rows of `columns` entries, clamped to ±[`BOUND_LIMIT`].
    entries: Vec<i32>,
}

impl GapTable {
    fn new(grid: &[Column]) -> Self {
        let mut table = Self {
            columns: grid.len(),
            entries: vec![0; GAP_LEVELS * grid.len()],
        };
        for (i, column) in grid.iter().enumerate() {
            table.set(i, column);
        }
        table
    }

    fn set(&mut self, i: usize, column: &Column) {
        for (k, gap) in column.first_gaps().into_iter().enumerate() {
            self.entries[k * self.columns + i] = clamp_bound(gap);
        }
    }

    fn level(&self, k: usize) -> &[i32] {
        &self.entries[k * self.columns..(k + 1) * self.columns]
    }
}

/// Rows and starts in a bound are clamped to ±2³⁰, so that a difference of two never
/// overflows an `i32` (grids have a few thousand rows at most).
const BOUND_LIMIT: i64 = 1 << 30;

fn clamp_bound(value: i64) -> i32 {
    value.clamp(-BOUND_LIMIT, BOUND_LIMIT) as i32
}

/// A footprint as the search reads it.
struct Shape {
    width: usize,
    /// The columns with cells, each with its lowest interval and its longest: a position
    /// needs free runs for both, so neither can sit lower than the column's first run of
    /// its length allows.
    used: Vec<ColumnNeed>,
    /// Every occupied interval, column by column: (column, start, end).
    spans: Vec<(usize, i64, i64)>,
    lowest_bottom: i64,
    height: i64,
    /// Four times the row of the footprint's centroid.
    centroid: i64,
    /// Which of the chart's orientations this is.
    orientation: usize,
}

/// What one column of a chart needs of the grid column under it.
#[derive(Clone, Copy)]
struct ColumnNeed {
    column: usize,
    lowest_start: i64,
    lowest_level: usize,
    longest_start: i64,
    longest_level: usize,
}

impl Shape {
    /// Into `bounds`, for every position `x` of the chart on the grid of `table`, the lowest
    /// row it can take there by its columns' runs: each column's lowest and longest interval
    /// can start no lower than the grid column's first free run of their lengths allows.
    fn position_bounds(&self, table: &GapTable, bounds: &mut Vec<i32>) {
        let positions = table.columns + 1 - self.width;
        bounds.clear();
        bounds.resize(positions, clamp_bound(-self.lowest_bottom));
        for need in &self.used {
            let lowest = &table.level(need.lowest_level)[need.column..][..positions];
            let longest = &table.level(need.longest_level)[need.column..][..positions];
            let (lowest_start, longest_start) = (
                clamp_bound(need.lowest_start),
                clamp_bound(need.longest_start),
            );
            for ((bound, &low), &long) in bounds.iter_mut().zip(lowest).zip(longest) {
                *bound = (*bound).max(low - lowest_start).max(long - longest_start);
            }
        }
    }

    /// What the score adds to four times the chart's row: four times its height (when its
    /// top is scored) or its centroid's row (when its centre of gravity is).
    fn lift(&self, gravity: bool) -> i64 {
        if gravity {
            self.centroid
        } else {
            4 * self.height
        }
    }

    fn of(print: &Footprint, orientation: usize) -> Self {
        let width = print.width();
        let used: Vec<ColumnNeed> = (0..width)
            .filter(|&i| !print.column(i).is_empty())
            .map(|i| {
                let intervals = print.column(i);
                let (lowest_start, lowest_end) = intervals[0];
                let (longest_start, longest_end) = intervals
                    .iter()
                    .copied()
                    .max_by_key(|&(s, e)| (e - s, std::cmp::Reverse(s)))
                    .unwrap_or(intervals[0]);
                ColumnNeed {
                    column: i,
                    lowest_start,
                    lowest_level: gap_level(lowest_end - lowest_start),
                    longest_start,
                    longest_level: gap_level(longest_end - longest_start),
                }
            })
            .collect();
        let spans: Vec<(usize, i64, i64)> = used
            .iter()
            .flat_map(|n| {
                print
                    .column(n.column)
                    .iter()
                    .map(move |&(s, e)| (n.column, s, e))
            })
            .collect();
        let lowest_bottom = used.iter().map(|n| n.lowest_start).min().unwrap_or(0);
        let height = used.iter().map(|n| print.top[n.column]).max().unwrap_or(0);
        let (cells, rows_sum) = spans.iter().fold((0i64, 0i64), |(n, sum), &(_, s, e)| {
            (n + (e - s), sum + (e - s) * (s + e))
        });
        // 4 × Σ (r + ½) / n over the cells = 2 Σ (e − s)(s + e) / n over the intervals.
        let centroid = (2 * rows_sum) / cells.max(1);
        Self {
            width,
            used,
            spans,
            lowest_bottom,
            height,
            centroid,
            orientation,
        }
    }
}

/// How hard the placement tries at each scale: which orientations of each chart, which
/// scores and how many orders. The work grows with their product and the number of charts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Effort {
    /// Every `orientation_step`-th of a chart's orientations is tried (1, 2 or 4).
    pub(super) orientation_step: usize,
    /// The centre-of-gravity score is tried after the top's.
    pub(super) both_scores: bool,
    /// Orders tried: the charts by decreasing area, then that order with neighbours swapped.
    pub(super) orders: usize,
}

/// What [`Effort::for_charts`] lets charts × orientations × scores × orders reach.
const EFFORT_BUDGET: usize = 4096;

impl Effort {
    /// As much as `count` charts allow within [`EFFORT_BUDGET`]: few charts (where each
    /// chart's shape decides most of the waste) get every orientation (if `turn`), both
    /// scores and eight orders; many get fewer orders first, then one score, then fewer
    /// orientations.
    pub(super) fn for_charts(count: usize, turn: bool) -> Self {
        let mut effort = Self {
            orientation_step: if turn { 1 } else { ORIENTATIONS },
            both_scores: true,
            orders: 8,
        };
        let work = |e: &Self| {
            count * (ORIENTATIONS / e.orientation_step) * (1 + e.both_scores as usize) * e.orders
        };
        while work(&effort) > EFFORT_BUDGET && effort.orders > 1 {
            effort.orders /= 2;
        }
        if work(&effort) > EFFORT_BUDGET {
            effort.both_scores = false;
        }
        while work(&effort) > EFFORT_BUDGET && effort.orientation_step < ORIENTATIONS / 4 {
            effort.orientation_step *= 2;
        }
        effort
    }
}

/// The lowest row from which a position at `x` in orientation `o`, its score `4 y + lift`
/// at row `y`, does not beat `best` (score, orientation, x, y): ties go to the first
/// orientation, then the leftmost.
fn losing_row(best: Option<(i64, usize, usize, i64)>, lift: i64, o: usize, x: usize) -> i64 {
    let Some((score, best_o, best_x, _)) = best else {
        return i64::MAX;
    };
    // Loses when 4 y + lift ≥ score if it comes after the best in the tie order, when
    // 4 y + lift > score otherwise.
    let needed = if (o, x) >= (best_o, best_x) {
        score - lift
    } else {
        score - lift + 1
    };
    (needed + 3).div_euclid(4)
}

/// Places every chart at `scale`; `None` if they do not fit in the unit square.
///
/// Greedy placement on a grid, in each of `effort`'s orders and scores until one fits: each
/// chart in turn goes to the position and orientation with the lowest score (its top, or its
/// centre of gravity: the second drops concave charts into each other's hollows), then
/// leftmost, where its per-column footprint meets no occupied cell. For each column offset
/// the lowest free height is found by jumping past the blocking intervals, so charts also
/// drop into gaps left under earlier charts.
pub(super) fn place_all(
    charts: &[PreparedChart],
    scale: f64,
    margin: f64,
    obstacles: &[Column],
    effort: Effort,
) -> Option<Placed> {
    let areas: Vec<f64> = charts.iter().map(chart_area).collect();
    let mut by_area: Vec<usize> = (0..charts.len()).collect();
    by_area.sort_by(|&a, &b| areas[b].total_cmp(&areas[a]).then(a.cmp(&b)));
    // Each chart's footprints at this scale, measured when first needed and shared by every
    // order and score.
    let columns = obstacles.len();
    let (cell, pad) = (1.0 / columns as f64, 0.5 * margin);
    let cached: Vec<OnceCell<Vec<Shape>>> = charts.iter().map(|_| OnceCell::new()).collect();
    let shapes_of = |c: usize| -> &[Shape] {
        cached[c].get_or_init(|| {
            // Each orientation: a chart's concave side may face where another's bulge fits.
            (0..charts[c].orientations.len())
                .step_by(effort.orientation_step)
                .filter_map(|turn| {
                    footprint(&charts[c], scale, turn, cell, pad, columns)
                        .map(|print| Shape::of(&print, turn))
                })
                .collect()
        })
    };
    let scores: &[bool] = if effort.both_scores {
        &[false, true]
    } else {
        &[false]
    };
    for variant in 0..effort.orders {
        let order = swapped_neighbours(&by_area, variant);
        for &gravity in scores {
            let placed = place_in_order(&order, gravity, &shapes_of, obstacles);
            if placed.is_some() {
                return placed;
            }
        }
    }
    None
}

/// `order` with a third of its neighbours swapped at random, from a seed of `variant` (0
/// leaves it as it is): near the largest-first order, where big charts still go first.
fn swapped_neighbours(order: &[usize], variant: usize) -> Vec<usize> {
    let mut swapped = order.to_vec();
    if variant == 0 || order.len() < 2 {
        return swapped;
    }
    let mut state = 0x9E37_79B9_7F4A_7C15u64.wrapping_mul(variant as u64);
    for _ in 0..order.len().div_ceil(3) {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let i = (state >> 33) as usize % (order.len() - 1);
        swapped.swap(i, i + 1);
    }
    swapped
}

/// [`place_all`] in one order and by one score; `shapes_of` gives a chart's footprints.
fn place_in_order<'a>(
    order: &[usize],
    gravity: bool,
    shapes_of: &impl Fn(usize) -> &'a [Shape],
    obstacles: &[Column],
) -> Option<Placed> {
    let columns = obstacles.len();
    let cell = 1.0 / columns as f64;
    let rows = columns as i64;
    let mut grid = obstacles.to_vec();
    let mut bits = OccupiedBits::new(&grid, rows as usize);
    let mut gaps = GapTable::new(&grid);
    // Scratch reused chart after chart: positions' bounds per orientation, the blocks to
    // search (score, orientation, first position), and per orientation the interval that
    // blocked last.
    let mut bounds: Vec<Vec<i32>> = Vec::new();
    let mut blocks: Vec<Reverse<(i64, usize, usize)>> = Vec::new();
    let mut last_blocked: Vec<usize> = Vec::new();
    let mut placements = vec![
        Placement {
            orientation: 0,
            offset: DVec2::ZERO
        };
        order.len()
    ];
    let mut top = 0;
    for &c in order {
        let shapes = shapes_of(c);
        // (score, orientation, x, y): the score is in quarter rows, ties to the first
        // orientation, then the leftmost.
        let mut best: Option<(i64, usize, usize, i64)> = None;
        // Every position's bound, and blocks of positions under the lowest of theirs,
        // searched lowest bound first: a good position found early makes most of the others
        // lose at their bound. The choice does not depend on the order: a position wins only
        // by beating the best.
        bounds.resize_with(bounds.len().max(shapes.len()), Vec::new);
        blocks.clear();
        for (o, shape) in shapes.iter().enumerate() {
            let fits_below = rows - shape.height + 1;
            shape.position_bounds(&gaps, &mut bounds[o]);
            for (b, block_bounds) in bounds[o].chunks(BLOCK).enumerate() {
                let bound = block_bounds.iter().copied().min().unwrap_or(i32::MAX) as i64;
                if bound < fits_below {
                    blocks.push(Reverse((4 * bound + shape.lift(gravity), o, b * BLOCK)));
                }
            }
        }
        // Lowest first, taken from a heap: the search stops after about a third of them (53
        // of 145 in `cargo bench --bench pack`), so sorting them all would be wasted.
        let mut lowest_first = BinaryHeap::from(std::mem::take(&mut blocks));
        last_blocked.clear();
        last_blocked.resize(shapes.len(), 0);
        while let Some(Reverse((block_score, o, block))) = lowest_first.pop() {
            if best.is_some_and(|b| (block_score, o, block) >= (b.0, b.1, b.2)) {
                // So are all the blocks after it.
                break;
            }
            let shape = &shapes[o];
            let lift = shape.lift(gravity);
            let fits_below = rows - shape.height + 1;
            let block_end = (block + BLOCK).min(bounds[o].len());
            for x in block..block_end {
                let mut y = bounds[o][x] as i64;
                // The position loses with its chart at this row or above.
                let losing = losing_row(best, lift, o, x).min(fits_below);
                if y >= losing {
                    continue;
                }
                // Scan the intervals cyclically; a blocked one lifts the chart past its
                // blocking interval, and the scan ends once every interval in a row is
                // clear. It starts at the interval that blocked last in this orientation:
                // what blocks a position mostly blocks its neighbours too. (Each lift stops
                // at the lowest height that interval allows, so the height found is the
                // lowest clear one whatever the order.)
                let mut clear = 0;
                let mut k = last_blocked[o];
                while clear < shape.spans.len() && y < losing {
                    let (i, start, end) = shape.spans[k];
                    match bits.blocking(x + i, &grid[x + i], y + start, y + end) {
                        // Lifted past the block; this interval is checked again at the new
                        // height.
                        Some(blocked_to) => {
                            y = blocked_to - start;
                            clear = 0;
                            last_blocked[o] = k;
                        }
                        None => {
                            clear += 1;
                            k = if k + 1 == shape.spans.len() { 0 } else { k + 1 };
                        }
                    }
                }
                if y < losing {
                    best = Some((4 * y + lift, o, x, y));
                }
            }
        }
        blocks = lowest_first.into_vec();
        let (_, o, x, y) = best?;
        let shape = &shapes[o];
        for column_spans in shape.spans.chunk_by(|a, b| a.0 == b.0) {
            let i = x + column_spans[0].0;
            let mut intervals = std::mem::take(&mut grid[i].intervals);
            intervals.extend(column_spans.iter().map(|&(_, s, e)| (y + s, y + e)));
            grid[i] = Column::merged(intervals);
            bits.set(i, &grid[i]);
            gaps.set(i, &grid[i]);
        }
        placements[c] = Placement {
            orientation: shape.orientation,
            offset: DVec2::new(x as f64 * cell, y as f64 * cell),
        };
        top = top.max(y + shape.height);
    }
    Some(Placed {
        placements,
        height: top as f64 / rows as f64,
    })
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
        PreparedChart::new(vec![[a, b, c], [a, c, d]])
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
        let placed = place_all(
            &charts,
            0.99,
            0.0,
            &vec![Column::default(); 200],
            Effort::for_charts(4, true),
        )
        .expect("four half squares fit");
        // Two rows of squares 0.495 high, each with its cells' rounding.
        assert!(
            (placed.height - 0.99).abs() <= 2.0 / 200.0,
            "height {}",
            placed.height
        );
        let placements = placed.placements;
        for (i, a) in placements.iter().enumerate() {
            for b in &placements[i + 1..] {
                let apart = (a.offset - b.offset).abs();
                assert!(apart.x >= 0.49 || apart.y >= 0.49, "{a:?} {b:?}");
            }
        }
        // Too large: they no longer fit.
        assert!(
            place_all(
                &charts,
                1.2,
                0.0,
                &vec![Column::default(); 200],
                Effort::for_charts(4, true)
            )
            .is_none()
        );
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
        let placements = place_all(
            &[square(0.4)],
            1.0,
            0.0,
            &grid,
            Effort::for_charts(1, false),
        )
        .unwrap()
        .placements;
        assert!(placements[0].offset.y >= 0.5 - 1e-9, "{:?}", placements[0]);
    }

    #[test]
    fn first_gaps_are_the_lowest_runs_of_each_length() {
        let column = Column {
            intervals: vec![(0, 4), (7, 10), (30, 40)],
        };
        let gaps = column.first_gaps();
        // Free runs: 4..7 (3 rows), 10..30 (20 rows), 40.. (endless).
        assert_eq!(gaps[0], 4, "one row");
        assert_eq!(gaps[1], 4, "two rows");
        assert_eq!(gaps[2], 10, "four rows");
        assert_eq!(gaps[4], 10, "sixteen rows");
        assert_eq!(gaps[5], 40, "thirty-two rows");
        assert_eq!(gaps[GAP_LEVELS - 1], 40);
        assert_eq!(Column::default().first_gaps(), [0; GAP_LEVELS]);
        assert_eq!(
            (gap_level(1), gap_level(3), gap_level(4), gap_level(1 << 20)),
            (0, 1, 2, 10)
        );
    }

    /// A C of `n` × `n` quads with a wavy rim, turned by `angle`, as a prepared chart.
    fn c_chart(n: usize, size: f64, angle: f64) -> PreparedChart {
        let turn = DVec2::from_angle(angle);
        let point = |i: usize, j: usize| {
            let (s, t) = (i as f64 / n as f64, j as f64 / n as f64);
            let a = 0.3 + 4.5 * s;
            let r = size * (0.5 + 0.3 * t + 0.03 * (17.0 * s).sin());
            turn.rotate(DVec2::new(r * a.cos(), r * a.sin()))
        };
        let triangles = super::super::footprint::grid_triangles(n, point);
        let lo = triangles
            .iter()
            .flatten()
            .fold(DVec2::INFINITY, |m, p| m.min(*p));
        let triangles = triangles.iter().map(|t| t.map(|p| p - lo)).collect();
        PreparedChart::new(triangles)
    }

    #[test]
    fn orientations_stay_in_their_boxes_and_quarter_turns_are_exact() {
        let chart = c_chart(8, 1.0, 0.4);
        assert_eq!(chart.orientations.len(), ORIENTATIONS);
        for orientation in &chart.orientations {
            let (lo, hi) = chart
                .triangles
                .iter()
                .flatten()
                .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(orientation.apply(*p)), hi.max(orientation.apply(*p)))
                });
            assert!(lo.abs().max_element() < 1e-12, "{lo}");
            assert!((hi - orientation.size).abs().max_element() < 1e-12);
        }
        // A quarter turn swaps the box's sides exactly.
        let quarter = chart.orientations[ORIENTATIONS / 4].size;
        assert_eq!((quarter.x, quarter.y), (chart.size().y, chart.size().x));
    }

    #[test]
    fn the_bounded_search_takes_the_position_trying_every_one_takes() {
        // Obstacles: random triangles over the square, so the grid has runs, gaps and holes.
        let mut state = 5;
        let mut noise = || crate::fixtures::noise(&mut state) + 0.5;
        let obstacles: Vec<[DVec2; 3]> = (0..40)
            .map(|_| {
                let corner = DVec2::new(noise(), noise() * 0.8);
                let size = 0.05 + 0.12 * noise();
                [
                    corner,
                    corner + DVec2::new(size, 0.3 * size * noise()),
                    corner + DVec2::new(0.4 * size * noise(), size),
                ]
            })
            .collect();
        let columns = 96;
        let mut grid = super::super::obstacles::obstacle_grid(&obstacles, columns, 0.0);
        let cell = 1.0 / columns as f64;
        // Charts placed one after another, each search checked against trying every position
        // on the grid the earlier ones left.
        let charts: Vec<PreparedChart> = (0..40)
            .map(|k| match k % 3 {
                0 => c_chart(6, 0.05 + 0.002 * k as f64, k as f64),
                1 => c_chart(4, 0.1, 0.5 * k as f64),
                _ => square(0.02 + 0.002 * k as f64),
            })
            .collect();
        let shapes: Vec<Vec<Shape>> = charts
            .iter()
            .map(|chart| {
                (0..ORIENTATIONS)
                    .filter_map(|o| {
                        footprint(chart, 1.0, o, cell, 0.0, columns).map(|p| Shape::of(&p, o))
                    })
                    .collect()
            })
            .collect();
        let order: Vec<usize> = (0..charts.len()).collect();
        for gravity in [false, true] {
            let obstacles = grid.clone();
            let placed = place_in_order(&order, gravity, &|c| shapes[c].as_slice(), &obstacles);
            for (c, chart_shapes) in shapes.iter().enumerate() {
                // Every orientation, every column offset, the lowest row where nothing blocks.
                let mut brute: Option<(i64, usize, usize, i64)> = None;
                for (o, shape) in chart_shapes.iter().enumerate() {
                    for x in 0..=columns - shape.width {
                        let free = (0..=columns as i64 - shape.height).find(|&y| {
                            y + shape.lowest_bottom >= 0
                                && shape
                                    .spans
                                    .iter()
                                    .all(|&(i, s, e)| grid[x + i].blocking(y + s, y + e).is_none())
                        });
                        if let Some(y) = free {
                            let candidate = (4 * y + shape.lift(gravity), o, x, y);
                            if brute.is_none_or(|b| candidate < b) {
                                brute = Some(candidate);
                            }
                        }
                    }
                }
                let Some((_, o, x, y)) = brute else {
                    assert!(placed.is_none(), "chart {c} fits nowhere");
                    break;
                };
                let placed = &placed.as_ref().expect("every chart fits").placements;
                assert_eq!(
                    (placed[c].orientation, placed[c].offset),
                    (
                        chart_shapes[o].orientation,
                        DVec2::new(x as f64 * cell, y as f64 * cell)
                    ),
                    "chart {c}, gravity {gravity}"
                );
                for &(i, s, e) in &chart_shapes[o].spans {
                    grid[x + i].insert(y + s, y + e);
                }
            }
            grid = obstacles;
        }
    }

    #[test]
    fn effort_spends_its_budget_on_few_charts_and_saves_it_on_many() {
        let few = Effort::for_charts(4, true);
        assert_eq!(
            (few.orientation_step, few.both_scores, few.orders),
            (1, true, 8)
        );
        let many = Effort::for_charts(1000, true);
        assert_eq!(
            (many.orientation_step, many.both_scores, many.orders),
            (ORIENTATIONS / 4, false, 1)
        );
        let unturned = Effort::for_charts(100, false);
        assert_eq!(unturned.orientation_step, ORIENTATIONS, "one orientation");
        assert!(unturned.orders > 1, "the budget goes to orders instead");
        for count in [1, 10, 100, 1000, 100_000] {
            let e = Effort::for_charts(count, true);
            let work =
                (ORIENTATIONS / e.orientation_step) * (1 + e.both_scores as usize) * e.orders;
            assert!(count * work <= EFFORT_BUDGET || work == 4, "{count}: {e:?}");
        }
    }

    #[test]
    fn swapped_orders_are_permutations_and_the_first_is_the_given_one() {
        let order: Vec<usize> = (0..10).collect();
        assert_eq!(swapped_neighbours(&order, 0), order);
        for variant in 1..8 {
            let mut swapped = swapped_neighbours(&order, variant);
            assert_ne!(swapped, order, "variant {variant}");
            assert_eq!(
                swapped,
                swapped_neighbours(&order, variant),
                "deterministic"
            );
            swapped.sort();
            assert_eq!(swapped, order);
        }
    }
}
