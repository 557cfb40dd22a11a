//! Any bytes as a glTF or GLB file (external buffers resolved in an empty folder): an error or
//! a surface, never a panic or an allocation sized by an unchecked count.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|bytes: &[u8]| {
    let path = std::path::Path::new("/nonexistent-uvlab-fuzz/in.gltf");
    if let Ok(surface) = uvlab::io::gltf::load(path, bytes) {
        uvlab_fuzz_checks::check_surface(&surface);
    }
});

#[path = "checks.rs"]
mod uvlab_fuzz_checks;
