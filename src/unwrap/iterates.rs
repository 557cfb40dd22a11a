//! The iterates of the last run of an iterative method, kept within a memory budget, so that
//! they can be looked at again after the run (a later scrub bar steps through them).
//!
//! Each entry is one chart's UVs after one iteration (per vertex of the chart's own mesh),
//! with its energy. Iterates are kept at a stride: every one at first; when the budget would
//! be exceeded, the stride doubles and the iterates off it are dropped. The newest always
//! stays, so a long run keeps evenly spaced iterates and its end rather than only its first
//! ones.

use std::sync::Arc;

use glam::DVec2;

/// The memory the iterates of one run may take: 256 MiB, about 1,400 iterates of a
/// 22,000-face chart, or 32 of a 1,000,000-face one.
pub const ITERATE_BUDGET_BYTES: usize = 256 << 20;

#[derive(Clone, Debug)]
pub struct KeptIterate {
    pub chart: usize,
    /// 1 for the first iteration.
    pub iteration: usize,
    pub energy: f64,
    pub uvs: Arc<Vec<DVec2>>,
}

/// What an iterate's per-vertex UVs are laid on: the chart's faces (input face ids) and its
/// own triangles (chart vertex ids), kept once per chart.
#[derive(Clone, Debug, PartialEq)]
pub struct ChartShape {
    pub faces: Vec<u32>,
    pub triangles: Vec<[u32; 3]>,
}

impl ChartShape {
    /// The corner UVs of the chart's faces under `uvs` (per chart vertex).
    pub fn corner_uvs(&self, uvs: &[DVec2]) -> Vec<[DVec2; 3]> {
        self.triangles
            .iter()
            .map(|t| t.map(|v| uvs.get(v as usize).copied().unwrap_or(DVec2::ZERO)))
            .collect()
    }
}

#[derive(Clone, Debug, Default)]
pub struct IterateHistory {
    pub entries: Vec<KeptIterate>,
    /// The shape of each chart that has iterates, by chart index (in increasing order).
    pub charts: Vec<(usize, Arc<ChartShape>)>,
    /// Each entry's position among all the iterates seen (0 for the first).
    positions: Vec<usize>,
    bytes: usize,
    /// Iterates seen, kept or not.
    pub seen: usize,
    /// Only iterates at positions that are multiples of this are kept (and the newest).
    stride: usize,
}

impl IterateHistory {
    pub fn push(&mut self, iterate: KeptIterate) {
        self.push_within(iterate, ITERATE_BUDGET_BYTES);
    }

    /// Keeps the shape of `chart` (its first iterate brings it; later ones find it kept).
    pub fn remember_chart(&mut self, chart: usize, shape: impl FnOnce() -> ChartShape) {
        if let Err(at) = self.charts.binary_search_by_key(&chart, |(c, _)| *c) {
            self.charts.insert(at, (chart, Arc::new(shape())));
        }
    }

    /// The shape of `chart`, if it has iterates.
    pub fn shape_of(&self, chart: usize) -> Option<&ChartShape> {
        let at = self.charts.binary_search_by_key(&chart, |(c, _)| *c).ok()?;
        Some(&self.charts[at].1)
    }

    fn push_within(&mut self, iterate: KeptIterate, budget: usize) {
        let stride = self.stride.max(1);
        // The newest entry is kept even off the stride, until a newer one comes.
        if self
            .positions
            .last()
            .is_some_and(|&p| !p.is_multiple_of(stride))
        {
            self.positions.pop();
            if let Some(dropped) = self.entries.pop() {
                self.bytes -= size_of_entry(&dropped);
            }
        }
        self.positions.push(self.seen);
        self.seen += 1;
        self.bytes += size_of_entry(&iterate);
        self.entries.push(iterate);
        self.stride = stride;
        while self.bytes > budget && self.entries.len() > 2 {
            self.stride *= 2;
            let last = self.entries.len() - 1;
            let keep: Vec<bool> = (0..self.entries.len())
                .map(|i| i == last || self.positions[i].is_multiple_of(self.stride))
                .collect();
            let mut index = 0;
            self.entries.retain(|_| {
                index += 1;
                keep[index - 1]
            });
            let mut index = 0;
            self.positions.retain(|_| {
                index += 1;
                keep[index - 1]
            });
            self.bytes = self.entries.iter().map(size_of_entry).sum();
        }
    }
}

fn size_of_entry(iterate: &KeptIterate) -> usize {
    std::mem::size_of::<KeptIterate>() + iterate.uvs.len() * std::mem::size_of::<DVec2>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thins_evenly_within_the_budget_and_keeps_the_ends() {
        let mut history = IterateHistory::default();
        let entry = |iteration| KeptIterate {
            chart: 0,
            iteration,
            energy: 1.0,
            uvs: Arc::new(vec![DVec2::ZERO; 100]),
        };
        let budget = 10 * size_of_entry(&entry(0));
        for iteration in 1..=100 {
            history.push_within(entry(iteration), budget);
        }
        assert_eq!(history.seen, 100);
        assert!(history.entries.len() <= 10 && history.entries.len() >= 5);
        assert_eq!(history.entries[0].iteration, 1);
        assert_eq!(history.entries.last().unwrap().iteration, 100);
        let steps: Vec<usize> = history
            .entries
            .windows(2)
            .map(|w| w[1].iteration - w[0].iteration)
            .collect();
        assert!(steps.iter().all(|&s| s <= 32), "{steps:?}");
    }
}
