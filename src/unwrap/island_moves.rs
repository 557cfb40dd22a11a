//! Islands moved by hand: a chart the user grabbed, turned, scaled or mirrored keeps that
//! placement through every later solve, and the packer leaves it where it is (as it does a
//! pinned chart) until the user packs it again.
//!
//! A move names its chart by one of its faces (the chart holding that face) and stores the
//! whole affine map from the chart as solved to the chart as shown. The editor composes what
//! the user did with the chart's current placement ([`chart_placements`]: a packed chart was
//! scaled, turned and shifted by the packer), so that a re-solve (another method, new seams)
//! puts the new shape where the user put the old one.

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::mesh::UvLayout;

/// An affine map of the UV plane, `(u, v) ↦ (a u + b v + c, d u + e v + f)`, stored as
/// `[[a, b, c], [d, e, f]]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Affine2(pub [[f64; 3]; 2]);

impl Affine2 {
    pub const IDENTITY: Self = Self([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);

    pub fn apply(&self, p: DVec2) -> DVec2 {
        let [[a, b, c], [d, e, f]] = self.0;
        DVec2::new(a * p.x + b * p.y + c, d * p.x + e * p.y + f)
    }

    /// `self ∘ first`: `first`, then `self`.
    pub fn after(&self, first: &Affine2) -> Affine2 {
        let [[a, b, c], [d, e, f]] = self.0;
        let [[p, q, r], [s, t, u]] = first.0;
        Affine2([
            [a * p + b * s, a * q + b * t, a * r + b * u + c],
            [d * p + e * s, d * q + e * t, d * r + e * u + f],
        ])
    }

    pub fn translation(by: DVec2) -> Self {
        Self([[1.0, 0.0, by.x], [0.0, 1.0, by.y]])
    }

    /// The linear map `[[a, b], [d, e]]` about `center`.
    pub fn about(center: DVec2, [[a, b], [d, e]]: [[f64; 2]; 2]) -> Self {
        let linear = Self([[a, b, 0.0], [d, e, 0.0]]);
        Self::translation(center)
            .after(&linear)
            .after(&Self::translation(-center))
    }

    pub fn rotation_about(center: DVec2, radians: f64) -> Self {
        let (s, c) = radians.sin_cos();
        Self::about(center, [[c, -s], [s, c]])
    }

    pub fn scale_about(center: DVec2, sx: f64, sy: f64) -> Self {
        Self::about(center, [[sx, 0.0], [0.0, sy]])
    }

    pub fn determinant(&self) -> f64 {
        let [[a, b, _], [d, e, _]] = self.0;
        a * e - b * d
    }

    pub fn is_finite(&self) -> bool {
        self.0.iter().flatten().all(|x| x.is_finite())
    }
}

/// One chart moved by hand.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IslandMove {
    /// A face of the chart (of the input mesh); the editor names a chart by its smallest.
    pub face: u32,
    /// From the chart as solved to the chart as shown.
    pub transform: Affine2,
    /// Held where it was shown while other islands changed (by a live edit, or while others
    /// were moved), not placed by the user: edits that reshape every island (another method,
    /// automatic seams) drop these, and the island is packed anew.
    pub held: bool,
}

/// Each chart's smallest face, the face a move names it by (`u32::MAX` for a chart without
/// faces).
pub fn naming_faces(layout: &UvLayout) -> Vec<u32> {
    let mut first = vec![u32::MAX; layout.chart_count];
    for (f, &c) in layout.face_chart.iter().enumerate().rev() {
        first[c as usize] = f as u32;
    }
    first
}

/// Moves the charts of `layout` that `moves` name, each from its UVs as solved (`solved`, per
/// corner), and returns which charts were moved. When two moves name one chart, the later one
/// holds.
pub fn apply(layout: &mut UvLayout, solved: &[DVec2], moves: &[IslandMove]) -> Vec<bool> {
    let mut transform: Vec<Option<Affine2>> = vec![None; layout.chart_count];
    for m in moves {
        if let Some(&chart) = layout.face_chart.get(m.face as usize) {
            transform[chart as usize] = Some(m.transform);
        }
    }
    for (face, &chart) in layout.face_chart.iter().enumerate() {
        if let Some(t) = transform[chart as usize] {
            let corners = 3 * face..3 * face + 3;
            for (uv, &from) in layout.corner_uvs[corners.clone()]
                .iter_mut()
                .zip(&solved[corners])
            {
                // A chart held where it was solved keeps its bytes (0 + −0 would be 0).
                *uv = if t == Affine2::IDENTITY {
                    from
                } else {
                    t.apply(from)
                };
            }
        }
    }
    transform.iter().map(Option::is_some).collect()
}

/// For each chart, the affine map that takes its corners in `before` to those in `after` (the
/// same layout's charts, before and after packing or moving), by least squares about the
/// chart's centroid: exact, up to rounding, when the change is affine.
pub fn chart_placements(layout: &UvLayout, before: &[DVec2]) -> Vec<Affine2> {
    let charts = layout.chart_count;
    let mut count = vec![0.0; charts];
    let mut centroid = vec![(DVec2::ZERO, DVec2::ZERO); charts];
    for (corner, (&p, &q)) in before.iter().zip(&layout.corner_uvs).enumerate() {
        let c = layout.face_chart[corner / 3] as usize;
        count[c] += 1.0;
        centroid[c].0 += p;
        centroid[c].1 += q;
    }
    for (c, (p, q)) in centroid.iter_mut().enumerate() {
        let n = f64::max(count[c], 1.0);
        *p /= n;
        *q /= n;
    }
    // Normal equations of q − q̄ = M (p − p̄): M = (Σ q pᵀ)(Σ p pᵀ)⁻¹.
    let mut gram = vec![[0.0; 3]; charts]; // Σ pp: [xx, xy, yy]
    let mut cross = vec![[0.0; 4]; charts]; // Σ q pᵀ: [qx px, qx py, qy px, qy py]
    for (corner, (&p, &q)) in before.iter().zip(&layout.corner_uvs).enumerate() {
        let c = layout.face_chart[corner / 3] as usize;
        let (p, q) = (p - centroid[c].0, q - centroid[c].1);
        gram[c] = [
            gram[c][0] + p.x * p.x,
            gram[c][1] + p.x * p.y,
            gram[c][2] + p.y * p.y,
        ];
        cross[c] = [
            cross[c][0] + q.x * p.x,
            cross[c][1] + q.x * p.y,
            cross[c][2] + q.y * p.x,
            cross[c][3] + q.y * p.y,
        ];
    }
    (0..charts)
        .map(|c| {
            let [xx, xy, yy] = gram[c];
            let det = xx * yy - xy * xy;
            let (p, q) = centroid[c];
            if det.is_nan() || det.abs() <= 1e-300 {
                // A chart with no extent: only its shift is known.
                return Affine2::translation(q - p);
            }
            let inverse = [[yy / det, -xy / det], [-xy / det, xx / det]];
            let [a0, a1, b0, b1] = cross[c];
            let m = [
                [
                    a0 * inverse[0][0] + a1 * inverse[1][0],
                    a0 * inverse[0][1] + a1 * inverse[1][1],
                ],
                [
                    b0 * inverse[0][0] + b1 * inverse[1][0],
                    b0 * inverse[0][1] + b1 * inverse[1][1],
                ],
            ];
            let linear = Affine2([[m[0][0], m[0][1], 0.0], [m[1][0], m[1][1], 0.0]]);
            Affine2::translation(q).after(&linear.after(&Affine2::translation(-p)))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_charts() -> UvLayout {
        UvLayout {
            corner_uvs: vec![
                DVec2::new(0.0, 0.0),
                DVec2::new(1.0, 0.0),
                DVec2::new(0.0, 1.0),
                DVec2::new(3.0, 0.0),
                DVec2::new(4.0, 0.0),
                DVec2::new(3.0, 2.0),
            ],
            face_chart: vec![0, 1],
            chart_count: 2,
        }
    }

    #[test]
    fn composing_maps_applies_them_in_turn() {
        let r = Affine2::rotation_about(DVec2::new(1.0, 2.0), 0.7);
        let s = Affine2::scale_about(DVec2::new(-1.0, 0.5), 2.0, -3.0);
        let p = DVec2::new(0.3, -4.0);
        let composed = s.after(&r).apply(p);
        let in_turn = s.apply(r.apply(p));
        assert!((composed - in_turn).length() < 1e-12);
        // The centre stays put.
        let c = DVec2::new(1.0, 2.0);
        assert!((r.apply(c) - c).length() < 1e-12);
        assert!((r.determinant() - 1.0).abs() < 1e-12);
        assert!((s.determinant() + 6.0).abs() < 1e-12);
    }

    #[test]
    fn a_move_carries_its_chart_only() {
        let mut layout = two_charts();
        let t = Affine2::rotation_about(DVec2::ZERO, 1.0).after(&Affine2::translation(DVec2::X));
        let solved = layout.corner_uvs.clone();
        let moved = apply(
            &mut layout,
            &solved,
            &[IslandMove {
                face: 1,
                transform: t,
                held: false,
            }],
        );
        assert_eq!(moved, vec![false, true]);
        let original = two_charts();
        assert_eq!(layout.corner_uvs[..3], original.corner_uvs[..3]);
        for k in 3..6 {
            assert_eq!(layout.corner_uvs[k], t.apply(original.corner_uvs[k]));
        }
    }

    #[test]
    fn placements_recover_each_charts_map() {
        let before = two_charts();
        let first = Affine2::scale_about(DVec2::new(0.2, 0.1), 0.25, 0.25)
            .after(&Affine2::rotation_about(DVec2::ZERO, 2.0));
        let second = Affine2::translation(DVec2::new(-5.0, 7.0)).after(&Affine2::scale_about(
            DVec2::ZERO,
            -1.0,
            1.0,
        ));
        let mut after = before.clone();
        apply(
            &mut after,
            &before.corner_uvs,
            &[
                IslandMove {
                    face: 0,
                    transform: first,
                    held: false,
                },
                IslandMove {
                    face: 1,
                    transform: second,
                    held: false,
                },
            ],
        );
        let placements = chart_placements(&after, &before.corner_uvs);
        for (found, wanted) in placements.iter().zip([first, second]) {
            for (row_found, row_wanted) in found.0.iter().zip(wanted.0) {
                for (x, y) in row_found.iter().zip(row_wanted) {
                    assert!((x - y).abs() < 1e-12, "{found:?} vs {wanted:?}");
                }
            }
        }
    }
}
