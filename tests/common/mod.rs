//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// `../shared/meshes/NAME` beside the checkout (CI lays a copy of shared/ there).
pub fn shared_mesh(name: &str) -> PathBuf {
    uvlab::fixtures::shared_mesh_path(name)
}

/// Runs the uvlab binary with `args`.
pub fn uvlab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_uvlab"))
        .args(args)
        .output()
        .expect("the uvlab binary runs")
}

/// Runs the uvlab binary with `args`, killing it and failing the test if it runs longer than
/// `seconds`: a hang is a failure, not a CI timeout.
pub fn uvlab_within(seconds: u64, args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_uvlab"))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the uvlab binary runs");
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(seconds);
    while child.try_wait().expect("waits").is_none() {
        if std::time::Instant::now() > deadline {
            child.kill().ok();
            panic!("uvlab {args:?} ran for more than {seconds} s");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}

pub fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// The graph of `edges` (ids of `topology`): its vertices, sorted, and its number of connected
/// components.
pub fn edge_graph(topology: &uvlab::mesh::Topology, edges: &[u32]) -> (Vec<u32>, usize) {
    let mut vertices: Vec<u32> = edges
        .iter()
        .flat_map(|&e| topology.edges[e as usize])
        .collect();
    vertices.sort_unstable();
    vertices.dedup();
    let index = |v: u32| vertices.binary_search(&v).unwrap();
    let mut parent: Vec<usize> = (0..vertices.len()).collect();
    fn find(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            x = parent[x];
        }
        x
    }
    for &e in edges {
        let [a, b] = topology.edges[e as usize];
        let (ra, rb) = (find(&mut parent, index(a)), find(&mut parent, index(b)));
        parent[ra.max(rb)] = ra.min(rb);
    }
    let components = (0..vertices.len())
        .filter(|&i| find(&mut parent, i) == i)
        .count();
    (vertices, components)
}

/// Every file below `folder` (a source tree), in a stable order.
pub fn files_below(folder: &std::path::Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut stack = vec![folder.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}
