//! The area-weighted histogram of a measure over a layout's triangles, on the axis of the
//! heatmap's colour bar: equal bins between its ends (in the value, or in its logarithm when
//! the bar is logarithmic), one bin for everything below the bar and one for everything above
//! it. Every triangle with a value falls in exactly one bin, so the bins sum to the surface
//! area of the measured triangles; degenerate ones (NaN) are counted apart.
//!
//! The bins are what the editor's brush selects: [`Histogram::faces_in`] gives the faces of a
//! range of bins, found by the same [`Histogram::bin_of`] that filled them.

/// One area-weighted histogram.
#[derive(Clone, Debug, PartialEq)]
pub struct Histogram {
    /// The bar's ends.
    pub low: f64,
    pub high: f64,
    /// Bins spaced evenly in `ln(value)` rather than in the value.
    pub log: bool,
    /// Area per bin: `area[0]` below `low`, then `inner` equal bins from `low` to `high`, then
    /// `area[inner + 1]` above `high`.
    pub area: Vec<f64>,
    /// Area of the triangles without a value (degenerate in UV).
    pub undefined_area: f64,
}

impl Histogram {
    /// The histogram of `values` weighted by `areas` (one each per face) with `inner` bins
    /// between `low` and `high` (`log`: evenly in the logarithm; needs `low` > 0).
    pub fn new(
        values: &[f64],
        areas: &[f64],
        low: f64,
        high: f64,
        inner: usize,
        log: bool,
    ) -> Self {
        let inner = inner.max(1);
        let mut histogram = Self {
            low,
            high,
            log: log && low > 0.0 && high > low,
            area: vec![0.0; inner + 2],
            undefined_area: 0.0,
        };
        for (&value, &area) in values.iter().zip(areas) {
            match histogram.bin_of(value) {
                Some(bin) => histogram.area[bin] += area,
                None => histogram.undefined_area += area,
            }
        }
        histogram
    }

    /// Bins between the ends.
    pub fn inner_bins(&self) -> usize {
        self.area.len() - 2
    }

    /// The bin of `value`: 0 below `low`, `inner + 1` above `high` (and at +∞), `None` for
    /// NaN.
    pub fn bin_of(&self, value: f64) -> Option<usize> {
        if value.is_nan() {
            return None;
        }
        let inner = self.inner_bins();
        if value < self.low {
            return Some(0);
        }
        if value > self.high {
            return Some(inner + 1);
        }
        let t = self.fraction(value);
        // `high` itself belongs to the last inner bin.
        Some(1 + ((t * inner as f64) as usize).min(inner - 1))
    }

    /// Where `value` lies between the ends, 0 to 1 (in the logarithm when `log`).
    fn fraction(&self, value: f64) -> f64 {
        let t = if self.log {
            (value.ln() - self.low.ln()) / (self.high.ln() - self.low.ln())
        } else {
            (value - self.low) / (self.high - self.low)
        };
        if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// The value range of inner bin `bin` (1 to `inner`).
    pub fn bin_range(&self, bin: usize) -> (f64, f64) {
        let inner = self.inner_bins() as f64;
        let at = |t: f64| {
            if self.log {
                (self.low.ln() + t * (self.high.ln() - self.low.ln())).exp()
            } else {
                self.low + t * (self.high - self.low)
            }
        };
        let k = bin.clamp(1, self.inner_bins()) as f64 - 1.0;
        (at(k / inner), at((k + 1.0) / inner))
    }

    /// The total area of the bins (the measured surface).
    pub fn total(&self) -> f64 {
        self.area.iter().sum()
    }

    /// After each bin, the share of the measured area in it and every bin before it.
    pub fn cumulative(&self) -> Vec<f64> {
        let total = self.total();
        let mut sum = 0.0;
        self.area
            .iter()
            .map(|a| {
                sum += a;
                if total > 0.0 { sum / total } else { 0.0 }
            })
            .collect()
    }

    /// The faces whose value falls in bins `first..=last`, in increasing order.
    pub fn faces_in(&self, values: &[f64], first: usize, last: usize) -> Vec<u32> {
        let (first, last) = (first.min(last), first.max(last));
        values
            .iter()
            .enumerate()
            .filter(|(_, v)| {
                self.bin_of(**v)
                    .is_some_and(|b| (first..=last).contains(&b))
            })
            .map(|(f, _)| f as u32)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_value_has_one_bin() {
        let values = [0.5, 1.0, 1.04, 1.1999, 1.2, 1.3, f64::INFINITY, f64::NAN];
        let areas = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0];
        let h = Histogram::new(&values, &areas, 1.0, 1.2, 4, false);
        assert_eq!(h.area.len(), 6);
        assert_eq!(h.area[0], 1.0, "below the bar");
        assert_eq!(h.area[1], 5.0, "1.0 and 1.04 share the first bin");
        assert_eq!(h.area[4], 9.0, "1.1999 and the end 1.2 share the last");
        assert_eq!(h.area[5], 13.0, "above the bar, infinity too");
        assert_eq!(h.undefined_area, 8.0);
        assert_eq!(h.total() + h.undefined_area, areas.iter().sum::<f64>());
        assert_eq!(h.cumulative().last(), Some(&1.0));
        assert_eq!(h.faces_in(&values, 4, 5), vec![3, 4, 5, 6]);
    }

    #[test]
    fn log_bins_are_even_in_the_logarithm() {
        let h = Histogram::new(&[], &[], 1.0, 1000.0, 3, true);
        let (a, b) = h.bin_range(2);
        assert!((a - 10.0).abs() < 1e-9 && (b - 100.0).abs() < 1e-9);
        assert_eq!(h.bin_of(50.0), Some(2));
        assert_eq!(h.bin_of(0.0), Some(0));
    }
}
