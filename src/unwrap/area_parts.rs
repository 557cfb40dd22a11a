//! Charts whose triangles with area fall apart into parts that only triangles with no area
//! hold together (a strip pinched to a point, two vertices of a scan collapsed onto one), and
//! the cut that parts them.
//!
//! No method's energy ties such parts to each other: a triangle with no area has no shape
//! to keep, so LSCM's two pins fix the part they lie in and leave the others free, and its
//! system is singular. Cutting the chart between the parts is sound: the cut runs through
//! triangles with no area, so it has next to no length on the surface and hides nothing, and
//! each part flattens as the method flattens any chart. The triangles with no area go to the
//! part they touch first, in a breadth-first order from the parts (the same on every run).

use std::collections::VecDeque;

use super::charts::Chart;
use super::flaps::has_no_area;
use crate::mesh::{NO_EDGE, Topology};

/// Each of the chart's faces' part (chart face order), when its triangles with area make two
/// or more parts (joined through edges with a triangle with area on both sides); `None` when
/// they make one or none. The triangles with no area take the part they are reached from
/// first; one that none reaches (no edge path to a triangle with area) takes part 0.
pub fn area_parts(chart: &Chart) -> Option<Vec<u32>> {
    let mesh = &chart.mesh;
    let has_area: Vec<bool> = (0..mesh.face_count())
        .map(|f| !has_no_area(mesh, f))
        .collect();
    let neighbours = |f: u32| {
        chart.topology.face_edges[f as usize]
            .iter()
            .filter(|&&e| e != NO_EDGE)
            .flat_map(|&e| chart.topology.edge_faces(e).iter().copied())
            .filter(move |&g| g != f)
    };
    let mut part = vec![u32::MAX; mesh.face_count()];
    let mut parts = 0;
    for start in 0..mesh.face_count() {
        if !has_area[start] || part[start] != u32::MAX {
            continue;
        }
        part[start] = parts;
        let mut stack = vec![start as u32];
        while let Some(f) = stack.pop() {
            for g in neighbours(f) {
                if has_area[g as usize] && part[g as usize] == u32::MAX {
                    part[g as usize] = parts;
                    stack.push(g);
                }
            }
        }
        parts += 1;
    }
    if parts < 2 {
        return None;
    }
    // The triangles with no area, from the parts outwards.
    let mut queue: VecDeque<u32> = (0..mesh.face_count() as u32)
        .filter(|&f| part[f as usize] != u32::MAX)
        .collect();
    while let Some(f) = queue.pop_front() {
        for g in neighbours(f) {
            if part[g as usize] == u32::MAX {
                part[g as usize] = part[f as usize];
                queue.push_back(g);
            }
        }
    }
    for p in &mut part {
        if *p == u32::MAX {
            *p = 0;
        }
    }
    Some(part)
}

/// The edges of the whole mesh (`topology`) between faces of one chart that lie in different
/// parts, over every chart of `charts` with two parts or more (sorted), and how many charts
/// have them.
pub fn edges_between_parts(topology: &Topology, charts: &[Chart]) -> (Vec<u32>, usize) {
    let mut part_of_face = vec![u32::MAX; topology.face_edges.len()];
    let mut edges = Vec::new();
    let mut charts_cut = 0;
    for chart in charts {
        let Some(parts) = area_parts(chart) else {
            continue;
        };
        charts_cut += 1;
        for (&f, &p) in chart.faces.iter().zip(&parts) {
            part_of_face[f as usize] = p;
        }
        for &f in &chart.faces {
            for &e in &topology.face_edges[f as usize] {
                if e == NO_EDGE {
                    continue;
                }
                let apart = topology.edge_faces(e).iter().any(|&g| {
                    let other = part_of_face[g as usize];
                    other != u32::MAX && other != part_of_face[f as usize]
                });
                if apart {
                    edges.push(e);
                }
            }
        }
        for &f in &chart.faces {
            part_of_face[f as usize] = u32::MAX;
        }
    }
    edges.sort_unstable();
    edges.dedup();
    (edges, charts_cut)
}
