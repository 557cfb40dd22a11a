//! Deterministic data parallelism over index ranges, on scoped threads.
//!
//! Each item's result depends on that item only, and the results are joined in the items'
//! order, so the output is the same bytes on one core or many, however the work was split.
//! (No thread pool: a spawn costs microseconds, and these calls run for milliseconds.)

use std::ops::Range;

/// Below this many items a call runs on the caller's thread.
const MIN_ITEMS_PER_CHUNK: usize = 4096;

/// Threads used: the cores available, at most 8. Asked of the system once: on Linux each
/// ask reads the cgroup's CPU quota from files, 0.5 % of a 346k-face charts run's samples
/// when asked per call.
pub fn thread_count() -> usize {
    static COUNT: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *COUNT.get_or_init(|| {
        std::thread::available_parallelism()
            .map_or(1, |n| n.get())
            .clamp(1, 8)
    })
}

/// `map` over `0..count` split into chunks, the chunks' outputs concatenated in order.
pub fn map_ranges<T: Send>(count: usize, map: impl Fn(Range<usize>) -> Vec<T> + Sync) -> Vec<T> {
    let threads = thread_count();
    if threads == 1 || count < 2 * MIN_ITEMS_PER_CHUNK {
        return map(0..count);
    }
    let chunk = count.div_ceil(threads).max(MIN_ITEMS_PER_CHUNK);
    let ranges: Vec<Range<usize>> = (0..count)
        .step_by(chunk)
        .map(|start| start..(start + chunk).min(count))
        .collect();
    let map = &map;
    std::thread::scope(|scope| {
        let handles: Vec<_> = ranges[1..]
            .iter()
            .map(|range| scope.spawn(move || map(range.clone())))
            .collect();
        let mut out = map(ranges[0].clone());
        for handle in handles {
            out.extend(handle.join().expect("a worker thread panicked"));
        }
        out
    })
}

/// `map` on each of `items`, spread over the threads, the results in the items' order.
///
/// Each thread takes the next item not yet taken, so one slow item does not leave the other
/// threads idle behind a fixed share (a merge round's unions vary in size by a hundredfold).
/// Which thread ran an item does not reach its result. Callers whose items vary in cost should
/// put the costly ones first.
pub fn map_items<I: Sync, T: Send>(items: &[I], map: impl Fn(&I) -> T + Sync) -> Vec<T> {
    let threads = thread_count().min(items.len().max(1));
    if threads == 1 {
        return items.iter().map(map).collect();
    }
    let next = std::sync::atomic::AtomicUsize::new(0);
    let work = || {
        let mut done = Vec::new();
        loop {
            let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let Some(item) = items.get(i) else {
                return done;
            };
            done.push((i, map(item)));
        }
    };
    let mut results: Vec<(usize, T)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (1..threads).map(|_| scope.spawn(work)).collect();
        let mut results = work();
        for handle in handles {
            results.extend(handle.join().expect("a worker thread panicked"));
        }
        results
    });
    results.sort_unstable_by_key(|(i, _)| *i);
    results.into_iter().map(|(_, t)| t).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_join_in_order() {
        let out = map_ranges(100_003, |range| range.map(|i| i * 2).collect());
        assert_eq!(out, (0..100_003).map(|i| i * 2).collect::<Vec<_>>());
        assert!(map_ranges(0, |range| range.collect::<Vec<usize>>()).is_empty());
        let squares = map_items(&[3, 1, 4, 1, 5, 9, 2, 6, 5], |x| x * x);
        assert_eq!(squares, vec![9, 1, 16, 1, 25, 81, 4, 36, 25]);
    }
}
