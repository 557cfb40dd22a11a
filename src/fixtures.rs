//! Meshes for tests and benches, handed out by the property they have: developable patches,
//! disks, closed surfaces, genus n, holes, non-manifold edges; and the public meshes in
//! `../shared/meshes/` beside the checkout.
//!
//! Everything is generated deterministically (the noise is a seeded xorshift), so a test that
//! uses a fixture sees the same mesh on every machine.

use std::path::PathBuf;

use glam::DVec3;

use crate::mesh::{Topology, TriMesh};

/// A grid of `n × n` squares over [0, 1]², each split in two along alternating diagonals,
/// mapped into 3D by `shape`: a disk.
pub fn grid(n: usize, shape: impl Fn(f64, f64) -> DVec3) -> TriMesh {
    let mut positions = Vec::with_capacity((n + 1) * (n + 1));
    for j in 0..=n {
        for i in 0..=n {
            positions.push(shape(i as f64 / n as f64, j as f64 / n as f64));
        }
    }
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut triangles = Vec::with_capacity(2 * n * n);
    for j in 0..n {
        for i in 0..n {
            triangles.extend(grid_cell(
                id(i, j),
                id(i + 1, j),
                id(i + 1, j + 1),
                id(i, j + 1),
                i + j,
            ));
        }
    }
    TriMesh::new(positions, triangles)
}

/// The two triangles of one grid cell (corners counter-clockwise), split along the diagonal
/// that alternates with `parity`.
fn grid_cell(a: u32, b: u32, c: u32, d: u32, parity: usize) -> [[u32; 3]; 2] {
    if parity.is_multiple_of(2) {
        [[a, b, c], [a, c, d]]
    } else {
        [[a, b, d], [b, c, d]]
    }
}

/// The unit square, flat: a disk that is its own isometric parametrization.
pub fn flat_square(n: usize) -> TriMesh {
    grid(n, |s, t| DVec3::new(s, t, 0.0))
}

/// The faces of the flat `n × n` grid over [0, 1]² whose centroid `inside` keeps, with the
/// vertices they use: a flat region of any outline (an L, a U, a ring), its own isometric
/// parametrization.
pub fn flat_region(n: usize, inside: impl Fn(f64, f64) -> bool) -> TriMesh {
    let square = flat_square(n);
    let mut index = vec![u32::MAX; square.vertex_count()];
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    for triangle in &square.triangles {
        let centroid = triangle
            .iter()
            .map(|&v| square.positions[v as usize])
            .sum::<DVec3>()
            / 3.0;
        if !inside(centroid.x, centroid.y) {
            continue;
        }
        triangles.push(triangle.map(|v| {
            if index[v as usize] == u32::MAX {
                index[v as usize] = positions.len() as u32;
                positions.push(square.positions[v as usize]);
            }
            index[v as usize]
        }));
    }
    TriMesh::new(positions, triangles)
}

/// Half a cylinder of radius 1, height 2: developable (flattens with every measure ideal).
pub fn cylinder_patch(n: usize) -> TriMesh {
    grid(n, |s, t| {
        let angle = std::f64::consts::PI * s;
        DVec3::new(angle.cos(), 2.0 * t, angle.sin())
    })
}

/// A patch of a cone (apex excluded): developable.
pub fn cone_patch(n: usize) -> TriMesh {
    grid(n, |s, t| {
        let angle = 1.5 * s;
        let r = 0.5 + t;
        DVec3::new(r * angle.cos(), r * angle.sin(), 0.8 * r)
    })
}

/// A cap of the unit sphere up to `polar_degrees` from the pole, as a grid over the disk in
/// polar coordinates (rings × sectors): curved, so no map flattens it without distortion.
pub fn sphere_cap(rings: usize, sectors: usize, polar_degrees: f64) -> TriMesh {
    let polar = polar_degrees.to_radians();
    let mut positions = vec![DVec3::Z];
    for r in 1..=rings {
        let theta = polar * r as f64 / rings as f64;
        for s in 0..sectors {
            let phi = std::f64::consts::TAU * s as f64 / sectors as f64;
            positions.push(DVec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            ));
        }
    }
    let ring = |r: usize, s: usize| (1 + (r - 1) * sectors + s % sectors) as u32;
    let mut triangles = Vec::new();
    for s in 0..sectors {
        triangles.push([0, ring(1, s), ring(1, s + 1)]);
    }
    for r in 1..rings {
        for s in 0..sectors {
            triangles.extend(grid_cell(
                ring(r, s),
                ring(r + 1, s),
                ring(r + 1, s + 1),
                ring(r, s + 1),
                r + s,
            ));
        }
    }
    TriMesh::new(positions, triangles)
}

/// The unit sphere as latitude rings between two pole vertices (`rings` bands, `sectors`
/// meridians): a closed genus-0 surface whose meridians are edge paths from pole to pole.
/// Vertex 0 is the north pole, the last the south pole; ring `r` (1 to `rings − 1`) holds
/// vertices `1 + (r − 1)·sectors + s`.
pub fn uv_sphere(rings: usize, sectors: usize) -> TriMesh {
    let mut positions = vec![DVec3::Z];
    for r in 1..rings {
        let theta = std::f64::consts::PI * r as f64 / rings as f64;
        for s in 0..sectors {
            let phi = std::f64::consts::TAU * s as f64 / sectors as f64;
            positions.push(DVec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            ));
        }
    }
    positions.push(-DVec3::Z);
    let south = (positions.len() - 1) as u32;
    let ring = |r: usize, s: usize| (1 + (r - 1) * sectors + s % sectors) as u32;
    let mut triangles = Vec::new();
    for s in 0..sectors {
        triangles.push([0, ring(1, s), ring(1, s + 1)]);
        triangles.push([south, ring(rings - 1, s + 1), ring(rings - 1, s)]);
    }
    for r in 1..rings - 1 {
        for s in 0..sectors {
            triangles.extend(grid_cell(
                ring(r, s),
                ring(r + 1, s),
                ring(r + 1, s + 1),
                ring(r, s + 1),
                r + s,
            ));
        }
    }
    TriMesh::new(positions, triangles)
}

/// A strip of a helicoid, `turns` times round its axis (radius 1 to 2, pitch `pitch` per
/// turn): flattened conformally it spans more than a full turn of the plane, so a locally
/// injective map overlaps itself.
pub fn helicoid_strip(n: usize, turns: f64, pitch: f64) -> TriMesh {
    grid(n, |s, t| {
        let angle = std::f64::consts::TAU * turns * s;
        let r = 1.0 + t;
        DVec3::new(r * angle.cos(), r * angle.sin(), pitch * turns * s)
    })
}

/// A deterministic pseudo-random number in [−0.5, 0.5) (xorshift64).
pub fn noise(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
}

/// The flat square with its interior vertices moved at random by up to `amount` of a cell (and
/// lifted a little out of the plane): a disk with a convex boundary and uneven triangles.
pub fn perturbed_planar(n: usize, seed: u64, amount: f64) -> TriMesh {
    let mut state = seed.max(1);
    let mut mesh = flat_square(n);
    for (k, p) in mesh.positions.iter_mut().enumerate() {
        let (i, j) = (k % (n + 1), k / (n + 1));
        if i > 0 && i < n && j > 0 && j < n {
            p.x += amount * noise(&mut state) / n as f64;
            p.y += amount * noise(&mut state) / n as f64;
            p.z = 0.3 * noise(&mut state) / n as f64;
        }
    }
    mesh
}

/// A strip of very obtuse triangles: cotan weights go negative on the long diagonals.
pub fn obtuse_strip() -> TriMesh {
    grid(8, |s, t| {
        DVec3::new(s * 8.0 + 0.45 * (t * 8.0).round() % 2.0, t * 0.6, 0.0)
    })
}

/// The smallest closed surface: a tetrahedron (genus 0).
pub fn tetrahedron() -> TriMesh {
    TriMesh::new(
        vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
        vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]],
    )
}

/// A flat square of `n × n` cells with `holes` square holes of one cell each, spread along its
/// middle row: a surface with `holes + 1` boundary loops. `n` must leave room (n ≥ 2·holes + 1).
pub fn square_with_holes(n: usize, holes: usize) -> TriMesh {
    let hole_cells = hole_cells(n, holes);
    let mut mesh = flat_square(n);
    let keep: Vec<[u32; 3]> = mesh
        .triangles
        .chunks_exact(2)
        .enumerate()
        .filter(|(cell, _)| !hole_cells.contains(cell))
        .flat_map(|(_, pair)| pair.iter().copied())
        .collect();
    mesh.triangles = keep;
    mesh
}

fn hole_cells(n: usize, holes: usize) -> Vec<usize> {
    assert!(
        n > 2 * holes,
        "a {n} × {n} grid has no room for {holes} holes"
    );
    let row = n / 2;
    (0..holes).map(|h| row * n + 1 + 2 * h).collect()
}

/// A closed surface of genus `genus`: the square with that many holes as a plate of some
/// thickness (a top and a bottom sheet, joined by a wall along every boundary loop).
pub fn genus(genus: usize, n: usize) -> TriMesh {
    let sheet = square_with_holes(n, genus);
    let topology = Topology::build(&sheet);
    let count = sheet.vertex_count() as u32;
    let lift = DVec3::new(0.0, 0.0, 0.1);
    let mut positions: Vec<DVec3> = sheet.positions.iter().map(|p| *p + lift).collect();
    positions.extend(sheet.positions.iter().map(|p| *p - lift));
    let under = |v: u32| v + count;
    let mut triangles = sheet.triangles.clone();
    for &[a, b, c] in &sheet.triangles {
        // The bottom sheet faces the other way, so the surface is consistently oriented.
        triangles.push([under(a), under(c), under(b)]);
    }
    // Boundary loops follow the faces' orientation: the top has u → v, so the wall has v → u.
    for lp in &topology.boundary_loops {
        for k in 0..lp.len() {
            let (u, v) = (lp[k], lp[(k + 1) % lp.len()]);
            triangles.push([v, u, under(u)]);
            triangles.push([v, under(u), under(v)]);
        }
    }
    TriMesh::new(positions, triangles)
}

/// Three triangles on one edge (a fin on a hinge): a non-manifold edge.
pub fn non_manifold_fin() -> TriMesh {
    TriMesh::new(
        vec![
            DVec3::ZERO,
            DVec3::X,
            DVec3::new(0.5, 1.0, 0.0),
            DVec3::new(0.5, -1.0, 0.0),
            DVec3::new(0.5, 0.0, 1.0),
        ],
        vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]],
    )
}

/// Every triangle split in four at its edges' midpoints (the midpoint of edge `e` is vertex
/// `n + e`), children grouped by kind: all first-corner children, then all second, third and
/// middle ones.
pub fn subdivided(mesh: &TriMesh) -> TriMesh {
    let topology = Topology::build(mesh);
    let n = mesh.vertex_count() as u32;
    let mut positions = mesh.positions.clone();
    positions.extend(
        topology
            .edges
            .iter()
            .map(|&[a, b]| (mesh.positions[a as usize] + mesh.positions[b as usize]) / 2.0),
    );
    let mid = |f: usize, side: usize| n + topology.face_edges[f][side];
    let mut triangles = Vec::with_capacity(4 * mesh.face_count());
    for child in 0..4 {
        for (f, &[p, q, r]) in mesh.triangles.iter().enumerate() {
            let (a, b, c) = (mid(f, 0), mid(f, 1), mid(f, 2));
            triangles.push(match child {
                0 => [p, a, c],
                1 => [a, q, b],
                2 => [c, b, r],
                _ => [a, b, c],
            });
        }
    }
    TriMesh::new(positions, triangles)
}

/// The path of a public mesh in `../shared/meshes/` beside the checkout; panics with where it
/// looked when it is missing.
pub fn shared_mesh_path(name: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/meshes")
        .join(name);
    assert!(
        path.exists(),
        "test mesh {} is missing: shared/ must sit beside the checkout",
        path.display()
    );
    path
}

/// Tutte's embedding on the circle with arc-length spacing: the injective start the
/// non-linear methods' tests and benches begin from.
pub fn tutte_circle(mesh: &TriMesh, topology: &Topology) -> Vec<glam::DVec2> {
    use crate::param::{BoundaryShape, BoundarySpacing, tutte};
    tutte(
        mesh,
        topology,
        BoundaryShape::Circle,
        BoundarySpacing::ArcLength,
    )
    .expect("the fixture is a disk")
    .uvs
}

/// [`tutte_circle`] moved to libigl's circle, radius 1 about the origin, so that a run compared
/// with libigl's starts where libigl's does (symmetric Dirichlet depends on the scale).
pub fn tutte_unit_circle(mesh: &TriMesh, topology: &Topology) -> Vec<glam::DVec2> {
    tutte_circle(mesh, topology)
        .iter()
        .map(|uv| 2.0 * (*uv - glam::DVec2::splat(0.5)))
        .collect()
}

/// A public mesh, loaded.
pub fn shared_mesh(name: &str) -> TriMesh {
    crate::io::load(&shared_mesh_path(name))
        .expect("the shared meshes load")
        .mesh
}

/// Armadillo (closed, genus 0) cut open along the path between two extremities: one disk of
/// 86k faces.
pub fn armadillo_cut() -> (TriMesh, Topology) {
    use crate::seams::{cut::cut_along_seams, cut_to_disk::extremity_path, paths::EdgeGraph};
    let mesh = shared_mesh("armadillo.obj");
    let topology = Topology::build(&mesh);
    let graph = EdgeGraph::new(&mesh, &topology);
    let mut is_seam = vec![false; topology.edges.len()];
    for e in extremity_path(&topology, &graph, 0) {
        is_seam[e as usize] = true;
    }
    let cut = cut_along_seams(&mesh, &topology, &is_seam).mesh;
    let cut_topology = Topology::build(&cut);
    assert!(
        cut_topology.components[0].is_disk(),
        "the cut armadillo is a disk"
    );
    (cut, cut_topology)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shape(mesh: &TriMesh) -> (usize, i64, usize) {
        let topology = Topology::build(mesh);
        let c = &topology.components[0];
        (
            topology.components.len(),
            c.euler_characteristic,
            c.boundary_loops,
        )
    }

    #[test]
    fn each_fixture_has_the_topology_it_is_named_for() {
        for disk in [
            flat_square(4),
            cylinder_patch(4),
            cone_patch(4),
            sphere_cap(4, 12, 60.0),
        ] {
            assert_eq!(shape(&disk), (1, 1, 1));
        }
        assert_eq!(shape(&tetrahedron()), (1, 2, 0));
        assert_eq!(shape(&square_with_holes(7, 3)), (1, 1 - 3, 4));
        for g in 0..4 {
            // χ = 2 − 2g, closed.
            assert_eq!(shape(&genus(g, 9)), (1, 2 - 2 * g as i64, 0), "genus {g}");
        }
        let fin = non_manifold_fin();
        let topology = Topology::build(&fin);
        assert!((0..topology.edges.len() as u32).any(|e| topology.edge_faces(e).len() == 3));
    }

    #[test]
    fn noise_is_deterministic() {
        assert_eq!(
            perturbed_planar(6, 7, 0.5).positions,
            perturbed_planar(6, 7, 0.5).positions
        );
    }
}
