//! Global bijectivity: pairs of UV triangles whose interiors overlap.
//!
//! Broad phase: a uniform grid over the UV bounding box, cells about the size of an average
//! triangle; each triangle is listed in the cells its bounding box covers, and a pair is tested
//! only in the first cell both boxes share, so it is tested once. Narrow phase: the separating
//! axis test on the six edge normals, with a tolerance, so triangles that only touch along an
//! edge or at a vertex do not count. Degenerate UV triangles have no interior and are skipped.

use glam::DVec2;

use crate::mesh::{TriMesh, UvLayout};

/// Overlap shorter than this fraction of the pair's size counts as touching.
const TOUCH_TOLERANCE: f64 = 1e-9;

/// The overlapping pairs `(a, b)`, `a < b`, sorted.
pub fn overlapping_pairs(mesh: &TriMesh, layout: &UvLayout) -> Vec<(u32, u32)> {
    let face_count = mesh.face_count();
    let triangle =
        |f: usize| -> [DVec2; 3] { std::array::from_fn(|k| layout.corner_uvs[3 * f + k]) };
    let mut boxes: Vec<(DVec2, DVec2)> = Vec::with_capacity(face_count);
    let mut active = Vec::with_capacity(face_count);
    for f in 0..face_count {
        let [a, b, c] = triangle(f);
        let lo = a.min(b).min(c);
        let hi = a.max(b).max(c);
        boxes.push((lo, hi));
        let twice_area = (b - a).perp_dot(c - a).abs();
        let size = (hi - lo).max_element();
        if twice_area.is_finite() && twice_area > 1e-12 * size * size {
            active.push(f as u32);
        }
    }
    if active.len() < 2 {
        return Vec::new();
    }
    let (lo, hi) = active
        .iter()
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), &f| {
            (lo.min(boxes[f as usize].0), hi.max(boxes[f as usize].1))
        });
    let extent = (hi - lo).max(DVec2::splat(1e-300));
    let mean_size = active
        .iter()
        .map(|&f| (boxes[f as usize].1 - boxes[f as usize].0).max_element())
        .sum::<f64>()
        / active.len() as f64;
    // About one triangle per cell, at most ~2 cells per triangle along each axis.
    let max_cells = (2 * active.len()).max(1) as f64;
    let cell = mean_size
        .max((extent.x * extent.y / max_cells).sqrt())
        .max(1e-300);
    let columns = ((extent.x / cell).ceil() as usize).clamp(1, 1 << 15);
    let rows = ((extent.y / cell).ceil() as usize).clamp(1, 1 << 15);
    let cell_of = |p: DVec2| -> (usize, usize) {
        let x = (((p.x - lo.x) / extent.x) * columns as f64).floor() as isize;
        let y = (((p.y - lo.y) / extent.y) * rows as f64).floor() as isize;
        (
            x.clamp(0, columns as isize - 1) as usize,
            y.clamp(0, rows as isize - 1) as usize,
        )
    };
    let span = |f: u32| {
        let (a, b) = boxes[f as usize];
        (cell_of(a), cell_of(b))
    };

    // Counting sort of (cell, triangle) entries into a compressed list per cell.
    let mut counts = vec![0u32; columns * rows + 1];
    for &f in &active {
        let ((x0, y0), (x1, y1)) = span(f);
        for y in y0..=y1 {
            for x in x0..=x1 {
                counts[y * columns + x + 1] += 1;
            }
        }
    }
    for i in 0..columns * rows {
        counts[i + 1] += counts[i];
    }
    let mut fill = counts.clone();
    let mut entries = vec![0u32; counts[columns * rows] as usize];
    for &f in &active {
        let ((x0, y0), (x1, y1)) = span(f);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let c = y * columns + x;
                entries[fill[c] as usize] = f;
                fill[c] += 1;
            }
        }
    }

    let mut pairs = Vec::new();
    for y in 0..rows {
        for x in 0..columns {
            let c = y * columns + x;
            let list = &entries[counts[c] as usize..counts[c + 1] as usize];
            for (i, &a) in list.iter().enumerate() {
                let (a_lo, a_hi) = boxes[a as usize];
                for &b in &list[i + 1..] {
                    let (b_lo, b_hi) = boxes[b as usize];
                    if a_lo.x > b_hi.x || b_lo.x > a_hi.x || a_lo.y > b_hi.y || b_lo.y > a_hi.y {
                        continue;
                    }
                    // Test the pair only in the first cell of the boxes' intersection.
                    if cell_of(a_lo.max(b_lo)) != (x, y) {
                        continue;
                    }
                    if interiors_overlap(triangle(a as usize), triangle(b as usize)) {
                        pairs.push((a.min(b), a.max(b)));
                    }
                }
            }
        }
    }
    pairs.sort_unstable();
    pairs
}

/// Separating axis test: the interiors overlap unless some edge normal separates the
/// triangles' projections (touching within tolerance counts as separated).
pub fn interiors_overlap(a: [DVec2; 3], b: [DVec2; 3]) -> bool {
    let size = a
        .iter()
        .chain(&b)
        .fold(0.0f64, |m, p| m.max((*p - a[0]).abs().max_element()));
    let tolerance = TOUCH_TOLERANCE * size.max(1e-300);
    for triangle in [&a, &b] {
        for k in 0..3 {
            let edge = triangle[(k + 1) % 3] - triangle[k];
            let length = edge.length();
            if length == 0.0 {
                continue;
            }
            let axis = edge.perp() / length;
            let project = |t: &[DVec2; 3]| {
                t.iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                        let d = axis.dot(*p);
                        (lo.min(d), hi.max(d))
                    })
            };
            let (a_lo, a_hi) = project(&a);
            let (b_lo, b_hi) = project(&b);
            if a_hi <= b_lo + tolerance || b_hi <= a_lo + tolerance {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(points: [(f64, f64); 3]) -> [DVec2; 3] {
        points.map(|(x, y)| DVec2::new(x, y))
    }

    #[test]
    fn touching_is_not_overlapping() {
        let a = t([(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]);
        let shares_edge = t([(1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
        let shares_vertex = t([(1.0, 0.0), (2.0, 0.0), (2.0, 1.0)]);
        let crossing = t([(0.2, 0.2), (1.0, 1.0), (0.1, 0.9)]);
        let inside = t([(0.1, 0.1), (0.3, 0.1), (0.1, 0.3)]);
        assert!(!interiors_overlap(a, shares_edge));
        assert!(!interiors_overlap(a, shares_vertex));
        assert!(interiors_overlap(a, crossing));
        assert!(interiors_overlap(a, inside));
        assert!(interiors_overlap(inside, a));
    }

    #[test]
    fn grid_finds_exactly_the_overlapping_pairs() {
        // A 20 × 20 grid of two-triangle squares, plus one triangle laid across squares 0 and 1.
        let n = 20;
        let mut corner_uvs = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let (x, y) = (i as f64, j as f64);
                corner_uvs.extend(t([(x, y), (x + 1.0, y), (x + 1.0, y + 1.0)]));
                corner_uvs.extend(t([(x, y), (x + 1.0, y + 1.0), (x, y + 1.0)]));
            }
        }
        corner_uvs.extend(t([(0.5, 0.1), (1.5, 0.1), (1.0, 0.3)]));
        let faces = corner_uvs.len() / 3;
        let mesh = TriMesh::new(vec![glam::DVec3::ZERO; 3], vec![[0, 1, 2]; faces]);
        let layout = UvLayout {
            corner_uvs,
            face_chart: vec![0; faces],
            chart_count: 1,
        };
        let pairs = overlapping_pairs(&mesh, &layout);
        let extra = (faces - 1) as u32;
        // The sliver lies in the lower triangle of square 0 (face 0) and crosses both triangles
        // of square 1 (faces 2 and 3), whose shared diagonal it straddles.
        assert_eq!(pairs, vec![(0, extra), (2, extra), (3, extra)]);
    }
}
