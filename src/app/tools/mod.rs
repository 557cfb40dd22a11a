//! The editing tools: the seam brush and the pin tool, with what they need: picking (BVHs over
//! the surface and the UV layout), brush strokes along shortest edge paths, and live LSCM while
//! a pin is dragged (one factorization per drag, a back-substitution per frame).

mod pins;
pub use pins::AUTOMATIC_PINS_OF_EVERY_CHART_UP_TO;
mod seams;

use glam::DVec2;

use crate::mesh::bvh::{Hit, TriangleBvh};
use crate::mesh::{Topology, TriMesh, VertexId};
use crate::param::lscm::LscmSolver;
use crate::param::slim::SoftPinDrag;
use crate::seams::paths::EdgeGraph;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Tool {
    /// Orbit, pan and zoom with the primary button.
    #[default]
    Navigate,
    /// Click an edge to toggle it as a seam; drag to paint seams along the surface (with Ctrl,
    /// to erase).
    Seams,
    /// Click a vertex to pin or unpin it; drag a pin in the UV panel to move it.
    Pins,
}

impl Tool {
    pub fn label(self) -> &'static str {
        match self {
            Tool::Navigate => "Navigate",
            Tool::Seams => "Seam brush",
            Tool::Pins => "Pins",
        }
    }

    /// What the buttons do with this tool, for its tooltip and the status bar.
    pub fn hint(self) -> &'static str {
        match self {
            Tool::Navigate => {
                "3D: drag to orbit, right-drag or shift-drag to pan, scroll to zoom. UV: drag to pan, scroll to zoom."
            }
            Tool::Seams => {
                "Click an edge to toggle a seam; drag to paint seams along the surface; Ctrl-drag erases. Right-drag orbits."
            }
            Tool::Pins => {
                "Click a vertex to pin or unpin it; drag a pin in the UV panel to move it (LSCM, SLIM). Right-drag orbits."
            }
        }
    }
}

/// Acceleration structures for one document (the surface) and one layout (the UVs).
pub struct Picking {
    pub surface: TriangleBvh,
    pub uv: TriangleBvh,
    /// The scene generation the UV tree was built for.
    pub uv_generation: u64,
    pub graph: EdgeGraph,
    /// Each edge's crease angle, for loops and straight strokes (`seams::loops`).
    pub creases: Vec<f64>,
}

impl Picking {
    pub fn new(mesh: &TriMesh, topology: &Topology) -> Self {
        Self {
            surface: TriangleBvh::from_mesh(mesh),
            uv: TriangleBvh::default(),
            uv_generation: u64::MAX,
            graph: EdgeGraph::new(mesh, topology),
            creases: crate::seams::loops::crease_angles(mesh, topology),
        }
    }
}

/// What is under the pointer.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Hover {
    pub face: Option<u32>,
    /// The face's corner nearest the pointer.
    pub vertex: Option<VertexId>,
    /// The face's edge nearest the pointer.
    pub edge: Option<u32>,
}

impl Hover {
    pub fn from_hit(mesh: &TriMesh, topology: &Topology, hit: Option<Hit>) -> Self {
        let Some(hit) = hit else {
            return Self::default();
        };
        let b = hit.barycentric;
        let nearest = (0..3).max_by(|&i, &j| b[i].total_cmp(&b[j])).unwrap();
        let farthest = (0..3).min_by(|&i, &j| b[i].total_cmp(&b[j])).unwrap();
        let face = hit.face as usize;
        // The edge nearest the point is the one opposite the smallest weight: side k + 1.
        let edge = topology.face_edges[face][(farthest + 1) % 3];
        Self {
            face: Some(hit.face),
            vertex: Some(VertexId(mesh.triangles[face][nearest])),
            edge: (edge != crate::mesh::NO_EDGE).then_some(edge),
        }
    }
}

/// How a dragged pin's chart follows it.
pub enum DragSolver {
    /// LSCM: factorized once, a back-substitution per frame.
    Lscm(Box<LscmSolver>),
    /// SLIM with soft pins: iterations per frame from the last frame's map, never folding.
    Slim(Box<SoftPinDrag>),
}

/// A brush stroke in progress.
pub struct Stroke {
    pub last_vertex: Option<VertexId>,
    pub erase: bool,
}

/// A pin being dragged: the chart's solver and the pins' positions.
pub struct PinDrag {
    chart: usize,
    solver: DragSolver,
    /// Pinned vertices of the whole mesh, in the solver's order, and their UVs.
    vertices: Vec<VertexId>,
    uvs: Vec<DVec2>,
    dragged: usize,
}
