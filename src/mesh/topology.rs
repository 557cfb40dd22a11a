//! Topology of a triangle mesh, built once: unique edges, edge→faces, vertex→faces, ordered
//! boundary loops, connected components with their Euler characteristic and genus.
//!
//! Everything is built by sorting, never by hashing, so ids and orders are the same on every run.
//! Non-manifold input is represented faithfully (an edge may have three or more faces); the
//! validation module reports it.

use super::TriMesh;

/// Index of a unique (undirected) edge in [`Topology::edges`].
pub type EdgeId = u32;

/// Marks a triangle side that is not an edge because the face repeats a vertex.
pub const NO_EDGE: EdgeId = u32::MAX;

/// Counts for one connected component (faces connected through shared edges).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct ComponentInfo {
    pub faces: usize,
    pub vertices: usize,
    pub edges: usize,
    pub boundary_loops: usize,
    /// χ = V − E + F of the component.
    pub euler_characteristic: i64,
    /// From χ = 2 − 2g − b; `None` when that gives no whole, non-negative number (non-manifold
    /// or non-orientable input).
    pub genus: Option<i64>,
}

impl ComponentInfo {
    /// A topological disk: one boundary loop, Euler characteristic 1.
    pub fn is_disk(&self) -> bool {
        self.boundary_loops == 1 && self.euler_characteristic == 1
    }

    /// Why this component is not a disk, in words for an error message.
    pub fn why_not_disk(&self) -> Option<String> {
        if self.is_disk() {
            return None;
        }
        let genus = self.genus.unwrap_or(0);
        Some(match (self.boundary_loops, genus) {
            (0, 0) => "it is closed (a sphere-like surface with no boundary)".to_string(),
            (0, g) => format!("it is closed and has genus {g}"),
            (1, g) if g > 0 => format!("it has genus {g}"),
            (b, 0) => format!("it has {b} boundary loops (holes)"),
            (b, g) => format!("it has genus {g} and {b} boundary loops"),
        })
    }
}

/// Adjacency of a [`TriMesh`]. Lists per element are stored compressed (offsets + values).
#[derive(Clone, Debug)]
pub struct Topology {
    /// Unique edges as vertex pairs with the smaller index first, sorted.
    pub edges: Vec<[u32; 2]>,
    /// For each face, the edge of side `i` (from corner `i` to corner `i + 1`), or [`NO_EDGE`].
    pub face_edges: Vec<[EdgeId; 3]>,
    edge_face_offsets: Vec<u32>,
    edge_face_list: Vec<u32>,
    vertex_face_offsets: Vec<u32>,
    vertex_face_list: Vec<u32>,
    /// Boundary loops as vertex sequences, each in the direction the faces traverse it.
    pub boundary_loops: Vec<Vec<u32>>,
    /// Component of each boundary loop.
    pub boundary_loop_component: Vec<u32>,
    /// Component of each face.
    pub face_component: Vec<u32>,
    pub components: Vec<ComponentInfo>,
}

impl Topology {
    /// Builds the topology of `mesh`. Linear in the mesh size apart from one sort of the
    /// half-edges.
    pub fn build(mesh: &TriMesh) -> Self {
        let vertex_count = mesh.vertex_count();
        let face_count = mesh.face_count();

        let sides = sorted_sides(mesh, vertex_count);

        let mut edges = Vec::new();
        let mut face_edges = vec![[NO_EDGE; 3]; face_count];
        let mut edge_face_offsets = vec![0u32];
        let mut edge_face_list = Vec::with_capacity(sides.len());
        for group in sides.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)) {
            let edge = edges.len() as EdgeId;
            edges.push([group[0].0, group[0].1]);
            let group_start = edge_face_list.len();
            for &(_, _, face, corner) in group {
                face_edges[face as usize][corner as usize] = edge;
                // Sides are sorted by face, so a face using the edge twice is listed once.
                if edge_face_list.len() == group_start || edge_face_list.last() != Some(&face) {
                    edge_face_list.push(face);
                }
            }
            edge_face_offsets.push(edge_face_list.len() as u32);
        }

        let (vertex_face_offsets, vertex_face_list) = vertex_faces(mesh, vertex_count);

        let mut topology = Topology {
            edges,
            face_edges,
            edge_face_offsets,
            edge_face_list,
            vertex_face_offsets,
            vertex_face_list,
            boundary_loops: Vec::new(),
            boundary_loop_component: Vec::new(),
            face_component: Vec::new(),
            components: Vec::new(),
        };
        topology.face_component = topology.label_components(face_count);
        let (loops, loop_faces) = topology.trace_boundary_loops(mesh);
        topology.boundary_loop_component = loop_faces
            .iter()
            .map(|&f| topology.face_component[f as usize])
            .collect();
        topology.boundary_loops = loops;
        topology.components = topology.count_components(mesh);
        topology
    }

    /// The faces that contain edge `edge` (one on the boundary, two inside, more if non-manifold).
    pub fn edge_faces(&self, edge: EdgeId) -> &[u32] {
        let e = edge as usize;
        &self.edge_face_list
            [self.edge_face_offsets[e] as usize..self.edge_face_offsets[e + 1] as usize]
    }

    /// The faces that use vertex `vertex`, in increasing order.
    pub fn vertex_faces(&self, vertex: u32) -> &[u32] {
        let v = vertex as usize;
        &self.vertex_face_list
            [self.vertex_face_offsets[v] as usize..self.vertex_face_offsets[v + 1] as usize]
    }

    pub fn is_boundary_edge(&self, edge: EdgeId) -> bool {
        self.edge_faces(edge).len() == 1
    }

    /// The edge between two vertices, if there is one (binary search in the sorted edge list).
    pub fn find_edge(&self, a: u32, b: u32) -> Option<EdgeId> {
        let key = [a.min(b), a.max(b)];
        self.edges.binary_search(&key).ok().map(|e| e as EdgeId)
    }

    /// Euler characteristic of the whole mesh, χ = V − E + F over referenced vertices.
    pub fn euler_characteristic(&self) -> i64 {
        self.components.iter().map(|c| c.euler_characteristic).sum()
    }

    /// Sum of the genus of the components for which it is defined.
    pub fn genus(&self) -> i64 {
        self.components.iter().filter_map(|c| c.genus).sum()
    }

    fn label_components(&self, face_count: usize) -> Vec<u32> {
        let mut parent: Vec<u32> = (0..face_count as u32).collect();
        for edge in 0..self.edges.len() {
            let faces = self.edge_faces(edge as EdgeId);
            for pair in faces.windows(2) {
                union(&mut parent, pair[0], pair[1]);
            }
        }
        // Number components by their smallest face so that ids follow the file's order.
        relabel(&mut parent).0
    }

    /// Follows boundary half-edges (sides of edges with exactly one face) into closed loops.
    ///
    /// From a half-edge `a → b`, the next one starts at `b`; at a vertex with several boundary
    /// half-edges leaving it (a bow-tie), the walk turns around `b` through the faces of the
    /// same fan so that each loop stays on one side of the pinch.
    /// Returns the loops and, for each, a face along it.
    fn trace_boundary_loops(&self, mesh: &TriMesh) -> (Vec<Vec<u32>>, Vec<u32>) {
        // Boundary half-edges as (from, to, face, corner), sorted by `from`.
        let mut half_edges: Vec<(u32, u32, u32, u8)> = Vec::new();
        for (face, edges) in self.face_edges.iter().enumerate() {
            for corner in 0..3 {
                let edge = edges[corner];
                if edge != NO_EDGE && self.is_boundary_edge(edge) {
                    let tri = mesh.triangles[face];
                    half_edges.push((
                        tri[corner],
                        tri[(corner + 1) % 3],
                        face as u32,
                        corner as u8,
                    ));
                }
            }
        }
        half_edges.sort_unstable();
        let mut used = vec![false; half_edges.len()];
        let first_from = |v: u32, list: &[(u32, u32, u32, u8)]| list.partition_point(|h| h.0 < v);

        let mut loops = Vec::new();
        let mut loop_faces = Vec::new();
        for start in 0..half_edges.len() {
            if used[start] {
                continue;
            }
            let mut current = start;
            let mut vertices = Vec::new();
            loop {
                used[current] = true;
                let (from, to, face, corner) = half_edges[current];
                vertices.push(from);
                let next = self
                    .next_boundary_side_in_fan(mesh, face, corner, to)
                    .and_then(|(f, c)| {
                        let lo = first_from(to, &half_edges);
                        (lo..half_edges.len())
                            .take_while(|&i| half_edges[i].0 == to)
                            .find(|&i| half_edges[i].2 == f && half_edges[i].3 == c && !used[i])
                    })
                    .or_else(|| {
                        let lo = first_from(to, &half_edges);
                        (lo..half_edges.len())
                            .take_while(|&i| half_edges[i].0 == to)
                            .find(|&i| !used[i])
                    });
                match next {
                    Some(n) => current = n,
                    None => break,
                }
            }
            loops.push(vertices);
            loop_faces.push(half_edges[start].2);
        }
        (loops, loop_faces)
    }

    /// Starting from boundary side (`face`, `corner`) that ends at `pivot`, rotates around
    /// `pivot` through manifold interior edges until it reaches the next boundary side leaving
    /// `pivot`. Returns `None` where the fan is not manifold.
    fn next_boundary_side_in_fan(
        &self,
        mesh: &TriMesh,
        face: u32,
        corner: u8,
        pivot: u32,
    ) -> Option<(u32, u8)> {
        let mut face = face;
        let mut side = (corner + 1) % 3; // the side of `face` that leaves `pivot`
        for _ in 0..self.vertex_faces(pivot).len() + 1 {
            debug_assert_eq!(mesh.triangles[face as usize][side as usize], pivot);
            let edge = self.face_edges[face as usize][side as usize];
            if edge == NO_EDGE {
                return None;
            }
            let faces = self.edge_faces(edge);
            match faces.len() {
                1 => return Some((face, side)),
                2 => {
                    let other = if faces[0] == face { faces[1] } else { faces[0] };
                    // In the neighbour, the side that enters `pivot` shares this edge; the side
                    // after it leaves `pivot` again.
                    let tri = mesh.triangles[other as usize];
                    let at = tri.iter().position(|&v| v == pivot)? as u8;
                    face = other;
                    side = at;
                    // `side` leaves pivot; if the neighbour is consistently oriented the shared
                    // edge is the side entering pivot, so step to the leaving one.
                    let entering = (at + 2) % 3;
                    if self.face_edges[other as usize][entering as usize] != edge {
                        return None; // inconsistent orientation: give up on the fan walk
                    }
                }
                _ => return None,
            }
        }
        None
    }

    fn count_components(&self, mesh: &TriMesh) -> Vec<ComponentInfo> {
        let count = self
            .face_component
            .iter()
            .max()
            .map_or(0, |&m| m as usize + 1);
        let mut faces = vec![0usize; count];
        let mut vertices = vec![0usize; count];
        let mut edges = vec![0usize; count];
        let mut loops = vec![0usize; count];
        for &c in &self.face_component {
            faces[c as usize] += 1;
        }
        for v in 0..mesh.vertex_count() as u32 {
            // A vertex whose faces lie in several components (a bow-tie joining two pieces that
            // share no edge) counts once in each; an unreferenced vertex counts in none.
            let mut seen: Vec<u32> = self
                .vertex_faces(v)
                .iter()
                .map(|&f| self.face_component[f as usize])
                .collect();
            seen.sort_unstable();
            seen.dedup();
            for c in seen {
                vertices[c as usize] += 1;
            }
        }
        for e in 0..self.edges.len() {
            let face = self.edge_faces(e as EdgeId)[0];
            edges[self.face_component[face as usize] as usize] += 1;
        }
        for &c in &self.boundary_loop_component {
            loops[c as usize] += 1;
        }
        (0..count)
            .map(|c| {
                let chi = vertices[c] as i64 - edges[c] as i64 + faces[c] as i64;
                let twice_genus = 2 - chi - loops[c] as i64;
                let genus = (twice_genus >= 0 && twice_genus % 2 == 0).then_some(twice_genus / 2);
                ComponentInfo {
                    faces: faces[c],
                    vertices: vertices[c],
                    edges: edges[c],
                    boundary_loops: loops[c],
                    euler_characteristic: chi,
                    genus,
                }
            })
            .collect()
    }
}

/// Every side of every face as (smaller vertex, larger vertex, face, corner), in the order of
/// that tuple, so that the sides of one edge are adjacent. A counting sort by the smaller
/// vertex, then a stable sort of each (short) bucket by the larger one: several times faster
/// than sorting all 3F tuples, and every chart of a segmentation round builds a topology.
pub(crate) fn sorted_sides(mesh: &TriMesh, vertex_count: usize) -> Vec<(u32, u32, u32, u8)> {
    let side = |tri: [u32; 3], corner: usize| (tri[corner], tri[(corner + 1) % 3]);
    let mut start = vec![0u32; vertex_count + 1];
    for tri in &mesh.triangles {
        for corner in 0..3 {
            let (a, b) = side(*tri, corner);
            if a != b {
                start[a.min(b) as usize + 1] += 1;
            }
        }
    }
    for v in 0..vertex_count {
        start[v + 1] += start[v];
    }
    let mut next = start.clone();
    let mut sides = vec![(0u32, 0u32, 0u32, 0u8); start[vertex_count] as usize];
    // Faces and corners in increasing order: each bucket comes out sorted by (face, corner).
    for (face, tri) in mesh.triangles.iter().enumerate() {
        for corner in 0..3 {
            let (a, b) = side(*tri, corner);
            if a != b {
                let low = a.min(b) as usize;
                sides[next[low] as usize] = (a.min(b), a.max(b), face as u32, corner as u8);
                next[low] += 1;
            }
        }
    }
    for v in 0..vertex_count {
        sides[start[v] as usize..start[v + 1] as usize].sort_by_key(|side| side.1);
    }
    sides
}

fn vertex_faces(mesh: &TriMesh, vertex_count: usize) -> (Vec<u32>, Vec<u32>) {
    let mut offsets = vec![0u32; vertex_count + 1];
    for tri in &mesh.triangles {
        for (i, &v) in tri.iter().enumerate() {
            // A face repeating a vertex is listed once for it.
            if !tri[..i].contains(&v) {
                offsets[v as usize + 1] += 1;
            }
        }
    }
    for v in 0..vertex_count {
        offsets[v + 1] += offsets[v];
    }
    let mut fill = offsets.clone();
    let mut list = vec![0u32; offsets[vertex_count] as usize];
    for (face, tri) in mesh.triangles.iter().enumerate() {
        for (i, &v) in tri.iter().enumerate() {
            if !tri[..i].contains(&v) {
                list[fill[v as usize] as usize] = face as u32;
                fill[v as usize] += 1;
            }
        }
    }
    (offsets, list)
}

/// Numbers union-find sets 0, 1, … in order of their first element; returns labels and count.
pub(crate) fn relabel(parent: &mut [u32]) -> (Vec<u32>, usize) {
    let mut label = vec![u32::MAX; parent.len()];
    let mut next = 0u32;
    let mut result = vec![0; parent.len()];
    for i in 0..parent.len() {
        let root = find(parent, i as u32) as usize;
        if label[root] == u32::MAX {
            label[root] = next;
            next += 1;
        }
        result[i] = label[root];
    }
    (result, next as usize)
}

pub(crate) fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        parent[x as usize] = parent[parent[x as usize] as usize];
        x = parent[x as usize];
    }
    x
}

pub(crate) fn union(parent: &mut [u32], a: u32, b: u32) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        // The smaller root wins, which keeps labels independent of union order.
        let (lo, hi) = (ra.min(rb), ra.max(rb));
        parent[hi as usize] = lo;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn grid(n: usize) -> TriMesh {
        let mut positions = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                positions.push(DVec3::new(i as f64, j as f64, 0.0));
            }
        }
        let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
        let mut triangles = Vec::new();
        for j in 0..n {
            for i in 0..n {
                triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        TriMesh::new(positions, triangles)
    }

    fn tetrahedron() -> TriMesh {
        TriMesh::new(
            vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
            vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]],
        )
    }

    #[test]
    fn grid_is_a_disk_with_one_ordered_boundary_loop() {
        let mesh = grid(4);
        let topo = Topology::build(&mesh);
        assert_eq!(topo.edges.len(), 4 * 5 * 2 + 16);
        assert_eq!(topo.components.len(), 1);
        assert!(topo.components[0].is_disk());
        assert_eq!(topo.boundary_loops.len(), 1);
        let lp = &topo.boundary_loops[0];
        assert_eq!(lp.len(), 16);
        // Consecutive loop vertices share a boundary edge.
        for i in 0..lp.len() {
            let e = topo.find_edge(lp[i], lp[(i + 1) % lp.len()]).unwrap();
            assert!(topo.is_boundary_edge(e));
        }
    }

    #[test]
    fn closed_tetrahedron_is_genus_zero() {
        let topo = Topology::build(&tetrahedron());
        assert_eq!(topo.euler_characteristic(), 2);
        assert_eq!(topo.components[0].genus, Some(0));
        assert!(topo.boundary_loops.is_empty());
    }

    #[test]
    fn two_pieces_are_two_components() {
        let mut mesh = grid(1);
        let offset = mesh.positions.len() as u32;
        let extra: Vec<_> = mesh.positions.iter().map(|p| *p + DVec3::Z * 5.0).collect();
        mesh.positions.extend(extra);
        let tris: Vec<_> = mesh
            .triangles
            .iter()
            .map(|t| t.map(|v| v + offset))
            .collect();
        mesh.triangles.extend(tris);
        let topo = Topology::build(&mesh);
        assert_eq!(topo.components.len(), 2);
        assert_eq!(topo.boundary_loops.len(), 2);
        assert_eq!(topo.boundary_loop_component, vec![0, 1]);
    }
}
