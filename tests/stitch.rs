//! Stitch in the pipeline: two neighbouring islands of the segmented mug joined so that the
//! corners on both sides of their shared seam have one UV, the larger not moved by a bit, no
//! triangle folded, and the result kept through a solve.

use uvlab::mesh::{FaceId, Topology};
use uvlab::unwrap::kept_uvs::unwrap_selected;
use uvlab::unwrap::pipeline::{self, Progress};
use uvlab::unwrap::{SeamChoice, Segmentation, Settings};

#[test]
fn stitch_closes_the_seam_moves_only_the_smaller_island_and_folds_nothing() {
    let mesh = uvlab::io::obj_from_bytes(uvlab::io::BUILTIN_MUG_OBJ)
        .unwrap()
        .mesh;
    let topology = Topology::build(&mesh);
    let settings = Settings {
        // A tight budget: small islands, which stitch without folding (two large islands
        // that the segmentation would not merge need not).
        seams: SeamChoice::Charts(Segmentation::with_budget(1.005)),
        ..Default::default()
    };
    let before = pipeline::compute(&mesh, &topology, &settings, &Progress::default()).unwrap();
    let layout = &before.layout;
    let chart_of = |f: u32| layout.face_chart[f as usize];
    let size = |c: u32| layout.face_chart.iter().filter(|&&x| x == c).count();
    // Two neighbouring islands, the smaller as small as any such pair has it.
    let e = *before
        .seam_edges
        .iter()
        .filter(|&&e| {
            let faces = topology.edge_faces(e);
            faces.len() == 2 && chart_of(faces[0]) != chart_of(faces[1])
        })
        .min_by_key(|&&e| {
            let faces = topology.edge_faces(e);
            (size(chart_of(faces[0])).min(size(chart_of(faces[1]))), e)
        })
        .unwrap();
    let faces = topology.edge_faces(e);
    let (mut fixed, mut moving) = (chart_of(faces[0]), chart_of(faces[1]));
    if size(moving) > size(fixed) {
        std::mem::swap(&mut fixed, &mut moving);
    }
    let stitched =
        uvlab::unwrap::stitch::stitch(&mesh, &topology, layout, &before.seam_edges, fixed, moving)
            .unwrap();
    assert_eq!(stitched.folded, 0);
    let mut after = layout.clone();
    for (f, uvs) in &stitched.faces {
        after.face_uvs_mut(FaceId(*f)).copy_from_slice(uvs);
    }
    let mut seams = before.seam_edges.clone();
    seams.retain(|e| stitched.edges.binary_search(e).is_err());
    let held = unwrap_selected(
        &mesh,
        &topology,
        &settings,
        &after,
        &seams,
        &vec![false; mesh.face_count()],
    );
    let outcome = pipeline::compute(&mesh, &topology, &held, &Progress::default()).unwrap();
    assert_eq!(outcome.report.flipped_triangles, 0);
    assert_eq!(outcome.layout.chart_count, layout.chart_count - 1);
    // The larger island (and every other) has its bytes; the smaller its stitched UVs.
    for f in 0..mesh.face_count() {
        let face = FaceId::from_index(f);
        let moved = chart_of(f as u32) == moving;
        let want = if moved {
            after.face_uvs(face)
        } else {
            layout.face_uvs(face)
        };
        assert_eq!(outcome.layout.face_uvs(face), want, "face {f}");
    }
    // One UV at each end of every stitched edge.
    for &e in &stitched.edges {
        let faces = topology.edge_faces(e);
        for v in topology.edges[e as usize] {
            let uv = |f: u32| outcome.layout.uv(mesh.corner_of(FaceId(f), v).unwrap());
            assert_eq!(uv(faces[0]), uv(faces[1]), "edge {e}, vertex {v}");
        }
    }
}

#[test]
fn straighten_keeps_the_island_its_size() {
    let mesh = uvlab::io::obj_from_bytes(uvlab::io::BUILTIN_MUG_OBJ)
        .unwrap()
        .mesh;
    let topology = Topology::build(&mesh);
    let before =
        pipeline::compute(&mesh, &topology, &Settings::default(), &Progress::default()).unwrap();
    let layout = &before.layout;
    let border: Vec<u32> = before.seam_edges.clone();
    let mut chain = vec![border[border.len() / 2]];
    let mut end = topology.edges[chain[0] as usize][1];
    while chain.len() < 6 {
        let next = border
            .iter()
            .copied()
            .find(|e| !chain.contains(e) && topology.edges[*e as usize].contains(&end))
            .unwrap();
        let [a, b] = topology.edges[next as usize];
        end = if a == end { b } else { a };
        chain.push(next);
    }
    let done = uvlab::unwrap::straighten::straighten(&mesh, &topology, layout, &chain).unwrap();
    let area = |uvs: &mut dyn Iterator<Item = [glam::DVec2; 3]>| -> f64 {
        uvs.map(|[a, b, c]| 0.5 * (b - a).perp_dot(c - a)).sum()
    };
    let old = area(&mut done.faces.iter().map(|(f, _)| layout.face_uvs(FaceId(*f))));
    let new = area(&mut done.faces.iter().map(|(_, uvs)| *uvs));
    eprintln!("area {old} -> {new}, folded {}", done.folded);
    assert!((new / old - 1.0).abs() < 0.2, "area {old} -> {new}");
}
