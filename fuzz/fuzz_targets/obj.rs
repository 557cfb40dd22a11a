//! Any bytes as an OBJ file: an error or a surface, never a panic; a surface loaded has only
//! finite numbers and indices in range, and its topology builds.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|bytes: &[u8]| {
    if let Ok(surface) = uvlab::io::obj_from_bytes(bytes) {
        uvlab_fuzz_checks::check_surface(&surface);
    }
});

#[path = "checks.rs"]
mod uvlab_fuzz_checks;
