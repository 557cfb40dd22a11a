//! Segmentation into charts by region growing, after the feature-driven segmentation of Lévy et
//! al. 2002 (seeds far from features, grown, merged) and the cost-driven growing of xatlas.
//!
//! Seeds are taken flattest first: faces whose normal differs least from their neighbours' lie
//! far from creases. A chart grows from its seed through manifold edges, cheapest face first,
//! where the cost is the face normal's deviation from the chart's area-weighted mean normal plus
//! a small pull towards the seed (compact charts). A face joins only while its normal stays
//! within `max_angle` of the chart's normal, so each chart is close to a height field over its
//! mean plane, which flattens with little distortion and without folding.
//!
//! Deterministic: ties go to the lower face index.

use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

use glam::DVec3;

use crate::mesh::{Topology, TriMesh};

/// Chart label of each face in `faces` (same order), labels starting at `first_label`.
pub fn grow_charts(
    mesh: &TriMesh,
    topology: &Topology,
    faces: &[u32],
    max_angle_degrees: f64,
    first_label: u32,
) -> Vec<u32> {
    let face_count = mesh.face_count();
    let mut member = vec![false; face_count];
    for &f in faces {
        member[f as usize] = true;
    }
    let normals: Vec<DVec3> = (0..face_count)
        .map(|f| mesh.triangle_area_vector(f).normalize_or_zero())
        .collect();
    let centroids: Vec<DVec3> = (0..face_count)
        .map(|f| {
            let [a, b, c] = mesh.triangle_positions(f);
            (a + b + c) / 3.0
        })
        .collect();
    let neighbours = |f: u32| -> Vec<u32> {
        topology.face_edges[f as usize]
            .iter()
            .filter(|&&e| e != crate::mesh::NO_EDGE && topology.edge_faces(e).len() == 2)
            .map(|&e| {
                let pair = topology.edge_faces(e);
                if pair[0] == f { pair[1] } else { pair[0] }
            })
            .filter(|&g| member[g as usize])
            .collect()
    };
    // Flatness: mean deviation from the neighbours' normals.
    let mut order: Vec<(f64, u32)> = faces
        .iter()
        .map(|&f| {
            let n = neighbours(f);
            let deviation = n
                .iter()
                .map(|&g| 1.0 - normals[f as usize].dot(normals[g as usize]))
                .sum::<f64>()
                / n.len().max(1) as f64;
            (deviation, f)
        })
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));

    let limit = max_angle_degrees.to_radians().cos();
    let surface_scale = mesh.total_area().sqrt().max(1e-300);
    let mut label = vec![u32::MAX; face_count];
    let mut next_label = first_label;
    for &(_, seed) in &order {
        if label[seed as usize] != u32::MAX {
            continue;
        }
        let chart = next_label;
        next_label += 1;
        let mut normal_sum = DVec3::ZERO;
        let mut heap = BinaryHeap::new();
        heap.push(Reverse(Candidate(0.0, seed)));
        while let Some(Reverse(Candidate(_, f))) = heap.pop() {
            if label[f as usize] != u32::MAX {
                continue;
            }
            let chart_normal = if normal_sum == DVec3::ZERO {
                normals[f as usize]
            } else {
                normal_sum.normalize()
            };
            // The seed always starts its chart: a zero-area face has no normal and would
            // otherwise pass no test and keep no label (found by fuzzing; an abort followed).
            if f != seed && normals[f as usize].dot(chart_normal) < limit {
                continue; // left for a later chart
            }
            label[f as usize] = chart;
            normal_sum += normals[f as usize] * mesh.triangle_area(f as usize);
            let chart_normal = normal_sum.normalize_or_zero();
            for g in neighbours(f) {
                if label[g as usize] == u32::MAX {
                    let deviation = 1.0 - normals[g as usize].dot(chart_normal);
                    let distance =
                        centroids[g as usize].distance(centroids[seed as usize]) / surface_scale;
                    heap.push(Reverse(Candidate(deviation + 0.05 * distance, g)));
                }
            }
        }
    }
    faces.iter().map(|&f| label[f as usize]).collect()
}

#[derive(PartialEq)]
struct Candidate(f64, u32);

impl Eq for Candidate {}

impl PartialOrd for Candidate {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Candidate {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0).then(self.1.cmp(&other.1))
    }
}

/// Merges small charts into neighbours, smallest first: a chart below `min_area` joins the
/// neighbour it shares the longest border with, if every face of the union stays within
/// `max_angle` of the union's mean normal. Labels are renumbered 0, 1, … in order of first face.
pub fn merge_small_charts(
    mesh: &TriMesh,
    topology: &Topology,
    labels: &mut [u32],
    min_area: f64,
    max_angle_degrees: f64,
) {
    let limit = max_angle_degrees.to_radians().cos();
    let count = labels.iter().max().map_or(0, |m| *m as usize + 1);
    let mut faces_of: Vec<Vec<u32>> = vec![Vec::new(); count];
    for (f, &l) in labels.iter().enumerate() {
        faces_of[l as usize].push(f as u32);
    }
    let face_area: Vec<f64> = (0..mesh.face_count())
        .map(|f| mesh.triangle_area(f))
        .collect();
    let weighted_normal = |f: u32| mesh.triangle_area_vector(f as usize) * 0.5;
    let mut normal_sum: Vec<DVec3> = faces_of
        .iter()
        .map(|fs| fs.iter().map(|&f| weighted_normal(f)).sum())
        .collect();
    let mut area: Vec<f64> = faces_of
        .iter()
        .map(|fs| fs.iter().map(|&f| face_area[f as usize]).sum())
        .collect();
    let mut order: Vec<u32> = (0..count as u32)
        .filter(|&c| area[c as usize] < min_area)
        .collect();
    order.sort_by(|&a, &b| {
        area[a as usize]
            .total_cmp(&area[b as usize])
            .then(a.cmp(&b))
    });
    for c in order {
        let c = c as usize;
        if faces_of[c].is_empty() || area[c] >= min_area {
            continue;
        }
        // Border length with each neighbouring chart.
        let mut borders: Vec<(u32, f64)> = Vec::new();
        for &f in &faces_of[c] {
            for &e in &topology.face_edges[f as usize] {
                if e == crate::mesh::NO_EDGE || topology.edge_faces(e).len() != 2 {
                    continue;
                }
                let pair = topology.edge_faces(e);
                let g = if pair[0] == f { pair[1] } else { pair[0] };
                let other = labels[g as usize];
                if other as usize != c {
                    let [a, b] = topology.edges[e as usize];
                    let length = mesh.positions[a as usize].distance(mesh.positions[b as usize]);
                    match borders.iter_mut().find(|x| x.0 == other) {
                        Some(entry) => entry.1 += length,
                        None => borders.push((other, length)),
                    }
                }
            }
        }
        borders.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        for &(other, _) in &borders {
            let o = other as usize;
            let merged_normal = (normal_sum[c] + normal_sum[o]).normalize_or_zero();
            // A zero-area face has no normal: it fits anywhere (alone it cannot be unwrapped).
            let fits = |fs: &[u32]| {
                fs.iter().all(|&f| {
                    let normal = mesh.triangle_area_vector(f as usize).normalize_or_zero();
                    normal == DVec3::ZERO || normal.dot(merged_normal) >= limit
                })
            };
            if fits(&faces_of[c]) && fits(&faces_of[o]) {
                let moved = std::mem::take(&mut faces_of[c]);
                for &f in &moved {
                    labels[f as usize] = other;
                }
                faces_of[o].extend(moved);
                let moved_normal = normal_sum[c];
                normal_sum[o] += moved_normal;
                area[o] += area[c];
                area[c] = 0.0;
                break;
            }
        }
    }
    // Renumber in order of first face.
    let mut renumber = vec![u32::MAX; count];
    let mut next = 0;
    for l in labels.iter_mut() {
        if renumber[*l as usize] == u32::MAX {
            renumber[*l as usize] = next;
            next += 1;
        }
        *l = renumber[*l as usize];
    }
}

/// Splits `faces` into two charts around two seed faces: each face goes to the seed nearest
/// along the face graph. Without seeds, two far-apart faces (two farthest-point sweeps over
/// centroids). Labels `first_label` and `first_label + 1`, in the order of `faces` (sorted).
pub fn split_in_two(
    mesh: &TriMesh,
    topology: &Topology,
    faces: &[u32],
    seeds: Option<(u32, u32)>,
    first_label: u32,
) -> Vec<u32> {
    let centroid = |f: u32| {
        let [a, b, c] = mesh.triangle_positions(f as usize);
        (a + b + c) / 3.0
    };
    let farthest_from = |p: DVec3| -> u32 {
        *faces
            .iter()
            .max_by(|&&a, &&b| {
                centroid(a)
                    .distance_squared(p)
                    .total_cmp(&centroid(b).distance_squared(p))
                    .then(b.cmp(&a))
            })
            .unwrap()
    };
    let (a, b) = seeds.unwrap_or_else(|| {
        let a = farthest_from(centroid(faces[0]));
        (a, farthest_from(centroid(a)))
    });
    // Local numbering (`faces` is sorted, so it keeps the order of face ids and the heap's
    // ties): a face's place is a binary search, not a table the size of the whole mesh, since
    // rounds split hundreds of charts of a large mesh.
    let member = |f: u32| faces.binary_search(&f).map_or(u32::MAX, |i| i as u32);
    let centroids: Vec<DVec3> = faces.iter().map(|&f| centroid(f)).collect();
    let mut distance = vec![f64::INFINITY; faces.len()];
    let mut label = vec![first_label; faces.len()];
    let mut heap = BinaryHeap::new();
    for (seed, l) in [(a, first_label), (b, first_label + 1)] {
        let i = member(seed);
        distance[i as usize] = 0.0;
        label[i as usize] = l;
        heap.push(Reverse(Candidate(0.0, i)));
    }
    while let Some(Reverse(Candidate(d, i))) = heap.pop() {
        if d > distance[i as usize] {
            continue;
        }
        let f = faces[i as usize];
        for &e in &topology.face_edges[f as usize] {
            if e == crate::mesh::NO_EDGE || topology.edge_faces(e).len() != 2 {
                continue;
            }
            let pair = topology.edge_faces(e);
            let g = if pair[0] == f { pair[1] } else { pair[0] };
            let j = member(g);
            if j == u32::MAX {
                continue;
            }
            let next = d + centroids[i as usize].distance(centroids[j as usize]);
            if next < distance[j as usize] {
                distance[j as usize] = next;
                label[j as usize] = label[i as usize];
                heap.push(Reverse(Candidate(next, j)));
            }
        }
    }
    label
}
