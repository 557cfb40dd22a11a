//! The charts segmentation on meshes large enough for its every stage (growing, splits,
//! merges, cuts for packing, packing): a grid of up to 16 × 16 squares, each vertex lifted by
//! the input (flat, folded, spiked or collapsed regions, and vertices moved onto their
//! neighbours), squares left out where the input says (holes, islands, pieces joined at a
//! vertex), any method, segmentation knobs, margin and texture size: an error or a sound
//! layout (no flip, no overlap, every UV finite), never a panic or a hang.
#![no_main]

use glam::DVec3;
use libfuzzer_sys::fuzz_target;
use uvlab::mesh::{Topology, TriMesh};
use uvlab::pack::PackOptions;
use uvlab::unwrap::{Method, SeamChoice, Segmentation, Settings, pipeline};

fuzz_target!(|bytes: &[u8]| {
    let mut bytes = bytes.iter().copied();
    let mut next = move || bytes.next();
    let (Some(size), Some(mode), Some(knobs), Some(texture)) = (next(), next(), next(), next())
    else {
        return;
    };
    let n = 2 + size as usize % 15;
    // Heights on a coarse lattice, so that flat runs, folds and coincident points are common;
    // the input past its end leaves the rest flat.
    let mut heights = Vec::with_capacity((n + 1) * (n + 1));
    let mut collapsed = Vec::with_capacity((n + 1) * (n + 1));
    for _ in 0..(n + 1) * (n + 1) {
        let b = next().unwrap_or(0);
        heights.push((b % 32) as f64 / 8.0 - 2.0);
        collapsed.push(b % 32 >= 28);
    }
    let mut positions: Vec<DVec3> = (0..(n + 1) * (n + 1))
        .map(|k| {
            let (i, j) = ((k % (n + 1)) as f64, (k / (n + 1)) as f64);
            // Bent around an axis, so that the charts have something to be cut for.
            let angle = i / n as f64 * std::f64::consts::PI * (1 + knobs % 4) as f64 * 0.5;
            DVec3::new(angle.cos() * 3.0, angle.sin() * 3.0, j * 0.5) * (1.0 + 0.1 * heights[k])
        })
        .collect();
    // With bit 3 of the texture byte, the highest vertices are moved onto the vertex before
    // them in their row, as a damaged scan leaves them: edges of no length, faces with no
    // area, and faces lying on one another.
    if texture & 8 != 0 {
        for k in 1..positions.len() {
            if collapsed[k] && k % (n + 1) != 0 {
                positions[k] = positions[k - 1];
            }
        }
    }
    // One bit per square: left out or not (all kept once the input runs out).
    let mut triangles = Vec::new();
    let mut bits = 0u32;
    let mut left = 0;
    for j in 0..n {
        for i in 0..n {
            if left == 0 {
                bits = next().map_or(0, u32::from);
                left = 8;
            }
            left -= 1;
            if bits & (1 << left) != 0 && (i + j) % 3 == 0 {
                continue;
            }
            let v = |i: usize, j: usize| (j * (n + 1) + i) as u32;
            triangles.push([v(i, j), v(i + 1, j), v(i + 1, j + 1)]);
            triangles.push([v(i, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    if triangles.is_empty() {
        return;
    }
    let mesh = TriMesh::new(positions, triangles);
    let topology = Topology::build(&mesh);
    let methods = Method::ALL;
    let segmentation = Segmentation {
        min_hull_fill: (knobs / 32 % 4) as f64 * 0.3,
        ..Segmentation::with_budget(1.01 + (knobs / 4 % 8) as f64 * 0.04)
    };
    let settings = Settings {
        method: methods[mode as usize % methods.len()],
        seams: SeamChoice::Charts(segmentation),
        // Textures of 32 to 512 texels: the packing grid's columns follow them, so small
        // ones keep each input fast under the sanitizer, and margins become large.
        pack: (mode & 128 != 0).then(|| PackOptions {
            margin_texels: (mode / 16 % 8) as f64,
            texture_size: 32 << (texture % 5),
            ..PackOptions::default()
        }),
        ..Settings::default()
    };
    if let Ok(outcome) =
        pipeline::compute(&mesh, &topology, &settings, &pipeline::Progress::default())
    {
        assert!(outcome.layout.corner_uvs.iter().all(|uv| uv.is_finite()));
        // Charts are split until each is sound (a single triangle always is).
        assert!(
            outcome.maps.iter().all(|m| !m.flipped),
            "a flipped triangle"
        );
        assert!(
            outcome.overlapping_pairs.is_empty(),
            "overlapping triangles: {:?}",
            outcome.overlapping_pairs
        );
        if settings.pack.is_some() {
            assert!(
                outcome
                    .layout
                    .corner_uvs
                    .iter()
                    .all(|uv| (-1e-9..=1.0 + 1e-9).contains(&uv.x)
                        && (-1e-9..=1.0 + 1e-9).contains(&uv.y)),
                "a packed UV outside the unit square"
            );
        }
    }
});
