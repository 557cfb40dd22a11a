//! The iterates of the last run of an iterative method, kept within a memory budget, so that
//! they can be looked at again after the run (a later scrub bar steps through them).
//!
//! Each entry is one chart's UVs after one iteration (per vertex of the chart's own mesh),
//! with its energy. When the budget would be exceeded, every second entry is dropped (the
//! first and the newest always stay), so a long run keeps evenly spaced iterates rather than
//! only its first ones.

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

#[derive(Clone, Debug, Default)]
pub struct IterateHistory {
    pub entries: Vec<KeptIterate>,
    bytes: usize,
    /// Iterates seen, kept or not.
    pub seen: usize,
}

impl IterateHistory {
    pub fn push(&mut self, iterate: KeptIterate) {
        self.push_within(iterate, ITERATE_BUDGET_BYTES);
    }

    fn push_within(&mut self, iterate: KeptIterate, budget: usize) {
        self.seen += 1;
        self.bytes += size_of_entry(&iterate);
        self.entries.push(iterate);
        while self.bytes > budget && self.entries.len() > 2 {
            let last = self.entries.len() - 1;
            let mut index = 0;
            self.entries.retain(|_| {
                let keep = index == 0 || index == last || index % 2 == 0;
                index += 1;
                keep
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
