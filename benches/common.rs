//! Shared set-up for the benches: the public meshes and the armadillo cut along one path.
#![allow(dead_code)]

use std::path::PathBuf;

use uvlab::mesh::{Topology, TriMesh};
use uvlab::seams::cut::cut_along_seams;
use uvlab::seams::cut_to_disk::extremity_path;
use uvlab::seams::paths::EdgeGraph;

pub fn shared_mesh(name: &str) -> TriMesh {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/meshes")
        .join(name);
    uvlab::io::load(&path)
        .expect("the shared meshes sit beside the checkout")
        .mesh
}

/// Armadillo (closed, genus 0) cut open along the path between two extremities: one disk.
pub fn armadillo_cut() -> (TriMesh, Topology) {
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
