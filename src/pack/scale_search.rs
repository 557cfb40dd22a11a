//! The largest scale at which every chart fits: a bracket search with two trials per step,
//! one per core, deterministic on any core count; and a search that also reads how high
//! each fitting layout reaches, to aim its next trials where the layout would fill the
//! square.

use super::placement::Placed;

/// Search for the largest scale in `(low, high)` at which `place` succeeds, to a relative
/// tolerance; `low` is known to fit (or is 0). Returns the best fitting scale tried and its
/// placements, or `None` if no trial fitted.
///
/// Once the bracket is known, two trials at its thirds run at once, one per thread, and cut
/// it to a third per step instead of a half. The trials depend only on the bracket, never on
/// which thread finishes first, so the result is the same on any number of cores.
pub(super) fn largest_fitting_scale<T: Send>(
    mut low: f64,
    mut high: f64,
    tolerance: f64,
    place: impl Fn(f64) -> Option<T> + Sync,
) -> Option<(f64, T)> {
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
        let (at_near, at_far) = place_both(near, Some(far), &place);
        match (at_near, at_far.flatten()) {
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

/// `place` at `near`, and at `far` (if given) on a second thread at the same time; the
/// outcomes depend only on the scales, never on which thread finishes first.
fn place_both<T: Send>(
    near: f64,
    far: Option<f64>,
    place: &(impl Fn(f64) -> Option<T> + Sync),
) -> (Option<T>, Option<Option<T>>) {
    std::thread::scope(|scope| {
        let far_trial = far.map(|far| scope.spawn(move || place(far)));
        let near_trial = place(near);
        (
            near_trial,
            far_trial.map(|t| t.join().expect("a packing trial panicked")),
        )
    })
}

/// Trial rounds of [`largest_fitting_scale_by_height`] before it stops with its best.
const HEIGHT_SEARCH_ROUNDS: usize = 24;

/// The largest scale in `(0, high)` at which `place` succeeds, to a relative `tolerance`,
/// aimed by the heights the fitting layouts reach; the first round tries `start` and
/// `second` (both below `high`). Returns the best fitting scale tried and its placements,
/// or `None` if no trial fitted.
///
/// A greedy layout's height grows with the scale about as a power `p` of it, between 1 (the
/// margins dominate) and 2 (the area does). From the two largest fitting trials `p` is
/// measured (2 after the first), and the scale at which the height would be the square's is
/// where the next round aims: one trial just below it and one above. The bracket between
/// the largest fit and the smallest failure bounds every trial (its thirds when the aim
/// falls outside), so the search ends as the bracket search does when the heights mislead.
/// Once the best fit reaches the top (few large charts do that well below the largest
/// scale that fits), the rounds split the bracket in thirds. The trials depend only on
/// earlier outcomes, never on which thread finishes first.
pub(super) fn largest_fitting_scale_by_height(
    start: f64,
    second: f64,
    mut high: f64,
    tolerance: f64,
    place: impl Fn(f64) -> Option<Placed> + Sync,
) -> Option<(f64, Placed)> {
    let mut best: Option<(f64, Placed)> = None;
    // Fitting trials' (scale, height), for the growth's power.
    let mut fitted: Vec<(f64, f64)> = Vec::new();
    let mut trials = [start.min(high), second.min(high)];
    for _ in 0..HEIGHT_SEARCH_ROUNDS {
        let [near, far] = trials;
        let (at_near, at_far) = place_both(near, (far != near).then_some(far), &place);
        for (scale, outcome) in [(near, Some(at_near)), (far, at_far)] {
            match outcome {
                Some(Some(placed)) => {
                    fitted.push((scale, placed.height));
                    if best.as_ref().is_none_or(|(s, _)| scale > *s) {
                        best = Some((scale, placed));
                    }
                }
                Some(None) => high = high.min(scale),
                None => {}
            }
        }
        let Some((low, placed)) = &best else {
            // Nothing fits yet: a quarter of the smallest failure.
            let trial = 0.25 * high;
            trials = [trial, trial];
            continue;
        };
        let low = *low;
        if (high - low) / high < tolerance {
            break;
        }
        let aim = low * growth_to_fill(&fitted, placed.height);
        let inside = |s: f64| s > low && s < high;
        let thirds = [low + (high - low) / 3.0, low + 2.0 * (high - low) / 3.0];
        trials = if aim <= low * (1.0 + tolerance) {
            // The best layout already reaches the top, yet a larger scale may fit in another
            // arrangement (few large charts do not grow smoothly): the bracket's thirds.
            thirds
        } else {
            let (below, above) = (aim * (1.0 - 0.5 * tolerance), aim * (1.0 + 2.0 * tolerance));
            match (inside(below), inside(above)) {
                (true, true) => [below, above],
                (true, false) => [below, 0.5 * (below + high)],
                _ => thirds,
            }
        };
    }
    best
}

/// The factor on the largest fitting scale at which its layout, of `height`, would reach the
/// top, with the height growing as the power of the scale that the two largest fitting
/// trials in `fitted` show (clamped to [1, 2]; 2 with one trial).
fn growth_to_fill(fitted: &[(f64, f64)], height: f64) -> f64 {
    let mut largest: Vec<(f64, f64)> = fitted.to_vec();
    largest.sort_by(|a, b| b.0.total_cmp(&a.0));
    let power = match largest.as_slice() {
        [(s1, h1), (s2, h2), ..] if s1 > s2 && *h1 > 0.0 && *h2 > 0.0 && h1 > h2 => {
            ((h1 / h2).ln() / (s1 / s2).ln()).clamp(1.0, 2.0)
        }
        _ => 2.0,
    };
    if height > 0.0 {
        (1.0 / height).powf(1.0 / power).max(1.0)
    } else {
        2.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    fn fits_below(limit: f64) -> impl Fn(f64) -> Option<()> + Sync {
        move |scale| (scale <= limit).then_some(())
    }

    /// Fits up to `limit`, reaching `height(scale)` of the square.
    fn fits_reaching(
        limit: f64,
        height: impl Fn(f64) -> f64 + Sync,
    ) -> impl Fn(f64) -> Option<Placed> + Sync {
        move |scale| {
            (scale <= limit).then(|| Placed {
                placements: Vec::new(),
                height: height(scale),
            })
        }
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
            None::<()>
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

    #[test]
    fn heights_that_grow_as_a_power_of_the_scale_aim_the_search_in_few_trials() {
        for (limit, power) in [(0.37, 2.0), (0.61, 1.5), (0.9, 1.2)] {
            let trials = AtomicUsize::new(0);
            let place = fits_reaching(limit, |s| (s / limit).powf(power));
            let (scale, placed) = largest_fitting_scale_by_height(0.2, 0.3, 1.0, 5e-3, |s| {
                trials.fetch_add(1, Ordering::Relaxed);
                place(s)
            })
            .unwrap();
            assert!(
                scale <= limit && scale >= limit * (1.0 - 5e-3),
                "{scale} for {limit}"
            );
            assert!(placed.height <= 1.0);
            // The bracket search takes 12 or more trials to 5e-3 from this start.
            let trials = trials.load(Ordering::Relaxed);
            assert!(trials <= 8, "{trials} trials for {limit}, power {power}");
        }
    }

    #[test]
    fn heights_that_mislead_still_end_within_tolerance() {
        // Heights that say the square is half full at every scale, or full at every scale
        // but only fits below the limit, or that jump about.
        let heights: [&(dyn Fn(f64) -> f64 + Sync); 3] =
            [&|_| 0.5, &|_| 1.0, &|s| 0.3 + 0.6 * (s * 97.0).sin().abs()];
        for height in heights {
            for limit in [0.05, 0.43, 0.98] {
                let found = largest_fitting_scale_by_height(
                    0.5,
                    0.75,
                    1.0,
                    5e-3,
                    fits_reaching(limit, height),
                );
                let (scale, _) = found.expect("something fits");
                assert!(scale <= limit, "{scale} fits");
                // A height of 1 everywhere stops at the first fit: it says nothing more fits.
                if height(limit) < 1.0 {
                    assert!(scale >= limit * (1.0 - 5e-3), "{scale} close to {limit}");
                }
            }
        }
    }

    #[test]
    fn the_search_by_height_gives_up_when_nothing_fits_and_is_deterministic() {
        let trials = AtomicUsize::new(0);
        let result = largest_fitting_scale_by_height(0.5, 0.75, 1.0, 1e-3, |_| {
            trials.fetch_add(1, Ordering::Relaxed);
            None
        });
        assert!(result.is_none());
        assert!(trials.load(Ordering::Relaxed) <= 2 * HEIGHT_SEARCH_ROUNDS);
        let run = || {
            let place = fits_reaching(0.618, |s| (s / 0.618).powf(1.7));
            largest_fitting_scale_by_height(0.5, 0.75, 1.0, 1e-4, place)
                .unwrap()
                .0
        };
        assert_eq!(run().to_bits(), run().to_bits());
    }
}
