//! Overlaps of a layout of charts, found chart by chart, so that after an edit only the charts
//! it changed are searched again.
//!
//! A pair of overlapping triangles lies either in one chart or in two. Within one chart, an
//! overlap does not depend on where the chart was placed (placement is an affine bijection), so
//! each chart is searched in its UVs as solved, and what was found is kept under exactly those
//! UVs ([`ChartOverlaps`]). Between two charts, a pair can overlap only where their boxes
//! meet, and packing keeps charts apart: only the triangles whose box meets another chart's box
//! are searched together, and of what that finds, the pairs across charts are kept. A pair
//! across two charts that are both where they were (the same faces, the same placed UVs, bit
//! for bit) is the pair it was, so after an edit only triangles near a chart that changed are
//! searched: with every island but one held where it is, a few hundred triangles, not the
//! thousands a packed layout puts near another chart's box.

use std::collections::BTreeMap;

use glam::DVec2;

use super::overlapping_pairs_among;
use crate::mesh::{TriMesh, UvLayout};

/// Each chart's own overlapping pairs, under its faces and its solved corner UVs (bit for bit),
/// and the pairs across charts, kept from one layout to the next. Charts not in the last
/// layout are dropped.
#[derive(Default)]
pub struct ChartOverlaps {
    entries: BTreeMap<Vec<u32>, KeptChart>,
    /// The last layout's pairs across two charts.
    across: Vec<(u32, u32)>,
    /// Charts searched in the last layout, and taken from what was kept.
    pub searched: usize,
    pub reused: usize,
    /// Charts of the last layout placed where they were in the one before.
    pub in_place: usize,
}

/// A chart's solved and placed corner UVs (their bits) and the overlapping pairs found among
/// its triangles.
struct KeptChart {
    solved: Vec<[u64; 2]>,
    placed: Vec<[u64; 2]>,
    pairs: Vec<(u32, u32)>,
}

/// One box per item, `(lo, hi)`.
type Box2 = (DVec2, DVec2);

impl ChartOverlaps {
    pub fn new() -> Self {
        Self::default()
    }

    /// The overlapping pairs `(a, b)`, `a < b`, sorted, of `layout`, whose charts were solved as
    /// `solved` (per corner, the same faces and charts): the pairs
    /// [`super::overlapping_pairs`] finds, searched chart by chart.
    pub fn pairs(
        &mut self,
        mesh: &TriMesh,
        layout: &UvLayout,
        solved: &[DVec2],
    ) -> Vec<(u32, u32)> {
        let mut faces_of: Vec<Vec<u32>> = vec![Vec::new(); layout.chart_count];
        for (f, &c) in layout.face_chart.iter().enumerate() {
            faces_of[c as usize].push(f as u32);
        }
        let mut entries = BTreeMap::new();
        let mut missing = Vec::new();
        let mut in_place = vec![false; layout.chart_count];
        for (c, faces) in faces_of.iter().enumerate() {
            // Compared in place: copied only where they changed.
            match self.entries.remove_entry(faces) {
                Some((key, mut kept))
                    if kept.solved.iter().copied().eq(corner_bits(solved, faces)) =>
                {
                    in_place[c] = kept
                        .placed
                        .iter()
                        .copied()
                        .eq(corner_bits(&layout.corner_uvs, faces));
                    if !in_place[c] {
                        kept.placed = corner_bits(&layout.corner_uvs, faces).collect();
                    }
                    entries.insert(key, kept);
                }
                _ => missing.push((
                    faces.clone(),
                    corner_bits(solved, faces).collect::<Vec<_>>(),
                    corner_bits(&layout.corner_uvs, faces).collect::<Vec<_>>(),
                )),
            }
        }
        self.reused = entries.len();
        self.searched = missing.len();
        self.in_place = in_place.iter().filter(|&&p| p).count();
        // The layout as solved, to search in; not copied when every chart is kept.
        let solved_layout = (!missing.is_empty()).then(|| UvLayout {
            corner_uvs: solved.to_vec(),
            face_chart: layout.face_chart.clone(),
            chart_count: layout.chart_count,
        });
        let found = crate::parallel::map_items(&missing, |(faces, _, _)| {
            let solved_layout = solved_layout
                .as_ref()
                .expect("copied when charts are searched");
            overlapping_pairs_among(mesh, solved_layout, faces)
        });
        for ((faces, solved, placed), pairs) in missing.into_iter().zip(found) {
            entries.insert(
                faces,
                KeptChart {
                    solved,
                    placed,
                    pairs,
                },
            );
        }
        let mut pairs: Vec<(u32, u32)> = entries
            .values()
            .flat_map(|kept| kept.pairs.iter().copied())
            .collect();
        self.entries = entries;
        // Pairs across two charts both in place are kept; the others are searched again.
        let chart_in_place = |f: u32| in_place[layout.face_chart[f as usize] as usize];
        let mut across: Vec<(u32, u32)> = self
            .across
            .iter()
            .copied()
            .filter(|&(a, b)| chart_in_place(a) && chart_in_place(b))
            .collect();
        across.extend(cross_chart_pairs(mesh, layout, &faces_of, &in_place));
        across.sort_unstable();
        pairs.extend_from_slice(&across);
        self.across = across;
        pairs.sort_unstable();
        pairs
    }
}

/// The bits of the corner UVs of `faces` in `uvs` (three per face).
fn corner_bits<'a>(uvs: &'a [DVec2], faces: &'a [u32]) -> impl Iterator<Item = [u64; 2]> + 'a {
    faces
        .iter()
        .flat_map(move |&f| &uvs[3 * f as usize..3 * f as usize + 3])
        .map(|p| [p.x.to_bits(), p.y.to_bits()])
}

/// The overlapping pairs of `layout` whose triangles lie in two different charts, not both
/// `in_place`.
fn cross_chart_pairs(
    mesh: &TriMesh,
    layout: &UvLayout,
    faces_of: &[Vec<u32>],
    in_place: &[bool],
) -> Vec<(u32, u32)> {
    let face_box = |f: u32| -> Box2 {
        let [a, b, c] = layout.face_uvs(crate::mesh::FaceId::from_index(f as usize));
        (a.min(b).min(c), a.max(b).max(c))
    };
    let chart_boxes: Vec<Box2> = faces_of
        .iter()
        .map(|faces| {
            faces.iter().map(|&f| face_box(f)).fold(
                (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
                |(lo, hi), (a, b)| (lo.min(a), hi.max(b)),
            )
        })
        .collect();
    let meet = |(alo, ahi): Box2, (blo, bhi): Box2| {
        alo.x <= bhi.x && blo.x <= ahi.x && alo.y <= bhi.y && blo.y <= ahi.y
    };
    // Pairs of charts whose boxes meet, not both in place, by a sweep along u.
    let mut order: Vec<usize> = (0..faces_of.len())
        .filter(|&c| chart_boxes[c].0.x <= chart_boxes[c].1.x)
        .collect();
    order.sort_by(|&a, &b| {
        chart_boxes[a]
            .0
            .x
            .total_cmp(&chart_boxes[b].0.x)
            .then(a.cmp(&b))
    });
    let mut neighbours: Vec<Vec<usize>> = vec![Vec::new(); faces_of.len()];
    for (k, &a) in order.iter().enumerate() {
        for &b in &order[k + 1..] {
            if chart_boxes[b].0.x > chart_boxes[a].1.x {
                break;
            }
            if !(in_place[a] && in_place[b]) && meet(chart_boxes[a], chart_boxes[b]) {
                neighbours[a].push(b);
                neighbours[b].push(a);
            }
        }
    }
    // The triangles that meet such a neighbouring chart's box: only those can overlap across.
    let candidates: Vec<u32> = (0..layout.face_chart.len() as u32)
        .filter(|&f| {
            let chart = layout.face_chart[f as usize] as usize;
            !neighbours[chart].is_empty() && {
                let own = face_box(f);
                neighbours[chart].iter().any(|&n| meet(own, chart_boxes[n]))
            }
        })
        .collect();
    overlapping_pairs_among(mesh, layout, &candidates)
        .into_iter()
        .filter(|&(a, b)| {
            let (ca, cb) = (layout.face_chart[a as usize], layout.face_chart[b as usize]);
            ca != cb && !(in_place[ca as usize] && in_place[cb as usize])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::distortion::overlapping_pairs_testing_all;
    use crate::fixtures;
    use crate::mesh::FaceId;

    /// Three charts, UVs their x and y: two squares half on top of each other and a helicoid
    /// strip that covers itself (1.5 turns), away from them.
    fn three_charts() -> (TriMesh, Vec<DVec2>, UvLayout) {
        let parts = [
            fixtures::flat_square(6),
            fixtures::flat_square(5),
            fixtures::helicoid_strip(12, 1.5, 0.3),
        ];
        let shifts = [DVec2::ZERO, DVec2::splat(0.5), DVec2::new(5.0, 0.0)];
        let (mut positions, mut triangles) = (Vec::new(), Vec::new());
        let (mut placed, mut face_chart) = (Vec::new(), Vec::new());
        for (c, (part, shift)) in parts.iter().zip(shifts).enumerate() {
            let offset = positions.len() as u32;
            positions.extend(&part.positions);
            for t in &part.triangles {
                triangles.push(t.map(|v| v + offset));
                placed.extend(t.map(|v| part.positions[v as usize].truncate() + shift));
                face_chart.push(c as u32);
            }
        }
        let mesh = TriMesh::new(positions, triangles);
        // As solved: each chart elsewhere and at another scale than placed.
        let solved = placed
            .iter()
            .enumerate()
            .map(|(corner, &p)| (p - 7.0) * (1.0 + face_chart[corner / 3] as f64))
            .collect();
        let layout = UvLayout {
            corner_uvs: placed,
            face_chart,
            chart_count: 3,
        };
        (mesh, solved, layout)
    }

    #[test]
    fn pairs_chart_by_chart_are_every_pair_testing_all_finds() {
        let (mesh, solved, layout) = three_charts();
        let reference = overlapping_pairs_testing_all(&mesh, &layout);
        let across = |pairs: &[(u32, u32)]| {
            pairs
                .iter()
                .filter(|&&(a, b)| layout.face_chart[a as usize] != layout.face_chart[b as usize])
                .count()
        };
        assert!(across(&reference) > 0 && across(&reference) < reference.len());
        let mut kept = ChartOverlaps::new();
        assert_eq!(kept.pairs(&mesh, &layout, &solved), reference);
        assert_eq!((kept.searched, kept.reused), (3, 0));

        // The second square moved off the first: its pairs across go, the strip's stay, and
        // only the moved chart is searched again when its solved UVs change.
        let mut moved = layout.clone();
        let mut solved_again = solved.clone();
        for f in 0..mesh.face_count() {
            if layout.face_chart[f] == 1 {
                for uv in moved.face_uvs_mut(FaceId::from_index(f)) {
                    *uv += DVec2::new(0.0, 3.0);
                }
                for uv in &mut solved_again[3 * f..3 * f + 3] {
                    *uv *= 2.0;
                }
            }
        }
        let reference = overlapping_pairs_testing_all(&mesh, &moved);
        assert_eq!(across(&reference), 0);
        assert_eq!(kept.pairs(&mesh, &moved, &solved_again), reference);
        assert_eq!((kept.searched, kept.reused), (1, 2));
        assert_eq!(kept.in_place, 2, "the first square and the strip stayed");

        // Nothing changes: every chart is in place and its pairs are kept.
        assert_eq!(kept.pairs(&mesh, &moved, &solved_again), reference);
        assert_eq!((kept.searched, kept.in_place), (0, 3));

        // The second square moves back onto the first (the same solved UVs): the pairs across
        // come back, found from the moved chart only.
        let reference = overlapping_pairs_testing_all(&mesh, &layout);
        assert_eq!(kept.pairs(&mesh, &layout, &solved_again), reference);
        assert_eq!((kept.searched, kept.in_place), (0, 2));
        assert!(across(&reference) > 0);
        // And away again, then the strip moved onto both squares.
        assert_eq!(
            kept.pairs(&mesh, &moved, &solved_again),
            overlapping_pairs_testing_all(&mesh, &moved)
        );
        let mut strip_on_squares = moved.clone();
        for f in 0..mesh.face_count() {
            if layout.face_chart[f] == 2 {
                for uv in strip_on_squares.face_uvs_mut(FaceId::from_index(f)) {
                    *uv -= DVec2::new(4.8, 0.0);
                }
            }
        }
        let reference = overlapping_pairs_testing_all(&mesh, &strip_on_squares);
        assert!(across(&reference) > 0);
        assert_eq!(
            kept.pairs(&mesh, &strip_on_squares, &solved_again),
            reference
        );
        assert_eq!(kept.in_place, 2);
    }
}
