//! Mapping a chart's boundary loop onto a convex shape, for the fixed-boundary methods.
//!
//! The loop is placed counter-clockwise (it follows the faces' orientation, so the map keeps
//! the surface's orientation), starting at the loop's first vertex on the positive u axis.

use glam::{DVec2, DVec3};

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoundaryShape {
    /// The unit-diameter circle centred at (0.5, 0.5).
    #[default]
    Circle,
    /// The unit square, with a boundary vertex at each corner.
    Square,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoundarySpacing {
    /// Equal steps per boundary vertex.
    Uniform,
    /// Steps proportional to the 3D length of the boundary edges.
    #[default]
    ArcLength,
}

impl crate::choice::Choice for BoundaryShape {
    const ALL: &'static [Self] = &[BoundaryShape::Circle, BoundaryShape::Square];
    const WHAT: &'static str = "boundary shape";
    fn name(self) -> &'static str {
        match self {
            BoundaryShape::Circle => "circle",
            BoundaryShape::Square => "square",
        }
    }
}
crate::choice_text!(BoundaryShape);

impl crate::choice::Choice for BoundarySpacing {
    const ALL: &'static [Self] = &[BoundarySpacing::Uniform, BoundarySpacing::ArcLength];
    const WHAT: &'static str = "boundary spacing";
    fn name(self) -> &'static str {
        match self {
            BoundarySpacing::Uniform => "uniform",
            BoundarySpacing::ArcLength => "arc-length",
        }
    }
}
crate::choice_text!(BoundarySpacing);

/// UVs for the vertices of `boundary_loop` (positions of the loop's vertices in 3D given).
pub fn map_boundary(
    loop_positions: &[DVec3],
    shape: BoundaryShape,
    spacing: BoundarySpacing,
) -> Vec<DVec2> {
    let n = loop_positions.len();
    // Cumulative parameter t in [0, 1) of each loop vertex.
    let steps: Vec<f64> = (0..n)
        .map(|i| match spacing {
            BoundarySpacing::Uniform => 1.0,
            BoundarySpacing::ArcLength => loop_positions[i]
                .distance(loop_positions[(i + 1) % n])
                .max(1e-300),
        })
        .collect();
    let total: f64 = steps.iter().sum();
    let mut t = Vec::with_capacity(n);
    let mut acc = 0.0;
    for step in &steps {
        t.push(acc / total);
        acc += step;
    }
    match shape {
        BoundaryShape::Circle => t
            .iter()
            .map(|&t| {
                let angle = std::f64::consts::TAU * t;
                DVec2::new(0.5 + 0.5 * angle.cos(), 0.5 + 0.5 * angle.sin())
            })
            .collect(),
        BoundaryShape::Square => square(&t),
    }
}

/// Places parameters on the unit square's perimeter, snapping the vertex nearest to each corner
/// onto it (so no triangle has its three vertices on one straight side next to a corner) and
/// spacing the others proportionally between the snapped ones.
fn square(t: &[f64]) -> Vec<DVec2> {
    let n = t.len();
    if n < 4 {
        return t.iter().map(|&t| perimeter_point(4.0 * t)).collect();
    }
    // Corner k goes to the vertex whose t is nearest k/4, keeping them in increasing order.
    let mut corners = [0usize; 4];
    for (k, corner) in corners.iter_mut().enumerate() {
        let target = k as f64 / 4.0;
        *corner = (0..n)
            .min_by(|&a, &b| (t[a] - target).abs().total_cmp(&(t[b] - target).abs()))
            .unwrap();
    }
    corners[0] = 0;
    for k in 1..4 {
        let lowest = corners[k - 1] + 1;
        let highest = n - (4 - k);
        corners[k] = corners[k].clamp(lowest, highest);
    }
    let mut uv = vec![DVec2::ZERO; n];
    for k in 0..4 {
        let (start, end) = (corners[k], if k == 3 { n } else { corners[k + 1] });
        let t_start = t[start];
        let t_end = if k == 3 { 1.0 } else { t[end] };
        for i in start..end {
            let local = (t[i] - t_start) / (t_end - t_start).max(1e-300);
            uv[i] = perimeter_point(k as f64 + local);
        }
    }
    uv
}

/// Point at perimeter parameter `s` in [0, 4): side k runs from corner k to corner k + 1,
/// counter-clockwise, starting at (0, 0).
fn perimeter_point(s: f64) -> DVec2 {
    let side = (s.floor() as i64).clamp(0, 3);
    let f = s - side as f64;
    match side {
        0 => DVec2::new(f, 0.0),
        1 => DVec2::new(1.0, f),
        2 => DVec2::new(1.0 - f, 1.0),
        _ => DVec2::new(0.0, 1.0 - f),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn polygon(n: usize) -> Vec<DVec3> {
        (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                DVec3::new(a.cos(), a.sin(), 0.0)
            })
            .collect()
    }

    #[test]
    fn circle_is_counter_clockwise_and_on_the_circle() {
        let uv = map_boundary(
            &polygon(12),
            BoundaryShape::Circle,
            BoundarySpacing::ArcLength,
        );
        let centre = DVec2::splat(0.5);
        assert!(uv.iter().all(|p| (p.distance(centre) - 0.5).abs() < 1e-12));
        let area: f64 = (0..12)
            .map(|i| uv[i].perp_dot(uv[(i + 1) % 12] - centre))
            .sum();
        assert!(area > 0.0);
    }

    #[test]
    fn square_snaps_corners_onto_vertices() {
        let uv = map_boundary(
            &polygon(10),
            BoundaryShape::Square,
            BoundarySpacing::Uniform,
        );
        for corner in [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y] {
            assert!(
                uv.iter().any(|p| p.distance(corner) < 1e-12),
                "{corner} missing: {uv:?}"
            );
        }
        // Every point on the perimeter.
        assert!(
            uv.iter()
                .all(|p| p.x.min(p.y).abs() < 1e-12 || (p.x.max(p.y) - 1.0).abs() < 1e-12)
        );
    }
}
