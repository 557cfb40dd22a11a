//! The pipeline on small meshes built from the input (up to 12 vertices, 16 faces, any
//! positions, any method and seam mode): an error or finite UVs, never a panic or a hang.
#![no_main]

use glam::DVec3;
use libfuzzer_sys::fuzz_target;
use uvlab::mesh::{Topology, TriMesh};
use uvlab::unwrap::{Method, SeamChoice, Settings, pipeline};

fuzz_target!(|bytes: &[u8]| {
    let mut bytes = bytes.iter().copied();
    let mut next = move || bytes.next();
    let (Some(vertex_count), Some(face_count), Some(mode)) = (next(), next(), next()) else {
        return;
    };
    let vertex_count = 3 + vertex_count as usize % 10;
    let face_count = 1 + face_count as usize % 16;
    // Coordinates on a coarse lattice, so that coincident and collinear points are common.
    let mut coordinate = || next().map_or(0.0, |b| (b % 16) as f64 / 4.0 - 2.0);
    let positions: Vec<DVec3> = (0..vertex_count)
        .map(|_| DVec3::new(coordinate(), coordinate(), coordinate()))
        .collect();
    let mut index = || next().map_or(0, |b| b as u32 % vertex_count as u32);
    let triangles: Vec<[u32; 3]> = (0..face_count)
        .map(|_| [index(), index(), index()])
        .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
        .collect();
    if triangles.is_empty() {
        return;
    }
    let mesh = TriMesh::new(positions, triangles);
    let topology = Topology::build(&mesh);
    let methods = Method::ALL;
    let settings = Settings {
        method: methods[mode as usize % methods.len()],
        seams: match mode / 16 % 4 {
            0 => SeamChoice::Auto,
            1 => SeamChoice::Charts(Default::default()),
            2 => SeamChoice::Sharp { angle: 30.0 },
            _ => SeamChoice::None,
        },
        pack: (mode & 128 != 0).then(Default::default),
        ..Settings::default()
    };
    if let Ok(outcome) =
        pipeline::compute(&mesh, &topology, &settings, &pipeline::Progress::default())
    {
        assert!(outcome.layout.corner_uvs.iter().all(|uv| uv.is_finite()));
    }
});
