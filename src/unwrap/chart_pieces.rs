//! Cutting into charts piece by piece: a segmentation label by label (for the rounds of
//! `super::segmentation`), and a seam set region by region ([`cut_regions`]).
//!
//! A round of segmentation changes the labels of a few charts, and a seam edit the regions of
//! one or two. Cutting the whole mesh again
//! each round made every round cost the whole mesh (on a 1.4M-face mesh, 14 rounds took 80 s).
//! Here the faces of each label are cut on their own: extracted as a small mesh, split at the
//! edges that are non-manifold in the whole mesh (and, as `seams::cut` does, at bow-tie
//! vertices), and cut open where a piece is not a disk (`seams::cut_to_disk`). What comes out
//! depends on the label's faces only, so it is kept from round to round and built on all cores,
//! and a round's chart set is assembled from the pieces in time linear in the mesh.
//!
//! Numbering of the assembled cut mesh, as in `seams::cut`: the copy of a vertex that holds
//! the vertex's smallest face keeps the vertex's number (so a pin on a vertex finds the same
//! copy as with a global cut); the other copies are numbered after the original vertices, chart
//! by chart in chart order, each chart's in its own vertex order.

use super::UnwrapError;
use super::charts::{Chart, ChartSet, CutPieces, components_as_charts, seams_of_cut};
use crate::mesh::{CutVertexId, NO_EDGE, Topology, TriMesh, VertexId};
use crate::seams::cut::cut_along_seams;
use std::sync::Arc;

/// One chart of a label's faces, cut on its own.
#[derive(Clone)]
pub struct PieceChart {
    /// Faces in the whole mesh, vertices numbered within the chart; its cut-mesh vertices are
    /// set when a chart set is assembled.
    pub chart: Chart,
    /// The input vertex each chart vertex copies.
    pub input_vertex: Vec<u32>,
}

/// Cuts the faces `faces` (sorted) of `mesh` into disk charts, as a cut of the whole mesh along
/// the borders of `faces` and the edges `slits` (sorted edges of the whole mesh inside
/// `faces`: seams that do not separate it) would.
pub fn cut_piece(
    mesh: &TriMesh,
    topology: &Topology,
    faces: &[u32],
    slits: &[u32],
) -> Result<Vec<PieceChart>, UnwrapError> {
    // The label's faces as a mesh of their own, vertices numbered in input order.
    let Chart {
        vertices,
        mesh: piece,
        topology: piece_topology,
        ..
    } = Chart::extract(mesh, faces.to_vec());
    let vertices: Vec<u32> = vertices.iter().map(|v| v.0).collect();
    // An edge with two faces here may have more in the whole mesh, which always splits it.
    // The piece's faces keep their corners' order, so side `s` of piece face `k` is side `s`
    // of whole face `faces[k]`: each edge's whole-mesh id without a search.
    let mut split = vec![false; piece_topology.edges.len()];
    for (k, piece_edges) in piece_topology.face_edges.iter().enumerate() {
        let whole_edges = topology.face_edges[faces[k] as usize];
        for (&e, &whole) in piece_edges.iter().zip(&whole_edges) {
            if e != NO_EDGE && whole != NO_EDGE {
                split[e as usize] =
                    topology.edge_faces(whole).len() > 2 || slits.binary_search(&whole).is_ok();
            }
        }
    }
    // Most pieces are one disk with nothing to split. A disk has no bow-tie vertex either (a
    // vertex of k fans would leave χ = 1 + k − 1 > 1 once its fans were split apart, more than
    // a connected surface with a boundary can have), so cutting would change nothing. (Two
    // disks that touch at a vertex are cut: the copy it makes numbers that vertex last.)
    let one_disk = piece_topology.components.len() == 1 && piece_topology.components[0].is_disk();
    let cut = if one_disk && !split.contains(&true) {
        CutPieces {
            original_vertex: (0..piece.vertex_count() as u32).collect(),
            mesh: Arc::unwrap_or_clone(piece),
            topology: Arc::unwrap_or_clone(piece_topology),
        }
    } else {
        let first = cut_along_seams(&piece, &piece_topology, &split);
        let unchanged = first.mesh.vertex_count() == piece.vertex_count();
        CutPieces {
            topology: if unchanged {
                Arc::unwrap_or_clone(piece_topology)
            } else {
                Topology::build(&first.mesh)
            },
            mesh: first.mesh,
            original_vertex: first.original_vertex,
        }
    }
    .cut_to_disks();
    let charts = if cut.topology.components.len() == 1 && cut.topology.components[0].is_disk() {
        let identity = (0..cut.mesh.vertex_count() as u32)
            .map(CutVertexId)
            .collect();
        let chart = Chart::new(
            (0..faces.len() as u32).collect(),
            identity,
            cut.mesh,
            cut.topology,
        );
        vec![chart]
    } else {
        components_as_charts(&cut.mesh, &cut.topology)?
    };
    Ok(charts
        .into_iter()
        .map(|chart| {
            let input_vertex = chart
                .vertices
                .iter()
                .map(|&v| vertices[cut.original_vertex[v.index()] as usize])
                .collect();
            let whole_faces = chart.faces.iter().map(|&f| faces[f as usize]).collect();
            PieceChart {
                chart: Chart::new(whole_faces, chart.vertices, chart.mesh, chart.topology),
                input_vertex,
            }
        })
        .collect())
}

/// The chart set of `charts` (every face of `mesh` in exactly one), in order of their first
/// face, without its seams (see [`with_seams`]); also returns each chart's input vertices, to
/// keep the pieces for the next round.
pub fn assemble(
    mesh: &TriMesh,
    topology: &Topology,
    mut charts: Vec<PieceChart>,
    notes: Vec<String>,
) -> (ChartSet, Vec<Vec<u32>>) {
    charts.sort_by_key(|piece| piece.chart.faces[0]);
    let n = mesh.vertex_count();
    let mut original_vertex: Vec<u32> = (0..n as u32).collect();
    let mut triangles = mesh.triangles.clone();
    // The first face of each vertex, where its original number stays: read once in order (a
    // lookup in the topology per corner missed the cache at every one).
    let first_face: Vec<u32> = (0..n as u32)
        .map(|v| {
            topology
                .vertex_faces(v)
                .first()
                .copied()
                .unwrap_or(u32::MAX)
        })
        .collect();
    let mut assembled = Vec::with_capacity(charts.len());
    let mut inputs = Vec::with_capacity(charts.len());
    for PieceChart {
        chart,
        input_vertex,
    } in charts
    {
        let mut cut_vertex = vec![u32::MAX; input_vertex.len()];
        for (k, &f) in chart.faces.iter().enumerate() {
            for (corner, &v) in mesh.triangles[f as usize].iter().enumerate() {
                if first_face[v as usize] == f {
                    cut_vertex[chart.mesh.triangles[k][corner] as usize] = v;
                }
            }
        }
        for (copy, &v) in cut_vertex.iter_mut().zip(&input_vertex) {
            if *copy == u32::MAX {
                *copy = original_vertex.len() as u32;
                original_vertex.push(v);
            }
        }
        for (k, &f) in chart.faces.iter().enumerate() {
            triangles[f as usize] = chart.mesh.triangles[k].map(|v| cut_vertex[v as usize]);
        }
        let vertices = cut_vertex.into_iter().map(CutVertexId).collect();
        assembled.push(Chart::new(
            chart.faces,
            vertices,
            chart.mesh,
            chart.topology,
        ));
        inputs.push(input_vertex);
    }
    let positions = original_vertex
        .iter()
        .map(|&v| mesh.positions[v as usize])
        .collect();
    let chart_set = ChartSet {
        cut_mesh: TriMesh::new(positions, triangles),
        original_vertex: original_vertex.into_iter().map(VertexId).collect(),
        charts: assembled,
        // A pass over every edge: only the last round's are wanted, see `with_seams`.
        seam_edges: Vec::new(),
        seam_length: 0.0,
        notes,
    };
    (chart_set, inputs)
}

/// `chart_set` (from [`assemble`]) with its seams found.
pub fn with_seams(mesh: &TriMesh, topology: &Topology, mut chart_set: ChartSet) -> ChartSet {
    let (edges, length) = seams_of_cut(mesh, topology, &chart_set.cut_mesh, &chart_set.charts);
    chart_set.seam_edges = edges;
    chart_set.seam_length = length;
    chart_set
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::fixtures;
    use crate::unwrap::SeamChoice;
    use crate::unwrap::charts::{cut_into_charts, cut_whole, non_manifold_edges};

    /// `mesh` with every vertex moved a little at random, so that no two paths tie.
    fn jiggled(mut mesh: TriMesh, amount: f64) -> TriMesh {
        let mut state = 7;
        for p in &mut mesh.positions {
            p.x += amount * fixtures::noise(&mut state);
            p.y += amount * fixtures::noise(&mut state);
            p.z += amount * fixtures::noise(&mut state);
        }
        mesh
    }

    /// Cutting label by label gives what one cut of the whole mesh along the labels' borders
    /// gives: the same charts, seams and copies of each vertex, and the same copy keeps the
    /// vertex's number.
    fn assert_same_as_one_cut(mesh: &TriMesh, labels: &[u32]) {
        let topology = Topology::build(mesh);
        let borders: Vec<u32> = (0..topology.edges.len() as u32)
            .filter(|&e| {
                let faces = topology.edge_faces(e);
                faces.len() == 2 && labels[faces[0] as usize] != labels[faces[1] as usize]
            })
            .collect();
        let mut is_seam = vec![false; topology.edges.len()];
        for &e in &borders {
            is_seam[e as usize] = true;
        }
        for e in non_manifold_edges(&topology, &mut Vec::new()) {
            is_seam[e as usize] = true;
        }
        let whole = cut_whole(mesh, &topology, &is_seam);
        let mut faces_of = std::collections::BTreeMap::<u32, Vec<u32>>::new();
        for (f, &l) in labels.iter().enumerate() {
            faces_of.entry(l).or_default().push(f as u32);
        }
        let pieces: Vec<PieceChart> = faces_of
            .values()
            .flat_map(|faces| cut_piece(mesh, &topology, faces, &[]).unwrap())
            .collect();
        let (assembled, _) = assemble(mesh, &topology, pieces, Vec::new());
        let assembled = with_seams(mesh, &topology, assembled);
        assert_same_chart_sets(mesh, &assembled, &whole);
        // The same seams cut region by region, as `cut_into_charts` does.
        let regions = cut_into_charts(mesh, &topology, &SeamChoice::Edges { edges: borders }, &[]);
        assert_same_chart_sets(mesh, &regions.unwrap(), &whole);
    }

    /// Two cuts of `mesh` agree: the same charts, seams and copies of each vertex, and the
    /// same copy keeps the vertex's number.
    pub(crate) fn assert_same_chart_sets(mesh: &TriMesh, assembled: &ChartSet, whole: &ChartSet) {
        let chart_faces = |set: &ChartSet| {
            let mut faces: Vec<Vec<u32>> = set.charts.iter().map(|c| c.faces.clone()).collect();
            faces.sort();
            faces
        };
        assert_eq!(chart_faces(assembled), chart_faces(whole));
        assert_eq!(assembled.seam_edges, whole.seam_edges);
        assert_eq!(assembled.seam_length, whole.seam_length);
        assert_eq!(
            assembled.cut_mesh.vertex_count(),
            whole.cut_mesh.vertex_count()
        );
        // Corner by corner: the copies correspond one to one, and the kept copies match.
        let mut to_whole = vec![u32::MAX; assembled.cut_mesh.vertex_count()];
        for f in 0..mesh.face_count() {
            for k in 0..3 {
                let (a, w) = (
                    assembled.cut_mesh.triangles[f][k],
                    whole.cut_mesh.triangles[f][k],
                );
                let v = mesh.triangles[f][k];
                assert_eq!(assembled.original_vertex[a as usize].0, v);
                assert_eq!(a == v, w == v, "face {f} corner {k}: kept copies differ");
                assert!(to_whole[a as usize] == u32::MAX || to_whole[a as usize] == w);
                to_whole[a as usize] = w;
            }
        }
        let mut images = to_whole.clone();
        images.sort_unstable();
        images.dedup();
        assert_eq!(images.len(), to_whole.len(), "two copies became one");
        for chart in &assembled.charts {
            for (i, &v) in chart.vertices.iter().enumerate() {
                assert_eq!(chart.local_vertex(v).map(|c| c.index()), Some(i));
            }
        }
    }

    #[test]
    fn a_ring_of_faces_is_cut_open_as_a_whole_cut_would() {
        let n = 10;
        let mesh = fixtures::perturbed_planar(n, 3, 0.3);
        // Cells by their distance from the centre: a disk, a ring (an annulus) and the rest.
        let labels: Vec<u32> = (0..mesh.face_count())
            .map(|f| {
                let cell = f / 2;
                let (i, j) = ((cell % n) as i32 - 5, (cell / n) as i32 - 5);
                match i.abs().max(j.abs()) {
                    0..2 => 0,
                    2..4 => 1,
                    _ => 2,
                }
            })
            .collect();
        assert_same_as_one_cut(&mesh, &labels);
    }

    #[test]
    fn closed_and_higher_genus_labels_are_cut_as_a_whole_cut_would() {
        let mesh = jiggled(fixtures::genus(2, 7), 0.01);
        assert_same_as_one_cut(&mesh, &vec![0; mesh.face_count()]);
        // Top sheet, bottom sheet and walls: two disks with holes and the walls' rings.
        let third = mesh.face_count() / 3;
        let labels: Vec<u32> = (0..mesh.face_count()).map(|f| (f / third) as u32).collect();
        assert_same_as_one_cut(&mesh, &labels);
        let tetrahedron = fixtures::tetrahedron();
        assert_same_as_one_cut(&tetrahedron, &[0, 0, 0, 0]);
        assert_same_as_one_cut(&tetrahedron, &[0, 1, 0, 1]);
    }

    #[test]
    fn non_manifold_edges_and_bow_ties_split_as_a_whole_cut_would() {
        let fin = fixtures::non_manifold_fin();
        assert_same_as_one_cut(&fin, &[0, 0, 0]);
        assert_same_as_one_cut(&fin, &[0, 1, 0]);
        // Two triangles that share only vertex 0, in one label.
        let bow_tie = TriMesh::new(
            vec![
                glam::DVec3::ZERO,
                glam::DVec3::X,
                glam::DVec3::new(1.0, 1.0, 0.0),
                glam::DVec3::new(-1.0, 0.0, 0.0),
                glam::DVec3::new(-1.0, -1.0, 0.0),
            ],
            vec![[0, 1, 2], [0, 3, 4]],
        );
        assert_same_as_one_cut(&bow_tie, &[0, 0]);
    }
}
