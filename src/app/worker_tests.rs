//! The solver thread under rapid requests: the newest wins, stale replies are dropped and a
//! superseded run is cancelled.

use super::worker::*;
use crate::mesh::{Topology, TriMesh};
use crate::unwrap::Method;
use crate::unwrap::Settings;
use crate::unwrap::pipeline::{self, Progress};
use glam::DVec2;
use std::sync::Arc;
use std::time::Duration;

fn settings(method: Method) -> Settings {
    Settings {
        method,
        ..Settings::default()
    }
}

fn sphere_cap(rings: usize) -> (Arc<TriMesh>, Arc<Topology>) {
    let mesh = crate::fixtures::sphere_cap(rings, 2 * rings, 120.0);
    let topology = Topology::build(&mesh);
    (Arc::new(mesh), Arc::new(topology))
}

/// The layout [`pipeline::compute`] gives for `settings`, without the worker.
fn direct(mesh: &TriMesh, topology: &Topology, settings: &Settings) -> Vec<DVec2> {
    pipeline::compute(mesh, topology, settings, &Progress::default())
        .unwrap()
        .layout
        .corner_uvs
}

#[test]
fn rapid_requests_end_in_the_last_requests_layout() {
    let (mesh, topology) = sphere_cap(40);
    let mut worker = Worker::start(|| {});
    let methods = [
        Method::Slim,
        Method::Harmonic,
        Method::Arap,
        Method::Tutte,
        Method::Lscm,
    ];
    for method in methods {
        worker.request(mesh.clone(), topology.clone(), settings(method));
    }
    let reply = worker.wait().expect("the newest request is answered");
    assert_eq!(reply.generation, methods.len() as u64);
    assert_eq!(
        reply.result.unwrap().layout.corner_uvs,
        direct(&mesh, &topology, &settings(Method::Lscm)),
        "the layout is the last request's"
    );
    assert!(!worker.busy);
    assert!(worker.poll().is_none(), "no older reply comes after it");
}

#[test]
fn a_reply_that_arrives_after_a_newer_request_is_dropped() {
    let (mesh, topology) = sphere_cap(40);
    let mut worker = Worker::start(|| {});
    worker.request(mesh.clone(), topology.clone(), settings(Method::Tutte));
    // Time for the first reply to be sent (if it is not, the first request is cancelled
    // instead, and the assertions below hold all the same).
    std::thread::sleep(Duration::from_millis(1500));
    worker.request(mesh.clone(), topology.clone(), settings(Method::Harmonic));
    let reply = worker.wait().expect("the newest request is answered");
    assert_eq!(reply.generation, 2, "the stale Tutte reply is not taken");
    assert_eq!(
        reply.result.unwrap().layout.corner_uvs,
        direct(&mesh, &topology, &settings(Method::Harmonic))
    );
}

#[test]
fn a_superseded_run_is_cancelled_and_not_kept() {
    // 90k faces: SLIM runs for seconds here, far longer than the pause below.
    let (mesh, topology) = sphere_cap(150);
    let mut worker = Worker::start(|| {});
    let long = Settings {
        iterative: crate::unwrap::Iterative {
            iterations: Some(crate::unwrap::settings::MAX_ITERATIONS),
            ..Default::default()
        },
        ..settings(Method::Slim)
    };
    worker.request(mesh.clone(), topology.clone(), long.clone());
    // The worker picks the long run up (had it not, it would skip it for the newer one).
    std::thread::sleep(Duration::from_millis(20));
    worker.request(mesh.clone(), topology.clone(), settings(Method::Tutte));
    assert!(worker.wait().unwrap().result.is_ok());
    // Tutte is kept for recall; the SLIM run, cancelled, is not.
    worker.request(mesh.clone(), topology.clone(), settings(Method::Tutte));
    assert!(
        worker.wait().unwrap().cached,
        "a finished result is recalled"
    );
    worker.request(mesh.clone(), topology.clone(), long);
    // Ended early (a recalled result would have come back at once, marked cached).
    std::thread::sleep(Duration::from_millis(20));
    worker.stop_iterating();
    let again = worker.wait().unwrap();
    assert!(!again.cached, "the cancelled run left no result behind");
    assert!(again.result.is_ok());
}
