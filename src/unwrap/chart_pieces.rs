//! Cutting a segmentation into charts label by label, for the rounds of `super::segmentation`.
//!
//! A round of segmentation changes the labels of a few charts. Cutting the whole mesh again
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
use crate::mesh::{CutVertexId, Topology, TriMesh, VertexId};
use crate::seams::cut::cut_along_seams;

/// One chart of a label's faces, cut on its own.
pub struct PieceChart {
    /// Faces in the whole mesh, vertices numbered within the chart; its cut-mesh vertices are
    /// set when a chart set is assembled.
    pub chart: Chart,
    /// The input vertex each chart vertex copies.
    pub input_vertex: Vec<u32>,
}

/// Cuts the faces `faces` (sorted) of `mesh` into disk charts, as a cut of the whole mesh along
/// the borders of `faces` would.
pub fn cut_piece(
    mesh: &TriMesh,
    topology: &Topology,
    faces: &[u32],
) -> Result<Vec<PieceChart>, UnwrapError> {
    let mut vertices: Vec<u32> = faces
        .iter()
        .flat_map(|&f| mesh.triangles[f as usize])
        .collect();
    vertices.sort_unstable();
    vertices.dedup();
    let local = |v: u32| vertices.binary_search(&v).unwrap() as u32;
    let piece = TriMesh::new(
        vertices
            .iter()
            .map(|&v| mesh.positions[v as usize])
            .collect(),
        faces
            .iter()
            .map(|&f| mesh.triangles[f as usize].map(local))
            .collect(),
    );
    let piece_topology = Topology::build(&piece);
    // An edge with two faces here may have more in the whole mesh, which always splits it.
    let split: Vec<bool> = piece_topology
        .edges
        .iter()
        .map(|&[a, b]| {
            let edge = topology.find_edge(vertices[a as usize], vertices[b as usize]);
            edge.is_some_and(|e| topology.edge_faces(e).len() > 2)
        })
        .collect();
    let first = cut_along_seams(&piece, &piece_topology, &split);
    // Most pieces are a disk already: then nothing was split, and the piece is the chart.
    let unchanged = first.mesh.vertex_count() == piece.vertex_count();
    let cut = CutPieces {
        topology: if unchanged {
            piece_topology
        } else {
            Topology::build(&first.mesh)
        },
        mesh: first.mesh,
        original_vertex: first.original_vertex,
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
/// face; also returns each chart's input vertices, to keep the pieces for the next round.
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
                if topology.vertex_faces(v).first() == Some(&f) {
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
    let cut_mesh = TriMesh::new(positions, triangles);
    let (seam_edges, seam_length) = seams_of_cut(mesh, topology, &cut_mesh, &assembled);
    let chart_set = ChartSet {
        cut_mesh,
        original_vertex: original_vertex.into_iter().map(VertexId).collect(),
        charts: assembled,
        seam_edges,
        seam_length,
        notes,
    };
    (chart_set, inputs)
}
