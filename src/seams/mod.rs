//! Seams: sets of edges to cut along, cutting a mesh into charts, and finding seams
//! automatically (shortest paths, cut to disk).

pub mod cut;
pub mod cut_to_disk;
pub mod paths;

pub use cut::{CutMesh, cut_along_seams};
pub use paths::{farthest_vertex, shortest_path};
