//! Any bytes as an OBJ file, read as `uvlab` reads a file: an error or a surface, never a
//! panic; a surface has only finite numbers and indices in range, and its topology builds.
#![no_main]

use libfuzzer_sys::fuzz_target;
use uvlab::io::{Format, from_bytes};

fuzz_target!(|bytes: &[u8]| {
    let path = std::path::Path::new("/nonexistent-uvlab-fuzz/in.obj");
    if let Ok(surface) = from_bytes(Format::Obj, path, bytes) {
        uvlab_fuzz_checks::check_surface(&surface);
    }
});

#[path = "checks.rs"]
mod uvlab_fuzz_checks;
