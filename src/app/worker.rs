//! The solver thread. The UI sends a request for every change; the worker always takes the
//! newest one waiting, and a request that is superseded while it runs is cancelled through
//! its flag (checked between the pipeline's stages), so the UI never waits on a solve.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};

use crate::mesh::{Topology, TriMesh};
use crate::unwrap::Settings;
use crate::unwrap::pipeline::{self, Outcome, PipelineError, Progress};

pub struct Request {
    pub generation: u64,
    pub mesh: Arc<TriMesh>,
    pub topology: Arc<Topology>,
    pub settings: Settings,
    cancel: Arc<AtomicBool>,
}

pub struct Reply {
    pub generation: u64,
    pub result: Result<Outcome, String>,
}

pub struct Worker {
    requests: Sender<Request>,
    replies: Receiver<Reply>,
    /// The cancel flag of the newest request sent.
    newest_cancel: Option<Arc<AtomicBool>>,
    /// Generation of the newest request, and whether its reply is still to come.
    pub newest: u64,
    pub busy: bool,
}

impl Worker {
    /// Starts the thread; `wake` is called when a reply is ready (to repaint the UI).
    pub fn start(wake: impl Fn() + Send + 'static) -> Self {
        let (requests, inbox) = channel::<Request>();
        let (outbox, replies) = channel::<Reply>();
        std::thread::Builder::new()
            .name("uvlab solver".into())
            .spawn(move || {
                while let Ok(mut request) = inbox.recv() {
                    // Newest wins: skip everything that queued up behind it.
                    loop {
                        match inbox.try_recv() {
                            Ok(newer) => request = newer,
                            Err(TryRecvError::Empty) => break,
                            Err(TryRecvError::Disconnected) => return,
                        }
                    }
                    let result = pipeline::compute(
                        &request.mesh,
                        &request.topology,
                        &request.settings,
                        &Progress::cancellable(&request.cancel),
                    );
                    let result = match result {
                        Ok(outcome) => Ok(outcome),
                        Err(PipelineError::Cancelled) => continue,
                        Err(error) => Err(error.to_string()),
                    };
                    if request.cancel.load(Ordering::Relaxed) {
                        continue;
                    }
                    let reply = Reply {
                        generation: request.generation,
                        result,
                    };
                    if outbox.send(reply).is_err() {
                        return;
                    }
                    wake();
                }
            })
            .expect("the solver thread starts");
        Self {
            requests,
            replies,
            newest_cancel: None,
            newest: 0,
            busy: false,
        }
    }

    /// Asks for a solve; any older request still running is cancelled.
    pub fn request(&mut self, mesh: Arc<TriMesh>, topology: Arc<Topology>, settings: Settings) {
        if let Some(old) = self.newest_cancel.take() {
            old.store(true, Ordering::Relaxed);
        }
        self.newest += 1;
        let cancel = Arc::new(AtomicBool::new(false));
        self.newest_cancel = Some(cancel.clone());
        self.busy = true;
        let request = Request {
            generation: self.newest,
            mesh,
            topology,
            settings,
            cancel,
        };
        // The thread only ends with the app.
        let _ = self.requests.send(request);
    }

    /// The reply to the newest request, if it has arrived (older replies are dropped).
    pub fn poll(&mut self) -> Option<Reply> {
        let mut newest = None;
        while let Ok(reply) = self.replies.try_recv() {
            if reply.generation == self.newest {
                newest = Some(reply);
            }
        }
        if newest.is_some() {
            self.busy = false;
        }
        newest
    }

    /// Blocks until the newest request's reply arrives (tests and the headless paths only).
    pub fn wait(&mut self) -> Option<Reply> {
        while self.busy {
            match self.replies.recv() {
                Ok(reply) if reply.generation == self.newest => {
                    self.busy = false;
                    return Some(reply);
                }
                Ok(_) => {}
                Err(_) => return None,
            }
        }
        None
    }
}
