//! Convex hull (Andrew's monotone chain) and the rotation to a point set's smallest-area
//! bounding box (rotating calipers).

use glam::DVec2;

/// The rotation (as a unit complex number) that gives `points` their smallest-area bounding box,
/// wider than tall. Rotating calipers: the best box has a side along a hull edge.
pub(super) fn minimal_box_rotation(points: &[DVec2]) -> DVec2 {
    let hull = convex_hull(points);
    if hull.len() < 3 {
        return DVec2::X;
    }
    let mut best = (f64::INFINITY, DVec2::X);
    for k in 0..hull.len() {
        let edge = hull[(k + 1) % hull.len()] - hull[k];
        if edge.length_squared() == 0.0 {
            continue;
        }
        let direction = edge.normalize();
        // Rotating by the conjugate of `direction` lays the edge along +u.
        let rotation = DVec2::new(direction.x, -direction.y);
        let (lo, hi) = hull
            .iter()
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
                let q = rotation.rotate(*p);
                (lo.min(q), hi.max(q))
            });
        let size = hi - lo;
        let area = size.x * size.y;
        if area < best.0 * (1.0 - 1e-12) {
            // Wider than tall: fewer, flatter rows on the horizon.
            let rotation = if size.y > size.x {
                rotation.rotate(DVec2::new(0.0, -1.0))
            } else {
                rotation
            };
            best = (area, rotation);
        }
    }
    best.1
}

/// The area of the convex hull of `points` (0 for fewer than three not on a line).
pub fn convex_hull_area(points: &[DVec2]) -> f64 {
    let hull = convex_hull(points);
    (0..hull.len())
        .map(|k| 0.5 * hull[k].perp_dot(hull[(k + 1) % hull.len()]))
        .sum::<f64>()
        .max(0.0)
}

/// Andrew's monotone chain; counter-clockwise, no collinear points.
pub(super) fn convex_hull(points: &[DVec2]) -> Vec<DVec2> {
    let mut sorted: Vec<DVec2> = points.to_vec();
    sorted.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    sorted.dedup();
    if sorted.len() < 3 {
        return sorted;
    }
    let mut hull: Vec<DVec2> = Vec::with_capacity(2 * sorted.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &DVec2>> = if pass == 0 {
            Box::new(sorted.iter())
        } else {
            Box::new(sorted.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && (hull[hull.len() - 1] - hull[hull.len() - 2]).perp_dot(p - hull[hull.len() - 2])
                    <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_a_square_with_inner_and_edge_points() {
        let points = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 1.0),
            DVec2::new(0.5, 0.5),
            DVec2::new(0.5, 0.0),
        ];
        let hull = convex_hull(&points);
        assert_eq!(hull.len(), 4, "{hull:?}");
        // Counter-clockwise: positive signed area.
        let area: f64 = (0..hull.len())
            .map(|k| 0.5 * hull[k].perp_dot(hull[(k + 1) % hull.len()]))
            .sum();
        assert!((area - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_turned_rectangle_is_turned_back_wider_than_tall() {
        // A 4 × 1 rectangle turned by 30°.
        let turn = DVec2::from_angle(30f64.to_radians());
        let corners = [(0.0, 0.0), (4.0, 0.0), (4.0, 1.0), (0.0, 1.0)];
        let points: Vec<DVec2> = corners
            .iter()
            .map(|&(x, y)| turn.rotate(DVec2::new(x, y)))
            .collect();
        let rotation = minimal_box_rotation(&points);
        let turned: Vec<DVec2> = points.iter().map(|p| rotation.rotate(*p)).collect();
        let lo = turned.iter().fold(DVec2::INFINITY, |m, p| m.min(*p));
        let hi = turned.iter().fold(DVec2::NEG_INFINITY, |m, p| m.max(*p));
        let size = hi - lo;
        assert!(
            (size.x - 4.0).abs() < 1e-9 && (size.y - 1.0).abs() < 1e-9,
            "{size}"
        );
    }

    #[test]
    fn degenerate_point_sets_keep_their_orientation() {
        assert_eq!(minimal_box_rotation(&[DVec2::ZERO, DVec2::X]), DVec2::X);
        assert_eq!(minimal_box_rotation(&[]), DVec2::X);
    }
}
