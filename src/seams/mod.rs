//! Seams: sets of edges to cut along, cutting a mesh into charts, and finding seams
//! automatically (sharp edges, cut to disk, segmentation into charts).

pub mod cheapest_border;
pub mod cut;
pub mod cut_to_disk;
pub mod loops;
pub mod paths;
pub mod segment;
pub mod sharp;
pub mod smooth_borders;
pub mod visibility;

pub use cut::{CutMesh, cut_along_seams};
