//! How visible each part of a surface is from outside, so that seams can be placed where they
//! hide (after Seamster, Sheffer & Hart 2002: seams in concave and occluded regions are seen
//! less).
//!
//! A vertex's visibility is the fraction of 48 view directions (a Fibonacci sphere, the same
//! on every run) from which it is seen: for each direction the whole mesh is drawn into an
//! orthographic depth image, and the vertex is seen when it faces the viewer and lies within a
//! few pixels of the nearest depth at its pixel. Every vertex is also drawn as a point, so
//! that triangles smaller than a pixel leave no holes to see through. On a convex surface
//! every vertex is seen from about half the directions; in a crease, an armpit or the inside of
//! an ear, from far fewer.
//!
//! The directions are drawn on all cores and their counts added in order, so the result is
//! the same bits on any machine.

use glam::{DVec2, DVec3};

use crate::mesh::{Topology, TriMesh, UvLayout};

/// View directions.
const DIRECTIONS: usize = 48;

/// Pixels along each side of a depth image.
const RESOLUTION: usize = 256;

/// A vertex faces a direction when its normal's cosine with it is at least this (surfaces
/// seen at a grazing angle show a seam little, and their depth varies fast across a pixel).
const MIN_FACING_COSINE: f64 = 0.2;

/// Depth tolerance, in pixels: the depth of a surface facing the viewer at the smallest
/// cosine changes by at most tan(acos 0.2) ≈ 4.9 pixels per pixel.
const DEPTH_TOLERANCE_PIXELS: f64 = 8.0;

/// A seam edge costs its length times this plus its visibility (0 to about 0.5), so that a
/// hidden seam still costs something and the shortest of hidden seams is chosen.
const HIDDEN_SEAM_COST: f64 = 0.1;

/// Each vertex's visibility: the fraction of the view directions it is seen from, in [0, 1].
pub fn vertex_visibility(mesh: &TriMesh) -> Vec<f64> {
    let normals = vertex_normals(mesh);
    let longest_edges = longest_edges(mesh);
    let directions: Vec<usize> = (0..DIRECTIONS).collect();
    let seen = crate::parallel::map_items(&directions, |&k| {
        seen_from(mesh, &normals, &longest_edges, fibonacci_direction(k))
    });
    let mut counts = vec![0u32; mesh.positions.len()];
    for flags in seen {
        for (count, flag) in counts.iter_mut().zip(flags) {
            *count += flag as u32;
        }
    }
    counts
        .into_iter()
        .map(|c| c as f64 / DIRECTIONS as f64)
        .collect()
}

/// What cutting each edge costs when seams should hide: its length times
/// `HIDDEN_SEAM_COST + weight × visibility` (the mean of its ends'). With weight 0, the length.
pub fn edge_seam_costs(mesh: &TriMesh, topology: &Topology, weight: f64) -> Vec<f64> {
    let length =
        |[a, b]: [u32; 2]| (mesh.positions[a as usize] - mesh.positions[b as usize]).length();
    if weight <= 0.0 {
        return topology.edges.iter().map(|&e| length(e)).collect();
    }
    let visibility = vertex_visibility(mesh);
    topology
        .edges
        .iter()
        .map(|&[a, b]| {
            let seen = 0.5 * (visibility[a as usize] + visibility[b as usize]);
            length([a, b]) * (HIDDEN_SEAM_COST + weight * seen) / (HIDDEN_SEAM_COST + weight)
        })
        .collect()
}

/// Where the seams of a UV layout lie, by visibility.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct SeamVisibility {
    /// 3D length of the interior edges whose two faces' UVs differ at an end, over √area.
    pub seam_length: f64,
    /// The mean visibility along the seams (by length).
    pub seam_visibility: f64,
    /// The mean visibility of the surface (by area).
    pub surface_visibility: f64,
}

/// The seams of the layout `corner_uvs` (three a face) and how visible they are. Vertices at
/// one position are one vertex here, so that a file whose charts have vertices of their own
/// (as xatlas writes them) has its seams found, not read as boundaries.
pub fn seam_visibility(mesh: &TriMesh, corner_uvs: &[DVec2]) -> SeamVisibility {
    let mut first_at: std::collections::BTreeMap<[u64; 3], u32> = Default::default();
    let welded_index: Vec<u32> = mesh
        .positions
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let bits = [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
            *first_at.entry(bits).or_insert(i as u32)
        })
        .collect();
    let welded = TriMesh::new(
        mesh.positions.clone(),
        mesh.triangles
            .iter()
            .map(|t| t.map(|v| welded_index[v as usize]))
            .collect(),
    );
    let topology = Topology::build(&welded);
    let visibility = vertex_visibility(&welded);
    let layout = UvLayout::from_corner_uvs(&welded, &topology, corner_uvs.to_vec());
    let (mut length, mut seen) = (0.0, 0.0);
    for e in layout.seam_edges(&welded, &topology) {
        let [a, b] = topology.edges[e as usize];
        let l = (welded.positions[a as usize] - welded.positions[b as usize]).length();
        length += l;
        seen += l * 0.5 * (visibility[a as usize] + visibility[b as usize]);
    }
    let (mut area, mut surface_seen) = (0.0, 0.0);
    for (f, t) in welded.triangles.iter().enumerate() {
        let a = welded.triangle_area(f);
        area += a;
        surface_seen += a * t.iter().map(|&v| visibility[v as usize]).sum::<f64>() / 3.0;
    }
    SeamVisibility {
        seam_length: length / area.sqrt().max(1e-300),
        seam_visibility: if length > 0.0 { seen / length } else { 0.0 },
        surface_visibility: if area > 0.0 { surface_seen / area } else { 0.0 },
    }
}

/// The `k`-th of the view directions.
fn fibonacci_direction(k: usize) -> DVec3 {
    let golden_angle = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let z = 1.0 - (2 * k + 1) as f64 / DIRECTIONS as f64;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = golden_angle * k as f64;
    DVec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Each triangle's longest edge.
fn longest_edges(mesh: &TriMesh) -> Vec<f64> {
    (0..mesh.face_count())
        .map(|f| mesh.twice_area_and_longest_squared(f).1.sqrt())
        .collect()
}

/// Area-weighted vertex normals (zero where a vertex has no face with area).
fn vertex_normals(mesh: &TriMesh) -> Vec<DVec3> {
    let mut normals = vec![DVec3::ZERO; mesh.positions.len()];
    for (f, triangle) in mesh.triangles.iter().enumerate() {
        let [a, b, c] = mesh.triangle_positions(f);
        let n = (b - a).cross(c - a);
        if n.is_finite() {
            for &v in triangle {
                normals[v as usize] += n;
            }
        }
    }
    normals.into_iter().map(|n| n.normalize_or_zero()).collect()
}

/// A triangle whose longest edge is under this many pixels is left to its corners' points:
/// any pixel centre it covers lies within that distance of all three corners, so in their
/// pixel (under half a pixel from the centre in each coordinate), and the depth it would
/// write there, a mix of theirs, is no nearer than the nearest of theirs. Drawing it would
/// change nothing; at a million faces half the triangles are that small, and skipping them saves
/// reading their corners from all over memory. (Under half a pixel, with room for rounding.)
const POINT_SIZED_PIXELS: f64 = 0.45;

/// Which vertices are seen looking along `direction` (from far away on its negative side);
/// `longest_edges` holds each triangle's longest edge in 3D, no shorter than in the image.
fn seen_from(
    mesh: &TriMesh,
    normals: &[DVec3],
    longest_edges: &[f64],
    direction: DVec3,
) -> Vec<bool> {
    let helper = if direction.x.abs() < 0.9 {
        DVec3::X
    } else {
        DVec3::Y
    };
    let u = helper.cross(direction).normalize();
    let v = direction.cross(u);
    let projected: Vec<DVec2> = mesh
        .positions
        .iter()
        .map(|p| DVec2::new(p.dot(u), p.dot(v)))
        .collect();
    let depth: Vec<f64> = mesh.positions.iter().map(|p| p.dot(direction)).collect();
    let (mut low, mut high) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for p in &projected {
        (low, high) = (low.min(*p), high.max(*p));
    }
    let extent = (high - low).max_element();
    let facing = |i: usize| normals[i].dot(direction) <= -MIN_FACING_COSINE;
    if !(extent.is_finite() && extent > 0.0) {
        // A point or a non-finite mesh: nothing hides anything.
        return (0..mesh.positions.len()).map(facing).collect();
    }
    let pixel = extent / (RESOLUTION as f64 - 1.0);
    // Each vertex in image coordinates with its depth, side by side: a triangle reads its
    // corners from one place each.
    let image: Vec<(DVec2, f64)> = projected
        .iter()
        .zip(&depth)
        .map(|(&p, &d)| ((p - low) / pixel, d))
        .collect();
    let cell = |q: DVec2| {
        let clamp = |x: f64| (x.max(0.0) as usize).min(RESOLUTION - 1);
        clamp(q.y) * RESOLUTION + clamp(q.x)
    };
    let point_sized = POINT_SIZED_PIXELS * pixel;
    let mut nearest = vec![f64::INFINITY; RESOLUTION * RESOLUTION];
    for (triangle, &longest) in mesh.triangles.iter().zip(longest_edges) {
        if longest < point_sized {
            continue;
        }
        let [(a, da), (b, db), (c, dc)] = triangle.map(|i| image[i as usize]);
        let area = (b - a).perp_dot(c - a);
        if area == 0.0 || !area.is_finite() {
            continue;
        }
        let (lo, hi) = (a.min(b).min(c), a.max(b).max(c));
        let first = |x: f64| (x - 0.5).ceil().max(0.0) as usize;
        let last = |x: f64| ((x - 0.5).floor().max(-1.0) + 1.0).min(RESOLUTION as f64) as usize;
        for y in first(lo.y)..last(hi.y) {
            for x in first(lo.x)..last(hi.x) {
                let p = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                // Barycentric weights from the signed areas, positive inside either winding.
                let wa = (b - p).perp_dot(c - p) / area;
                let wb = (c - p).perp_dot(a - p) / area;
                let wc = 1.0 - wa - wb;
                if wa >= 0.0 && wb >= 0.0 && wc >= 0.0 {
                    let d = wa * da + wb * db + wc * dc;
                    let slot = &mut nearest[y * RESOLUTION + x];
                    *slot = slot.min(d);
                }
            }
        }
    }
    for &(q, d) in &image {
        let slot = &mut nearest[cell(q)];
        *slot = slot.min(d);
    }
    let tolerance = DEPTH_TOLERANCE_PIXELS * pixel;
    image
        .iter()
        .enumerate()
        .map(|(i, &(q, d))| facing(i) && d <= nearest[cell(q)] + tolerance)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nearest_vertex(mesh: &TriMesh, p: DVec3) -> usize {
        (0..mesh.positions.len())
            .min_by(|&a, &b| {
                (mesh.positions[a] - p)
                    .length_squared()
                    .total_cmp(&(mesh.positions[b] - p).length_squared())
            })
            .unwrap()
    }

    #[test]
    fn a_convex_surface_is_seen_from_about_half_the_directions_everywhere() {
        let mesh = crate::fixtures::uv_sphere(24, 48);
        let visibility = vertex_visibility(&mesh);
        let (low, high) = visibility
            .iter()
            .fold((1.0f64, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
        // Facing with cosine ≥ 0.2: the cap of such directions is 40 % of the sphere.
        assert!(low >= 0.3 && high <= 0.5, "visibility from {low} to {high}");
    }

    #[test]
    fn the_floor_of_a_deep_channel_is_hidden_by_its_walls() {
        // A channel 1 wide, 2 deep and 4 long, open at the top: its floor's middle is seen
        // only through the opening, a flat square's middle from the whole facing cap.
        let wall = 2.0;
        let channel = crate::fixtures::grid(48, |s, t| {
            let (x, z) = if s < 1.0 / 3.0 {
                (0.0, wall * (1.0 - 3.0 * s))
            } else if s < 2.0 / 3.0 {
                (3.0 * s - 1.0, 0.0)
            } else {
                (1.0, wall * (3.0 * s - 2.0))
            };
            DVec3::new(x, 4.0 * t, z)
        });
        let floor = nearest_vertex(&channel, DVec3::new(0.5, 2.0, 0.0));
        let in_channel = vertex_visibility(&channel)[floor];
        let flat = crate::fixtures::flat_square(16);
        let middle = nearest_vertex(&flat, DVec3::new(0.5, 0.5, 0.0));
        let in_the_open = vertex_visibility(&flat)[middle];
        assert!(
            in_channel < 0.4 * in_the_open && in_the_open > 0.3,
            "the channel's floor {in_channel} against a flat square's {in_the_open}"
        );
    }

    #[test]
    fn armadillo_has_hidden_folds_and_the_same_visibility_every_run() {
        let mesh = crate::fixtures::shared_mesh("armadillo.obj");
        let visibility = vertex_visibility(&mesh);
        let mean = visibility.iter().sum::<f64>() / visibility.len() as f64;
        let hidden = visibility.iter().filter(|&&v| v < 0.2).count();
        assert!((0.15..0.45).contains(&mean), "mean visibility {mean}");
        assert!(
            hidden > visibility.len() / 100,
            "{hidden} vertices seen from few directions"
        );
        assert_eq!(visibility, vertex_visibility(&mesh), "the same bits again");
    }

    #[test]
    fn triangles_left_to_their_points_change_no_visibility() {
        // In front of a floor (its triangles a few pixels across), a fine patch (its
        // triangles a third of a pixel across, left to their points) and a coarser one (a
        // pixel and more, whose points alone would leave holes: leaving them to their points
        // too, from 1.8 pixels, fails), seen from in front, from behind and aslant.
        let floor = crate::fixtures::grid(100, |s, t| DVec3::new(s, t, 0.0));
        let front = vertex_normals(&floor)[0].z.signum();
        let patch = |n: usize, corner: f64| {
            crate::fixtures::grid(n, move |s, t| {
                DVec3::new(corner + 0.2 * s, corner + 0.2 * t, 0.3 * front)
            })
        };
        let parts = [patch(200, 0.4), patch(40, 0.1037), floor];
        let (mut positions, mut triangles) = (Vec::new(), Vec::new());
        for part in &parts {
            let offset = positions.len() as u32;
            positions.extend_from_slice(&part.positions);
            triangles.extend(part.triangles.iter().map(|t| t.map(|v| v + offset)));
        }
        let mesh = TriMesh::new(positions, triangles);
        let normals = vertex_normals(&mesh);
        let longest = longest_edges(&mesh);
        let every_triangle = vec![f64::INFINITY; mesh.face_count()];
        let [under_fine, under_coarse, in_the_open] = [(0.5, 0.5), (0.2, 0.2), (0.8, 0.2)]
            .map(|(x, y)| nearest_vertex(&mesh, DVec3::new(x, y, 0.0)));
        let facing_the_floor = -front * DVec3::Z;
        let aslant = (facing_the_floor + DVec3::new(0.3, 0.2, 0.0)).normalize();
        for direction in [facing_the_floor, -facing_the_floor, aslant] {
            // The image spans at least the floor's side of 1.
            let pixel = 1.0 / (RESOLUTION as f64 - 1.0);
            let skipped = longest.iter().filter(|&&l| l < POINT_SIZED_PIXELS * pixel);
            assert!(
                skipped.count() >= parts[0].face_count(),
                "the fine patch is skipped"
            );
            let seen = seen_from(&mesh, &normals, &longest, direction);
            assert_eq!(seen, seen_from(&mesh, &normals, &every_triangle, direction));
            if direction == facing_the_floor {
                // The patches hide the floor behind them, and only there.
                assert!(!seen[under_fine] && !seen[under_coarse] && seen[in_the_open]);
            }
        }
    }

    #[test]
    fn seams_are_found_whether_charts_share_vertices_or_not() {
        // The unit square in two charts, left and right of x = 0.5: one seam of length 1.
        let shared = crate::fixtures::flat_square(4);
        let right = |mesh: &TriMesh, f: usize| {
            let [a, b, c] = mesh.triangle_positions(f);
            (a.x + b.x + c.x) / 3.0 > 0.5
        };
        let uvs_of = |mesh: &TriMesh, split: bool| -> Vec<DVec2> {
            (0..mesh.face_count())
                .flat_map(|f| {
                    let shift = if split && right(mesh, f) { 2.0 } else { 0.0 };
                    mesh.triangle_positions(f)
                        .map(|p| DVec2::new(p.x + shift, p.y))
                })
                .collect()
        };
        let whole = seam_visibility(&shared, &uvs_of(&shared, false));
        assert_eq!(whole.seam_length, 0.0);
        let cut = seam_visibility(&shared, &uvs_of(&shared, true));
        assert!((cut.seam_length - 1.0).abs() < 1e-12, "{cut:?}");
        // The right chart with vertices of its own, as xatlas writes a file.
        let mut positions = shared.positions.clone();
        let triangles = (0..shared.face_count())
            .map(|f| {
                let t = shared.triangles[f];
                if !right(&shared, f) {
                    return t;
                }
                t.map(|v| {
                    positions.push(shared.positions[v as usize]);
                    positions.len() as u32 - 1
                })
            })
            .collect();
        let split = TriMesh::new(positions, triangles);
        let apart = seam_visibility(&split, &uvs_of(&split, true));
        assert!((apart.seam_length - 1.0).abs() < 1e-12, "{apart:?}");
        // A flat square is seen from the directions it faces, its seam as much as the rest.
        assert!(
            (apart.seam_visibility - apart.surface_visibility).abs() < 0.05,
            "{apart:?}"
        );
    }
}
