//! Any text as a pins file for 25 vertices: an error, or pins on those vertices at finite UVs.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|bytes: &[u8]| {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    if let Ok(pins) = uvlab::io::pins::parse(text, 25) {
        assert!(pins.iter().all(|p| p.vertex.0 < 25 && p.uv.is_finite()));
    }
});
