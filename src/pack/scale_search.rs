//! The largest scale at which every chart fits: a bracket search with two trials per step,
//! one per core, deterministic on any core count.

use super::placement::Placement;

/// Search for the largest scale in `(low, high)` at which `place` succeeds, to a relative
/// tolerance; `low` is known to fit (or is 0). Returns the best fitting scale tried and its
/// placements, or `None` if no trial fitted.
///
/// Once the bracket is known, two trials at its thirds run at once, one per thread, and cut
/// it to a third per step instead of a half. The trials depend only on the bracket, never on
/// which thread finishes first, so the result is the same on any number of cores.
pub(super) fn largest_fitting_scale(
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    fn fits_below(limit: f64) -> impl Fn(f64) -> Option<Vec<Placement>> + Sync {
        move |scale| (scale <= limit).then(Vec::new)
    }

    #[test]
    fn finds_the_largest_fitting_scale_within_tolerance() {
        for limit in [0.013, 0.37, 0.5, 0.99] {
            let (scale, _) = largest_fitting_scale(0.0, 1.0, 1e-3, fits_below(limit)).unwrap();
            assert!(scale <= limit, "{scale} fits");
            assert!(scale >= limit * (1.0 - 2e-3), "{scale} close to {limit}");
        }
    }

    #[test]
    fn nothing_fits_gives_none_and_stops() {
        let trials = AtomicUsize::new(0);
        let result = largest_fitting_scale(0.0, 1.0, 1e-3, |_| {
            trials.fetch_add(1, Ordering::Relaxed);
            None
        });
        assert!(result.is_none());
        assert!(
            trials.load(Ordering::Relaxed) <= 48,
            "bounded number of trials"
        );
    }

    #[test]
    fn the_trials_do_not_depend_on_timing() {
        let run = || {
            largest_fitting_scale(0.1, 1.0, 1e-4, fits_below(0.618))
                .unwrap()
                .0
        };
        assert_eq!(run().to_bits(), run().to_bits());
    }
}
