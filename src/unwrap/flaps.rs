//! Zero-area flaps: vertices that lie on no triangle with area, and how a chart is solved
//! around them.
//!
//! A vertex whose every triangle has no area (collinear or collapsed corners, as scans and
//! exporters leave behind) has nothing in any method's energy to place it: its rows of the
//! LSCM or ARAP system are zero, so the factorization fails, and a segmentation that splits it
//! off leaves a chart with no area at all. Such a triangle has no surface to map either, so a
//! sound answer exists: solve the chart without the triangles at those vertices, then put each
//! vertex where its triangle's own geometry says, on the line through two placed corners at
//! the same fraction as in 3D (the UV triangle is as degenerate as the surface one). With no
//! two placed corners, a vertex takes a placed neighbour's UV.
//!
//! A chart with no area at all (such triangles split off on their own, or hanging from the
//! mesh at one vertex) has no method's answer, but the same sound one: [`laid_on_a_line`]
//! puts its vertices on the line their 3D positions nearly lie on, at their 3D distances.

use glam::DVec2;

use crate::mesh::{Topology, TriMesh};

/// Relative to its longest edge squared, below this a triangle has no area (as in
/// `mesh::validation`).
const NO_AREA: f64 = 1e-12;

/// A chart with its flaps taken off.
pub struct WithoutFlaps {
    pub mesh: TriMesh,
    pub topology: Topology,
    /// For each vertex of the chart, its number in `mesh`, or `u32::MAX` for a flap vertex.
    pub kept: Vec<u32>,
    /// The chart's triangles that were taken off.
    flaps: Vec<[u32; 3]>,
}

pub(super) fn has_no_area(mesh: &TriMesh, f: usize) -> bool {
    let (twice_area, longest) = mesh.twice_area_and_longest_squared(f);
    // Written so that a NaN (non-finite corners) counts as no area.
    let has_area = twice_area > 2.0 * NO_AREA * longest;
    !has_area
}

/// `mesh` without the triangles at vertices that lie on no triangle with area, when it has
/// such vertices and what remains is one disk; `None` otherwise (nothing to take off, or
/// taking it off would leave something that is not a disk).
pub fn without_flaps(mesh: &TriMesh) -> Option<WithoutFlaps> {
    let n = mesh.vertex_count();
    let mut used = vec![false; n];
    mesh.triangles
        .iter()
        .flatten()
        .for_each(|&v| used[v as usize] = true);
    // A chart uses all its vertices; anything else is not this function's to fix.
    if used.contains(&false) {
        return None;
    }
    let mut on_area = vec![false; n];
    let no_area: Vec<bool> = (0..mesh.face_count())
        .map(|f| has_no_area(mesh, f))
        .collect();
    for (tri, &none) in mesh.triangles.iter().zip(&no_area) {
        if !none {
            tri.iter().for_each(|&v| on_area[v as usize] = true);
        }
    }
    if on_area.iter().all(|&on| on) || !on_area.contains(&true) {
        return None;
    }
    let (flaps, rest): (Vec<[u32; 3]>, Vec<[u32; 3]>) = mesh
        .triangles
        .iter()
        .partition(|tri| tri.iter().any(|&v| !on_area[v as usize]));
    let mut kept = vec![u32::MAX; n];
    let mut positions = Vec::new();
    for v in 0..n {
        if on_area[v] {
            kept[v] = positions.len() as u32;
            positions.push(mesh.positions[v]);
        }
    }
    let triangles = rest
        .iter()
        .map(|tri| tri.map(|v| kept[v as usize]))
        .collect();
    let reduced = TriMesh::new(positions, triangles);
    let topology = Topology::build(&reduced);
    let one_disk = topology.components.len() == 1 && topology.components[0].is_disk();
    one_disk.then_some(WithoutFlaps {
        mesh: reduced,
        topology,
        kept,
        flaps,
    })
}

impl WithoutFlaps {
    /// The UVs of every vertex of the chart (`mesh`), from the UVs of the kept ones.
    pub fn expand(&self, mesh: &TriMesh, kept_uvs: &[DVec2]) -> Vec<DVec2> {
        let mut uvs: Vec<Option<DVec2>> = self
            .kept
            .iter()
            .map(|&k| (k != u32::MAX).then(|| kept_uvs[k as usize]))
            .collect();
        // Flaps can hang off flaps: place what two placed corners allow, until nothing moves.
        loop {
            let mut placed_any = false;
            for tri in &self.flaps {
                let placed: Vec<u32> = tri
                    .iter()
                    .copied()
                    .filter(|&v| uvs[v as usize].is_some())
                    .collect();
                let [Some(&a), Some(&b)] = [placed.first(), placed.get(1)] else {
                    continue;
                };
                for &c in tri {
                    if uvs[c as usize].is_none() {
                        uvs[c as usize] = Some(along(mesh, &uvs, a, b, c));
                        placed_any = true;
                    }
                }
            }
            if !placed_any {
                break;
            }
        }
        // What is left touches one placed corner at most: it takes that corner's UV (a chart
        // is connected, so repeating this reaches every vertex).
        loop {
            let mut placed_any = false;
            for tri in &self.flaps {
                let Some(uv) = tri.iter().find_map(|&v| uvs[v as usize]) else {
                    continue;
                };
                for &c in tri {
                    if uvs[c as usize].is_none() {
                        uvs[c as usize] = Some(uv);
                        placed_any = true;
                    }
                }
            }
            if !placed_any {
                break;
            }
        }
        uvs.into_iter()
            .map(|uv| uv.unwrap_or(DVec2::ZERO))
            .collect()
    }
}

/// The UV of `c` on the line through the UVs of `a` and `b`, at the fraction of the way from
/// `a` to `b` that `c`'s position projects to (at `a` when `a` and `b` coincide in 3D).
fn along(mesh: &TriMesh, uvs: &[Option<DVec2>], a: u32, b: u32, c: u32) -> DVec2 {
    let (ua, ub) = (uvs[a as usize].unwrap(), uvs[b as usize].unwrap());
    let (pa, pb, pc) = (
        mesh.positions[a as usize],
        mesh.positions[b as usize],
        mesh.positions[c as usize],
    );
    let length_squared = (pb - pa).length_squared();
    if length_squared.is_nan() || length_squared <= 0.0 {
        return ua;
    }
    let t = (pc - pa).dot(pb - pa) / length_squared;
    ua + (ub - ua) * t
}

/// The UVs of a chart with no area: each vertex at its 3D position's distance along the line
/// through the chart's two farthest-apart vertices (found from vertex 0, then from the
/// farthest from it), so that the UV triangles are as degenerate as the 3D ones and no
/// longer. `None` when a position is not finite.
pub fn laid_on_a_line(mesh: &TriMesh) -> Option<Vec<DVec2>> {
    let positions = &mesh.positions;
    if !positions.iter().all(|p| p.is_finite()) {
        return None;
    }
    let first = *positions.first()?;
    let farthest_from = |from: glam::DVec3| {
        positions
            .iter()
            .copied()
            .max_by(|a, b| {
                a.distance_squared(from)
                    .total_cmp(&b.distance_squared(from))
            })
            .unwrap_or(from)
    };
    let start = farthest_from(first);
    let end = farthest_from(start);
    let direction = (end - start).normalize_or_zero();
    Some(
        positions
            .iter()
            .map(|&p| DVec2::new((p - start).dot(direction), 0.0))
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// A unit square and a collinear flap along its bottom edge, out to (2, 0).
    fn square_with_flap() -> TriMesh {
        TriMesh::new(
            vec![
                DVec3::ZERO,
                DVec3::X,
                DVec3::new(1.0, 1.0, 0.0),
                DVec3::Y,
                DVec3::new(2.0, 0.0, 0.0),
            ],
            vec![[0, 1, 2], [0, 2, 3], [0, 4, 1]],
        )
    }

    #[test]
    fn a_flap_vertex_is_placed_on_its_line_at_its_fraction() {
        let mesh = square_with_flap();
        let reduced = without_flaps(&mesh).expect("vertex 4 lies on no triangle with area");
        assert_eq!(reduced.mesh.face_count(), 2);
        assert_eq!(reduced.kept, vec![0, 1, 2, 3, u32::MAX]);
        let square_uvs = [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)].map(DVec2::from);
        let uvs = reduced.expand(&mesh, &square_uvs);
        assert_eq!(&uvs[..4], &square_uvs);
        // (2, 0) is twice as far from vertex 0 as vertex 1 is.
        assert_eq!(uvs[4], DVec2::new(4.0, 0.0));
    }

    #[test]
    fn nothing_is_taken_off_a_chart_without_flaps_or_without_area() {
        let mut square = square_with_flap();
        square.triangles.pop();
        square.positions.pop();
        assert!(without_flaps(&square).is_none());
        let collinear = TriMesh::new(
            vec![DVec3::ZERO, DVec3::X, DVec3::new(2.0, 0.0, 0.0)],
            vec![[0, 1, 2]],
        );
        assert!(without_flaps(&collinear).is_none());
    }

    #[test]
    fn a_chart_with_no_area_is_laid_on_its_line_at_its_distances() {
        // Collinear corners along (1, 2, 2) / 3, and one corner collapsed onto another.
        let along = |t: f64| DVec3::new(1.0, 2.0, 2.0) * (t / 3.0) + DVec3::new(5.0, -1.0, 0.5);
        let ts = [0.0, 1.5, 4.0, 1.5];
        let mesh = TriMesh::new(ts.map(along).to_vec(), vec![[0, 1, 2], [1, 3, 2]]);
        let uvs = laid_on_a_line(&mesh).unwrap();
        for i in 0..4 {
            assert_eq!(uvs[i].y, 0.0);
            for j in 0..4 {
                let (uv, surface) = ((uvs[i] - uvs[j]).length(), (ts[i] - ts[j]).abs());
                assert!(
                    (uv - surface).abs() < 1e-12,
                    "{i} {j}: {uv} against {surface}"
                );
            }
        }
        let mut nan = mesh.clone();
        nan.positions[2].x = f64::NAN;
        assert!(laid_on_a_line(&nan).is_none(), "a NaN is not laid anywhere");
    }
}
