//! Any text as a session file on a small grid: an error, or settings that validate and unwrap
//! the grid to finite UVs (or fail with an error, not a panic).
#![no_main]

use libfuzzer_sys::fuzz_target;
use uvlab::mesh::Topology;
use uvlab::unwrap::{pipeline, session};

fuzz_target!(|bytes: &[u8]| {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    let Ok(file) = session::parse(text) else {
        return;
    };
    let mesh = uvlab::fixtures::flat_square(4);
    let topology = Topology::build(&mesh);
    let path = std::path::Path::new("fuzz.uvlab");
    let Ok(mut settings) = session::settings_of(path, &file, &mesh, &topology) else {
        return;
    };
    // Bounded work per input: a fuzzer asking for 10,000 SLIM iterations is not a finding.
    if let Some(iterations) = &mut settings.iterative.iterations {
        *iterations = (*iterations).min(5);
    }
    if settings.validate().is_err() {
        return;
    }
    if let Ok(outcome) =
        pipeline::compute(&mesh, &topology, &settings, &pipeline::Progress::default())
    {
        assert!(outcome.layout.corner_uvs.iter().all(|uv| uv.is_finite()));
    }
});
