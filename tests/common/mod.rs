//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// `../shared/meshes/NAME` beside the checkout (CI lays a copy of shared/ there).
pub fn shared_mesh(name: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/meshes")
        .join(name);
    assert!(
        path.exists(),
        "test mesh {} is missing: shared/ must sit beside the checkout",
        path.display()
    );
    path
}

/// Runs the uvlab binary with `args`.
pub fn uvlab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_uvlab"))
        .args(args)
        .output()
        .expect("the uvlab binary runs")
}

pub fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}
