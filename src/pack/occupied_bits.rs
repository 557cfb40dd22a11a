//! The packing grid's occupied rows as bits, one run of words per column, beside the columns'
//! intervals ([`Column`]). The placement's innermost test asks, for each of a chart's
//! intervals at a trial height, which occupied run it meets highest: over the intervals that
//! is a binary search and a walk (unpredictable branches, half the packing's time with many
//! small charts), over bits a few masked words and a leading-zero count. The answers are the
//! intervals' own, bit for bit: the bits are set from the columns as merged.

use super::placement::Column;

pub(super) struct OccupiedBits {
    /// Words per column: the grid's rows and a word above them.
    stride: usize,
    words: Vec<u64>,
}

impl OccupiedBits {
    /// The bits of `grid`, a grid of `rows` rows.
    pub(super) fn new(grid: &[Column], rows: usize) -> Self {
        let stride = rows / 64 + 2;
        let mut bits = Self {
            stride,
            words: vec![0; stride * grid.len()],
        };
        for (i, column) in grid.iter().enumerate() {
            bits.set(i, column);
        }
        bits
    }

    /// Rows the bits hold.
    fn capacity(&self) -> i64 {
        (self.stride * 64) as i64
    }

    /// Column `i`'s bits set anew from `column`.
    pub(super) fn set(&mut self, i: usize, column: &Column) {
        let capacity = self.capacity();
        let words = &mut self.words[i * self.stride..(i + 1) * self.stride];
        words.fill(0);
        for &(start, end) in &column.intervals {
            let (start, end) = (
                start.clamp(0, capacity) as usize,
                end.clamp(0, capacity) as usize,
            );
            let mut row = start;
            while row < end {
                let (word, bit) = (row / 64, row % 64);
                let count = (64 - bit).min(end - row);
                let mask = if count == 64 {
                    u64::MAX
                } else {
                    ((1u64 << count) - 1) << bit
                };
                words[word] |= mask;
                row += count;
            }
        }
    }

    /// [`Column::blocking`] of column `i` (whose intervals are `column`): the end of the
    /// highest occupied run that meets rows `start..end`, if any.
    pub(super) fn blocking(&self, i: usize, column: &Column, start: i64, end: i64) -> Option<i64> {
        let capacity = self.capacity();
        if start < 0 || end > capacity || start >= end {
            return column.blocking(start, end);
        }
        let words = &self.words[i * self.stride..(i + 1) * self.stride];
        let (first, last) = (start as usize, end as usize - 1);
        // The highest occupied row in `start..end`, word by word from the top.
        let mut w = last / 64;
        let highest = loop {
            let mut word = words[w];
            if w == last / 64 && last % 64 != 63 {
                word &= (1u64 << (last % 64 + 1)) - 1;
            }
            if w == first / 64 {
                word &= u64::MAX << (first % 64);
            }
            if word != 0 {
                break w * 64 + 63 - word.leading_zeros() as usize;
            }
            if w == first / 64 {
                return None;
            }
            w -= 1;
        };
        // Where its run ends: the first free row above it.
        let mut row = highest + 1;
        while row / 64 < self.stride {
            let (w, bit) = (row / 64, row % 64);
            let ones = (words[w] >> bit).trailing_ones() as usize;
            if ones < 64 - bit {
                return Some((row + ones) as i64);
            }
            row = (w + 1) * 64;
        }
        // Occupied up to the top of the bits: the intervals know how far.
        column.blocking(start, end)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bits_answer_as_the_intervals_do() {
        let mut state = 3;
        let mut noise = || crate::fixtures::noise(&mut state) + 0.5;
        let rows = 300;
        for _ in 0..200 {
            let intervals: Vec<(i64, i64)> = (0..(noise() * 20.0) as usize)
                .map(|_| {
                    let start = (noise() * 1.1 * rows as f64) as i64 - 10;
                    (start, start + 1 + (noise() * 40.0) as i64)
                })
                .collect();
            let column = Column::merged(intervals);
            let bits = OccupiedBits::new(std::slice::from_ref(&column), rows);
            for _ in 0..200 {
                let start = (noise() * 1.3 * rows as f64) as i64 - 20;
                let end = start + 1 + (noise() * 90.0) as i64;
                assert_eq!(
                    bits.blocking(0, &column, start, end),
                    column.blocking(start, end),
                    "{:?} at {start}..{end}",
                    column.intervals
                );
            }
        }
    }

    #[test]
    fn runs_across_words_and_at_their_edges() {
        let column = Column::merged(vec![(0, 64), (63, 130), (200, 256), (300, 512)]);
        let bits = OccupiedBits::new(std::slice::from_ref(&column), 384);
        for (start, end) in [
            (0, 1),
            (63, 64),
            (64, 65),
            (127, 129),
            (130, 200),
            (129, 201),
            (255, 257),
            (256, 300),
            (299, 301),
            (380, 400),
        ] {
            assert_eq!(
                bits.blocking(0, &column, start, end),
                column.blocking(start, end),
                "{start}..{end}"
            );
        }
    }
}
