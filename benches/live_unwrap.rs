//! Live unwrap: after one seam edit on armadillo (86k faces) cut into its segmentation's
//! charts, the time from the edit to the new layout when the solve reuses the charts the edit
//! did not touch, against the full re-solve of every chart beside it. Both run the whole
//! pipeline the editor's worker runs (cutting, solving, packing, distortion and overlaps).
//! Packed, three ways: every island packed anew, and (as the editor's live unwrap does) every
//! island the edit did not touch held where it was, the new pieces placed around them.

use criterion::{Criterion, criterion_group, criterion_main};
use uvlab::fixtures;
use uvlab::mesh::Topology;
use uvlab::unwrap::chart_cache::ChartCache;
use uvlab::unwrap::island_moves::{self, IslandMove};
use uvlab::unwrap::pipeline::{self, Progress};
use uvlab::unwrap::{SeamChoice, Settings};

fn live_unwrap(c: &mut Criterion) {
    let mesh = fixtures::shared_mesh("armadillo.obj");
    let topology = Topology::build(&mesh);
    let progress = Progress::default();
    let segmented = Settings {
        seams: SeamChoice::Charts(Default::default()),
        ..Default::default()
    };
    let seams = pipeline::compute(&mesh, &topology, &segmented, &progress)
        .expect("armadillo segments")
        .seam_edges;
    let mut group = c.benchmark_group("live unwrap, armadillo in charts");
    group.sample_size(10);
    for (packed, held) in [(false, false), (true, false), (true, true)] {
        let settings = Settings {
            seams: SeamChoice::Edges {
                edges: seams.clone(),
            },
            pack: packed.then(Default::default),
            ..Default::default()
        };
        let mut cache = ChartCache::new();
        let before = pipeline::compute_reusing(&mesh, &topology, &settings, &progress, &mut cache)
            .expect("armadillo unwraps");
        // The edit: one seam edge more, inside a chart and touching a seam (as a brush stroke
        // begins), so that it cuts into one chart. Toggled on and off, so each run edits.
        let layout = &before.layout;
        let on_seam: Vec<bool> = {
            let mut on = vec![false; mesh.vertex_count()];
            for v in seams.iter().flat_map(|&e| topology.edges[e as usize]) {
                on[v as usize] = true;
            }
            on
        };
        let edge = (0..topology.edges.len() as u32)
            .find(|&e| {
                let faces = topology.edge_faces(e);
                faces.len() == 2
                    && layout.face_chart[faces[0] as usize] == layout.face_chart[faces[1] as usize]
                    && topology.edges[e as usize]
                        .iter()
                        .any(|&v| on_seam[v as usize])
            })
            .expect("a chart edge touching a seam");
        let mut with_edge = seams.clone();
        with_edge.push(edge);
        with_edge.sort_unstable();
        // Held: every island but the one the edge cuts, where it is (what the editor's live
        // unwrap sends).
        let touched = layout.face_chart[topology.edge_faces(edge)[0] as usize];
        let first_face = island_moves::naming_faces(layout);
        let moves: Vec<IslandMove> = (0..layout.chart_count)
            .filter(|&c| held && c as u32 != touched)
            .map(|c| IslandMove {
                face: first_face[c],
                transform: before.chart_placements[c],
                held: true,
            })
            .collect();
        let edited = [with_edge, seams.clone()].map(|edges| Settings {
            seams: SeamChoice::Edges { edges },
            moves: moves.clone(),
            ..settings.clone()
        });
        let packing = match (packed, held) {
            (false, _) => "not packed",
            (true, false) => "packed anew",
            (true, true) => "packed around the held islands",
        };
        let mut turn = 0;
        group.bench_function(
            format!("one seam edit, touched charts only, {packing}"),
            |b| {
                b.iter(|| {
                    turn += 1;
                    let edit = &edited[turn % 2];
                    pipeline::compute_reusing(&mesh, &topology, edit, &progress, &mut cache)
                        .unwrap()
                })
            },
        );
        let outcome =
            pipeline::compute_reusing(&mesh, &topology, &edited[0], &progress, &mut cache).unwrap();
        eprintln!(
            "{packing}: {} charts, {} solved, {} reused, {} in place; stages {:?}",
            outcome.layout.chart_count,
            cache.solved,
            cache.reused,
            cache.overlaps.in_place,
            outcome.timings
        );
        group.bench_function(
            format!("one seam edit, every chart solved, {packing}"),
            |b| b.iter(|| pipeline::compute(&mesh, &topology, &edited[0], &progress).unwrap()),
        );
    }
    group.finish();
}

criterion_group!(benches, live_unwrap);
criterion_main!(benches);
