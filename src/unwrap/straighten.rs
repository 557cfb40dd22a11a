//! Straighten: a chain of edges inside one island laid on the straight line between its two
//! ends, as Blender's "Straighten" does, with the island following.
//!
//! The chain's vertices are spaced along the segment between the chain's end UVs in the
//! proportions of their UV distances along the chain now, then pinned there while the few
//! rings of triangles around the chain are solved again by LSCM, the rest of the island pinned
//! where it is (`super::stitch::bent_onto`): the island bends smoothly to meet the straight
//! line instead of folding against it, and keeps its size.

use glam::DVec2;

use super::stitch;
use crate::mesh::{FaceId, Topology, TriMesh, UvLayout};

/// A straightened island: its faces with their new UVs, and how many of them fold.
#[derive(Clone, Debug, PartialEq)]
pub struct Straightened {
    pub faces: Vec<(u32, [DVec2; 3])>,
    pub folded: usize,
}

/// Straightens the chain `edges` (edge ids of `topology`) in its island of `layout`. Errors say
/// what is wrong with the selection: not one open chain, or not within one island.
pub fn straighten(
    mesh: &TriMesh,
    topology: &Topology,
    layout: &UvLayout,
    edges: &[u32],
) -> Result<Straightened, String> {
    let chart_of = |e: u32| -> Vec<u32> {
        topology
            .edge_faces(e)
            .iter()
            .map(|&f| layout.face_chart[f as usize])
            .collect()
    };
    let Some(&first) = edges.first() else {
        return Err("select a chain of edges first".into());
    };
    // The island: the one chart every chain edge has a face in.
    let island = chart_of(first)
        .into_iter()
        .find(|c| edges.iter().all(|&e| chart_of(e).contains(c)))
        .ok_or("the edges lie in more than one island")?;
    let order = chain_order(topology, edges)?;
    // Each chain vertex's UV in the island (on a face of the island beside the chain).
    let uv_of = |v: u32| -> Option<DVec2> {
        let f = topology
            .vertex_faces(v)
            .iter()
            .copied()
            .find(|&f| layout.face_chart[f as usize] == island)?;
        let k = mesh.triangles[f as usize].iter().position(|&x| x == v)?;
        Some(layout.uv(FaceId(f).corner(k)))
    };
    let uvs: Vec<DVec2> = order
        .iter()
        .map(|&v| uv_of(v).ok_or("a chain vertex is not in the island"))
        .collect::<Result<_, _>>()?;
    let mut along = vec![0.0];
    for w in uvs.windows(2) {
        along.push(along.last().unwrap() + w[0].distance(w[1]));
    }
    let total = *along.last().unwrap();
    if total <= 0.0 {
        return Err("the chain has no length in UV".into());
    }
    let (start, end) = (uvs[0], *uvs.last().unwrap());
    let pairs: Vec<(u32, DVec2, DVec2)> = order
        .iter()
        .zip(&uvs)
        .zip(&along)
        .map(|((&v, &uv), &t)| (v, uv, start.lerp(end, t / total)))
        .collect();
    let mut pairs = pairs;
    pairs.sort_by_key(|p| p.0);
    let faces: Vec<u32> = (0..mesh.face_count() as u32)
        .filter(|&f| layout.face_chart[f as usize] == island)
        .collect();
    let now: Vec<[DVec2; 3]> = faces.iter().map(|&f| layout.face_uvs(FaceId(f))).collect();
    let folded_before = stitch::count_folded(&now, stitch::signed_area(&now).signum());
    let ring = stitch::rings_from_seam(mesh, &faces, &pairs);
    let (moved, _) =
        stitch::bent_onto(mesh, layout, &faces, &pairs, &|uv| uv, &ring, folded_before)
            .ok_or("the island would fold: straighten a shorter or gentler chain")?;
    Ok(Straightened {
        faces: faces.into_iter().zip(moved).collect(),
        folded: folded_before,
    })
}

/// The chain's vertices from one end to the other; an error unless `edges` form one open
/// chain (no branch, no loop).
fn chain_order(topology: &Topology, edges: &[u32]) -> Result<Vec<u32>, String> {
    let mut ends: Vec<u32> = edges
        .iter()
        .flat_map(|&e| topology.edges[e as usize])
        .collect();
    ends.sort_unstable();
    let degree = |v: u32| ends.iter().filter(|&&x| x == v).count();
    let mut vertices = ends.clone();
    vertices.dedup();
    if vertices.iter().any(|&v| degree(v) > 2) {
        return Err("the edges branch: select one chain".into());
    }
    let Some(&start) = vertices.iter().find(|&&v| degree(v) == 1) else {
        return Err("the edges close into a loop: select an open chain".into());
    };
    let mut order = vec![start];
    let mut left: Vec<u32> = edges.to_vec();
    while let Some(k) = left
        .iter()
        .position(|&e| topology.edges[e as usize].contains(order.last().unwrap()))
    {
        let [a, b] = topology.edges[left.swap_remove(k) as usize];
        order.push(if a == *order.last().unwrap() { b } else { a });
    }
    if !left.is_empty() {
        return Err("the edges are not one connected chain".into());
    }
    Ok(order)
}
