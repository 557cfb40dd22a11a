//! Any bytes as a glTF or GLB file, read as `uvlab` reads a file (external buffers resolved
//! in a folder that does not exist): an error or a surface, never a panic or an allocation
//! sized by an unchecked count.
#![no_main]

use libfuzzer_sys::fuzz_target;
use uvlab::io::{Format, from_bytes};

fuzz_target!(|bytes: &[u8]| {
    let (format, name) = if bytes.starts_with(b"glTF") {
        (Format::Glb, "/nonexistent-uvlab-fuzz/in.glb")
    } else {
        (Format::Gltf, "/nonexistent-uvlab-fuzz/in.gltf")
    };
    if let Ok(surface) = from_bytes(format, std::path::Path::new(name), bytes) {
        uvlab_fuzz_checks::check_surface(&surface);
    }
});

#[path = "checks.rs"]
mod uvlab_fuzz_checks;
