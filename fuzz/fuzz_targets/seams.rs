//! Any text as a seams file for a small grid: an error, or edge ids of that grid, sorted.
#![no_main]

use libfuzzer_sys::fuzz_target;
use uvlab::mesh::Topology;

fuzz_target!(|bytes: &[u8]| {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    let mesh = uvlab::fixtures::flat_square(4);
    let topology = Topology::build(&mesh);
    if let Ok(edges) = uvlab::io::seams_file::parse(text, &topology, mesh.vertex_count()) {
        assert!(edges.windows(2).all(|w| w[0] < w[1]));
        assert!(edges.iter().all(|&e| (e as usize) < topology.edges.len()));
    }
});
