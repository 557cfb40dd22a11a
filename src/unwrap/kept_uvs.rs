//! Kept UVs: faces whose corner UVs are given and are not solved again, what "unwrap selected"
//! leaves of the faces it was not asked to unwrap, and what a stitch snaps.
//!
//! Kept faces are cut off from the rest: every edge between a kept and an unkept face is a
//! seam, and so is every edge between two kept faces whose corner UVs differ at either end (a
//! seam of the kept layout). The kept faces' charts are then exactly the islands of the kept
//! UVs, and each is "solved" by copying its UVs, so they come back byte for byte. Packing
//! treats a kept chart as any other: it stays where it is only when it is held (an island
//! move, as "unwrap selected" gives every island it leaves).

use std::sync::Arc;

use glam::DVec2;

use super::island_moves::{Affine2, IslandMove};
use super::{SeamChoice, Settings};
use crate::mesh::{FaceId, Topology, TriMesh, UvLayout};

/// One kept face: its three corner UVs, in its own corner order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeptFace {
    pub face: u32,
    pub uvs: [DVec2; 3],
}

/// The kept faces, sorted by face with none twice (shared, since undo and the worker copy the
/// settings that hold them).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct KeptUvs(Arc<Vec<KeptFace>>);

impl KeptUvs {
    /// From faces in any order; a face given twice keeps its last UVs.
    pub fn new(mut faces: Vec<KeptFace>) -> Self {
        faces.reverse();
        faces.sort_by_key(|k| k.face);
        faces.dedup_by_key(|k| k.face);
        Self(Arc::new(faces))
    }

    pub fn faces(&self) -> &[KeptFace] {
        &self.0
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// The kept UVs of `face`.
    pub fn get(&self, face: u32) -> Option<&[DVec2; 3]> {
        self.0
            .binary_search_by_key(&face, |k| k.face)
            .ok()
            .map(|i| &self.0[i].uvs)
    }

    /// Per face of a mesh of `face_count` faces: kept.
    pub fn mask(&self, face_count: usize) -> Vec<bool> {
        let mut kept = vec![false; face_count];
        for k in self.0.iter() {
            if let Some(slot) = kept.get_mut(k.face as usize) {
                *slot = true;
            }
        }
        kept
    }

    /// The first entry that is not finite or lies beyond ±`bound`.
    pub fn first_out_of_bounds(&self, bound: f64) -> Option<&KeptFace> {
        self.0.iter().find(|k| {
            !k.uvs
                .iter()
                .all(|uv| uv.is_finite() && uv.abs().max_element() <= bound)
        })
    }

    /// The edges that cut the kept faces off: between a kept and an unkept face, and between
    /// two kept faces whose UVs differ at either end.
    pub fn seams(&self, mesh: &TriMesh, topology: &Topology) -> Vec<u32> {
        if self.is_empty() {
            return Vec::new();
        }
        let corner_uv = |face: u32, vertex: u32| {
            let uvs = self.get(face)?;
            let k = mesh.triangles[face as usize]
                .iter()
                .position(|&v| v == vertex)?;
            Some(uvs[k])
        };
        (0..topology.edges.len() as u32)
            .filter(|&e| {
                let faces = topology.edge_faces(e);
                let [a, b] = topology.edges[e as usize];
                faces.windows(2).any(|w| {
                    let (f, g) = (w[0], w[1]);
                    match (self.get(f).is_some(), self.get(g).is_some()) {
                        (false, false) => false,
                        (true, true) => {
                            corner_uv(f, a) != corner_uv(g, a) || corner_uv(f, b) != corner_uv(g, b)
                        }
                        _ => true,
                    }
                })
            })
            .collect()
    }
}

/// The settings that unwrap the faces `selected` (per face) of the layout shown and leave the
/// rest as it is: the seams become the layout's own (`seam_edges`), every unselected face
/// keeps its UVs in `layout`, and each island of them is held where it is (an identity move),
/// so the packer places the unwrapped faces around them. Earlier moves are dropped (the kept
/// UVs are the moved ones); pins stay, for the faces that are solved.
pub fn unwrap_selected(
    mesh: &TriMesh,
    topology: &Topology,
    settings: &Settings,
    layout: &UvLayout,
    seam_edges: &[u32],
    selected: &[bool],
) -> Settings {
    let is_selected = |f: usize| selected.get(f).copied().unwrap_or(false);
    let faces: Vec<KeptFace> = (0..mesh.face_count())
        .filter(|&f| !is_selected(f))
        .map(|f| KeptFace {
            face: f as u32,
            uvs: layout.face_uvs(FaceId::from_index(f)),
        })
        .collect();
    let kept = KeptUvs::new(faces);
    let moves = island_faces(mesh, topology, &kept)
        .into_iter()
        .map(|face| IslandMove {
            face,
            transform: Affine2::IDENTITY,
            held: false,
        })
        .collect();
    Settings {
        seams: SeamChoice::Edges {
            edges: seam_edges.to_vec(),
        },
        kept,
        moves,
        ..settings.clone()
    }
}

/// The smallest face of each island of `kept` (faces joined across edges that are not among
/// [`KeptUvs::seams`]), in increasing order.
fn island_faces(mesh: &TriMesh, topology: &Topology, kept: &KeptUvs) -> Vec<u32> {
    let mut is_seam = vec![false; topology.edges.len()];
    for e in kept.seams(mesh, topology) {
        is_seam[e as usize] = true;
    }
    let mut parent: Vec<u32> = (0..mesh.face_count() as u32).collect();
    fn root(parent: &mut [u32], mut f: u32) -> u32 {
        while parent[f as usize] != f {
            parent[f as usize] = parent[parent[f as usize] as usize];
            f = parent[f as usize];
        }
        f
    }
    for (e, &seam) in is_seam.iter().enumerate() {
        let faces = topology.edge_faces(e as u32);
        if seam || faces.len() != 2 || kept.get(faces[0]).is_none() {
            continue;
        }
        let (a, b) = (root(&mut parent, faces[0]), root(&mut parent, faces[1]));
        // The smaller face is the root, so each island's root is its smallest face.
        parent[a.max(b) as usize] = a.min(b);
    }
    kept.faces()
        .iter()
        .filter(|k| root(&mut parent, k.face) == k.face)
        .map(|k| k.face)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sorted_and_deduplicated_with_the_last_uvs() {
        let at = |face, x| KeptFace {
            face,
            uvs: [DVec2::splat(x); 3],
        };
        let kept = KeptUvs::new(vec![at(5, 1.0), at(2, 2.0), at(5, 3.0)]);
        assert_eq!(kept.len(), 2);
        assert_eq!(kept.faces()[0].face, 2);
        assert_eq!(kept.get(5).unwrap()[0].x, 3.0);
        assert_eq!(kept.mask(6), [false, false, true, false, false, true]);
        assert!(kept.first_out_of_bounds(10.0).is_none());
        let bad = KeptUvs::new(vec![at(1, f64::NAN)]);
        assert_eq!(bad.first_out_of_bounds(10.0).unwrap().face, 1);
    }

    #[test]
    fn seams_cut_kept_faces_off_and_along_their_own_seams() {
        // A strip of four triangles over five vertices in a row of quads.
        let positions = (0..6)
            .map(|i| glam::DVec3::new((i / 2) as f64, (i % 2) as f64, 0.0))
            .collect();
        let mesh = TriMesh::new(positions, vec![[0, 2, 1], [1, 2, 3], [2, 4, 3], [3, 4, 5]]);
        let topology = Topology::build(&mesh);
        let uv = |v: u32| DVec2::new((v / 2) as f64, (v % 2) as f64);
        let face = |f: u32, shift: f64| KeptFace {
            face: f,
            uvs: mesh.triangles[f as usize].map(|v| uv(v) + DVec2::X * shift),
        };
        let edge = |a: u32, b: u32| topology.find_edge(a, b).unwrap();
        // Faces 0 and 1 kept in one piece: only the edge to face 2 is a seam.
        let kept = KeptUvs::new(vec![face(0, 0.0), face(1, 0.0)]);
        assert_eq!(kept.seams(&mesh, &topology), vec![edge(2, 3)]);
        // Face 1 shifted: the edge between 0 and 1 is a seam of the kept layout.
        let kept = KeptUvs::new(vec![face(0, 0.0), face(1, 5.0)]);
        let mut expected = vec![edge(1, 2), edge(2, 3)];
        expected.sort();
        assert_eq!(kept.seams(&mesh, &topology), expected);
    }
}
