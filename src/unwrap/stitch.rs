//! Stitch, as Blender's UV editor has it: the smaller of two islands that share seam edges is
//! moved onto the larger, so that the two sides of the shared seam meet, and the larger does
//! not move at all.
//!
//! 1. The shared seam's vertices give pairs of UVs, one on each island.
//! 2. The moving island is carried by the similarity (turn, uniform scale, shift; never a
//!    mirror) that best maps its side onto the other, in least squares (Procrustes).
//! 3. The island is then bent onto the other side ([`bent_onto`]): the few rings of
//!    triangles along the seam are solved again by LSCM with the seam pinned to the other
//!    side's UVs and the rest of the island pinned where the similarity put it. The seam
//!    closes bit for bit, without folding the triangles along it (snapping the seam's corners
//!    alone folds them wherever the two sides' shapes differ).
//! 4. Should every bend fold a triangle (or fail), the snap's displacement is spread over
//!    rings of the island around the seam instead, fading with the ring: the fewest rings that
//!    fold nothing.
//!
//! The result is the moving island's new corner UVs; the caller keeps them (`super::kept_uvs`)
//! and removes the shared edges from the seams, so the two islands are one from then on.

use glam::DVec2;

use crate::mesh::{ChartVertexId, FaceId, Topology, TriMesh, UvLayout};
use crate::param::Pin;

/// Most rings a snap's displacement is spread over.
const MAX_RINGS: usize = 8;

/// A stitch's outcome: the moving island's faces with their new UVs, and the edges stitched.
#[derive(Clone, Debug, PartialEq)]
pub struct Stitched {
    pub faces: Vec<(u32, [DVec2; 3])>,
    pub edges: Vec<u32>,
    /// Rings a snap was spread over (0: solved onto the seam, or only the seam's corners
    /// snapped).
    pub rings: usize,
    /// Triangles of the moving island folded after the stitch (0 unless even the widest
    /// spread folds some, or some were folded before).
    pub folded: usize,
}

/// Stitches chart `moving` of `layout` onto chart `fixed` along the edges of `seams` (sorted)
/// between them; `None` when they share none.
pub fn stitch(
    mesh: &TriMesh,
    topology: &Topology,
    layout: &UvLayout,
    seams: &[u32],
    fixed: u32,
    moving: u32,
) -> Option<Stitched> {
    let chart = |f: u32| layout.face_chart[f as usize];
    let corner_uv = |f: u32, v: u32| {
        let k = mesh.triangles[f as usize].iter().position(|&x| x == v)?;
        Some(layout.uv(FaceId(f).corner(k)))
    };
    // Shared edges, and per seam vertex the UV on each side.
    let mut edges = Vec::new();
    let mut pairs: Vec<(u32, DVec2, DVec2)> = Vec::new();
    for &e in seams {
        let faces = topology.edge_faces(e);
        let (Some(&f), Some(&g)) = (
            faces.iter().find(|&&f| chart(f) == fixed),
            faces.iter().find(|&&f| chart(f) == moving),
        ) else {
            continue;
        };
        edges.push(e);
        for v in topology.edges[e as usize] {
            if !pairs.iter().any(|p| p.0 == v)
                && let (Some(to), Some(from)) = (corner_uv(f, v), corner_uv(g, v))
            {
                pairs.push((v, from, to));
            }
        }
    }
    if edges.is_empty() {
        return None;
    }
    pairs.sort_by_key(|p| p.0);
    let similarity = fit_similarity(&pairs);
    let faces: Vec<u32> = (0..mesh.face_count() as u32)
        .filter(|&f| chart(f) == moving)
        .collect();
    let carried: Vec<[DVec2; 3]> = faces
        .iter()
        .map(|&f| layout.face_uvs(FaceId(f)).map(&similarity))
        .collect();
    let orientation = signed_area(&carried).signum();
    let folded_before = count_folded(&carried, orientation);
    let ring = rings_from_seam(mesh, &faces, &pairs);
    let displacement = |v: u32| -> Option<(DVec2, usize)> {
        let &(nearest, r) = ring.get(&v)?;
        let p = &pairs[nearest];
        Some((p.2 - similarity(p.1), r))
    };
    if let Some((moved, rings)) = bent_onto(
        mesh,
        layout,
        &faces,
        &pairs,
        &similarity,
        &ring,
        folded_before,
    ) {
        return Some(Stitched {
            faces: faces.into_iter().zip(moved).collect(),
            edges,
            rings,
            folded: folded_before,
        });
    }
    let mut best = None;
    for rings in 0..=MAX_RINGS {
        let moved: Vec<[DVec2; 3]> = faces
            .iter()
            .zip(&carried)
            .map(|(&f, uvs)| {
                let tri = mesh.triangles[f as usize];
                std::array::from_fn(|k| match displacement(tri[k]) {
                    // The seam's own corners take the other side's UVs bit for bit.
                    Some((_, 0)) => pairs[pairs.binary_search_by_key(&tri[k], |p| p.0).unwrap()].2,
                    Some((d, r)) if r <= rings => {
                        uvs[k] + d * (1.0 - r as f64 / (rings + 1) as f64)
                    }
                    _ => uvs[k],
                })
            })
            .collect();
        let folded = count_folded(&moved, orientation);
        let done = folded <= folded_before;
        best = Some((moved, rings, folded));
        if done {
            break;
        }
    }
    let (moved, rings, folded) = best.expect("at least one spread is tried");
    Some(Stitched {
        faces: faces.into_iter().zip(moved).collect(),
        edges,
        rings,
        folded,
    })
}

/// Rings around the chain an island is bent over, tried in turn.
const BEND_RINGS: [usize; 6] = [1, 2, 3, 4, 6, 8];

/// The island of `faces` bent so that the chain's vertices reach their targets (each pair: a
/// vertex, its UV in the island, its target): the island is first carried by `carry`, then
/// the vertices within a few rings of the chain are solved again by LSCM with the chain pinned
/// to its targets and every vertex beyond those rings pinned where `carry` put it. The fewest
/// rings (of [`BEND_RINGS`]) that fold no more triangles than `folded_before`, and how many;
/// `None` when none does. Pinning the far part keeps the island's size and shape: a conformal
/// solve through a short pinned chain alone swings the far side of the island about it.
pub(crate) fn bent_onto(
    mesh: &TriMesh,
    layout: &UvLayout,
    faces: &[u32],
    pairs: &[(u32, DVec2, DVec2)],
    carry: &dyn Fn(DVec2) -> DVec2,
    ring: &std::collections::BTreeMap<u32, (usize, usize)>,
    folded_before: usize,
) -> Option<(Vec<[DVec2; 3]>, usize)> {
    let carried: Vec<[DVec2; 3]> = faces
        .iter()
        .map(|&f| layout.face_uvs(FaceId(f)).map(carry))
        .collect();
    let orientation = signed_area(&carried).signum();
    let mut corners: Vec<(u32, DVec2)> = faces
        .iter()
        .flat_map(|&f| {
            let uvs = layout.face_uvs(FaceId(f));
            let tri = mesh.triangles[f as usize];
            [0, 1, 2].map(|k| (tri[k], uvs[k]))
        })
        .collect();
    corners.sort_by(|a, b| {
        (a.0, a.1.x, a.1.y)
            .partial_cmp(&(b.0, b.1.x, b.1.y))
            .unwrap()
    });
    corners.dedup();
    for rings in BEND_RINGS {
        let mut pins = pairs.to_vec();
        pins.extend(
            corners
                .iter()
                .filter(|(v, _)| ring.get(v).is_none_or(|r| r.1 > rings))
                .map(|&(v, uv)| (v, uv, carry(uv))),
        );
        if let Some(moved) = solved_through_pins(mesh, layout, faces, &pins)
            && count_folded(&moved, orientation) <= folded_before
        {
            return Some((moved, rings));
        }
    }
    None
}

/// The island of `faces` solved again by LSCM with some of its corners pinned: each pair is a
/// vertex, its UV in the island now and the UV it is pinned to. The conformal shape through
/// those pins (for a stitch, the other side of the seam), `None` when the solve fails. The
/// island's own seams (a vertex with two UVs in it) are kept: its vertices are its distinct
/// (vertex, UV) pairs.
pub(crate) fn solved_through_pins(
    mesh: &TriMesh,
    layout: &UvLayout,
    faces: &[u32],
    pairs: &[(u32, DVec2, DVec2)],
) -> Option<Vec<[DVec2; 3]>> {
    let key = |v: u32, uv: DVec2| (v, uv.x.to_bits(), uv.y.to_bits());
    let mut keys: Vec<(u32, u64, u64)> = faces
        .iter()
        .flat_map(|&f| {
            let uvs = layout.face_uvs(FaceId(f));
            let tri = mesh.triangles[f as usize];
            [0, 1, 2].map(|k| key(tri[k], uvs[k]))
        })
        .collect();
    keys.sort_unstable();
    keys.dedup();
    let local = |k| keys.binary_search(&k).unwrap() as u32;
    let triangles: Vec<[u32; 3]> = faces
        .iter()
        .map(|&f| {
            let uvs = layout.face_uvs(FaceId(f));
            let tri = mesh.triangles[f as usize];
            [0, 1, 2].map(|k| local(key(tri[k], uvs[k])))
        })
        .collect();
    let positions = keys.iter().map(|k| mesh.positions[k.0 as usize]).collect();
    let island = TriMesh::new(positions, triangles);
    let topology = Topology::build(&island);
    let pins: Vec<Pin> = pairs
        .iter()
        .filter_map(|&(v, from, to)| {
            let i = keys.binary_search(&key(v, from)).ok()?;
            Some(Pin {
                vertex: ChartVertexId::from_index(i),
                uv: to,
            })
        })
        .collect();
    if pins.len() < 2 {
        return None;
    }
    let solved = crate::param::lscm::lscm(&island, &topology, &pins).ok()?;
    let pinned: std::collections::BTreeMap<u32, DVec2> =
        pins.iter().map(|p| (p.vertex.0, p.uv)).collect();
    // Pins land on their UVs up to rounding; the seam must close bit for bit.
    let uv = |v: u32| pinned.get(&v).copied().unwrap_or(solved.uvs[v as usize]);
    Some(island.triangles.iter().map(|t| t.map(uv)).collect())
}

/// The similarity `p ↦ s R p + t` (no mirror) that best maps each pair's first UV to its
/// second, in least squares; a shift alone for a single pair.
fn fit_similarity(pairs: &[(u32, DVec2, DVec2)]) -> impl Fn(DVec2) -> DVec2 {
    let n = pairs.len() as f64;
    let from_centre = pairs.iter().map(|p| p.1).sum::<DVec2>() / n;
    let to_centre = pairs.iter().map(|p| p.2).sum::<DVec2>() / n;
    // As complex numbers: z = Σ conj(a) b / Σ |a|², with a, b about their centres.
    let (mut dot, mut cross, mut norm) = (0.0, 0.0, 0.0);
    for p in pairs {
        let (a, b) = (p.1 - from_centre, p.2 - to_centre);
        dot += a.dot(b);
        cross += a.perp_dot(b);
        norm += a.length_squared();
    }
    let z = if norm > 0.0 {
        DVec2::new(dot, cross) / norm
    } else {
        DVec2::X
    };
    move |p: DVec2| to_centre + z.rotate(p - from_centre)
}

/// Triangles turned against the island's own orientation (the sign of its total UV area), or
/// with no UV area.
pub(crate) fn count_folded(uvs: &[[DVec2; 3]], orientation: f64) -> usize {
    uvs.iter()
        .filter(|[a, b, c]| orientation * (*b - *a).perp_dot(*c - *a) <= 0.0)
        .count()
}

pub(crate) fn signed_area(uvs: &[[DVec2; 3]]) -> f64 {
    uvs.iter()
        .map(|[a, b, c]| (*b - *a).perp_dot(*c - *a))
        .sum()
}

/// For each vertex of `faces`, the nearest seam vertex (an index into `pairs`) and how many
/// edge rings away it is (0 on the seam), by breadth-first search over `faces`' edges.
pub(crate) fn rings_from_seam(
    mesh: &TriMesh,
    faces: &[u32],
    pairs: &[(u32, DVec2, DVec2)],
) -> std::collections::BTreeMap<u32, (usize, usize)> {
    let mut found: std::collections::BTreeMap<u32, (usize, usize)> = pairs
        .iter()
        .enumerate()
        .map(|(i, p)| (p.0, (i, 0)))
        .collect();
    for r in 1..=MAX_RINGS {
        let mut next = Vec::new();
        for &f in faces {
            let tri = mesh.triangles[f as usize];
            let from = tri
                .iter()
                .filter_map(|v| found.get(v).filter(|x| x.1 == r - 1).map(|x| x.0))
                .min();
            if let Some(nearest) = from {
                next.extend(
                    tri.iter()
                        .filter(|v| !found.contains_key(v))
                        .map(|&v| (v, nearest)),
                );
            }
        }
        next.sort_unstable();
        for (v, nearest) in next {
            found.entry(v).or_insert((nearest, r));
        }
    }
    found
}
