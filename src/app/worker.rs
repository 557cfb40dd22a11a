//! The solver thread. The UI sends a request for every change; the worker always takes the
//! newest one waiting, and a request that is superseded while it runs is cancelled through
//! its flag (checked between the pipeline's stages, charts and iterations), so the UI never
//! waits on a solve.
//!
//! Iterative methods stream: every accepted iterate goes into the run's [`IterateHistory`],
//! and at most one preview every [`PREVIEW_INTERVAL`] goes to the UI, which shows it while
//! the run goes on; [`Worker::stop_iterating`] ends the iterations with the iterate reached.
//! Finished results are kept per settings ([`CACHED_RESULTS`] of them, for one mesh), so going
//! back to a method or an option already computed is instant.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};
use std::time::{Duration, Instant};

use glam::DVec2;

use crate::mesh::{Topology, TriMesh};
use crate::unwrap::Settings;
use crate::unwrap::chart_cache::ChartCache;
use crate::unwrap::iterates::{ChartShape, IterateHistory, KeptIterate};
use crate::unwrap::pipeline::{self, ChartIterate, Outcome, PipelineError, Progress, Stage};

/// The shortest time between two previews sent to the UI (about 30 a second).
const PREVIEW_INTERVAL: Duration = Duration::from_millis(33);
/// Finished results kept for instant recall.
const CACHED_RESULTS: usize = 8;

pub struct Request {
    pub generation: u64,
    pub mesh: Arc<TriMesh>,
    pub topology: Arc<Topology>,
    pub settings: Settings,
    cancel: Arc<AtomicBool>,
    stop: Arc<AtomicBool>,
}

pub struct Reply {
    pub generation: u64,
    pub result: Result<Outcome, String>,
    /// The iterates of the run (empty for direct methods and for results from the cache).
    pub history: Arc<IterateHistory>,
    /// Whether the result came from the cache.
    pub cached: bool,
    /// The settings the result was computed under.
    pub settings: Settings,
}

/// Where a running iterative method is, for the progress line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IterationProgress {
    pub chart: usize,
    pub charts: usize,
    pub iteration: usize,
    pub iterations: usize,
    pub energy: f64,
    pub elapsed_ms: f64,
}

impl IterationProgress {
    /// "iteration 7 of 20, energy 1.9312" (with the chart when there are several).
    pub fn describe(&self) -> String {
        let chart = if self.charts > 1 {
            format!("chart {} of {}, ", self.chart + 1, self.charts)
        } else {
            String::new()
        };
        format!(
            "{chart}iteration {} of {}, energy {:.4}",
            self.iteration, self.iterations, self.energy
        )
    }
}

/// One iterate while a run goes on: the chart's faces and their corners' UVs.
pub struct Preview {
    pub generation: u64,
    pub progress: IterationProgress,
    pub faces: Vec<u32>,
    pub corner_uvs: Vec<[DVec2; 3]>,
}

/// How far the newest request's chart solves are (a segmentation makes a pass a round).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChartsSolved {
    pub generation: u64,
    pub done: usize,
    pub total: usize,
}

enum Message {
    Preview(Preview),
    Charts(ChartsSolved),
    /// A request's generation, and the stage it began.
    Stage(u64, Stage),
    Reply(Box<Reply>),
}

pub struct Worker {
    requests: Sender<Request>,
    replies: Receiver<Message>,
    /// The cancel and stop flags of the newest request sent.
    newest_flags: Option<(Arc<AtomicBool>, Arc<AtomicBool>)>,
    /// Generation of the newest request, and whether its reply is still to come.
    pub newest: u64,
    pub busy: bool,
    /// The newest preview of the newest request, until taken.
    preview: Option<Preview>,
    /// How far the newest request's chart solves are, while it runs.
    pub charts_solved: Option<ChartsSolved>,
    /// The stage the newest request is in, while it runs.
    pub stage: Option<Stage>,
}

impl Worker {
    /// Starts the thread; `wake` is called when a reply or a preview is ready (to repaint).
    pub fn start(wake: impl Fn() + Send + Sync + 'static) -> Self {
        let (requests, inbox) = channel::<Request>();
        let (outbox, replies) = channel::<Message>();
        std::thread::Builder::new()
            .name("uvlab solver".into())
            .spawn(move || serve(inbox, outbox, wake))
            .expect("the solver thread starts");
        Self {
            requests,
            replies,
            newest_flags: None,
            newest: 0,
            busy: false,
            preview: None,
            charts_solved: None,
            stage: None,
        }
    }

    /// Asks for a solve; any older request still running is cancelled.
    pub fn request(&mut self, mesh: Arc<TriMesh>, topology: Arc<Topology>, settings: Settings) {
        if let Some((cancel, _)) = self.newest_flags.take() {
            cancel.store(true, Ordering::Relaxed);
        }
        self.newest += 1;
        let (cancel, stop) = (
            Arc::new(AtomicBool::new(false)),
            Arc::new(AtomicBool::new(false)),
        );
        self.newest_flags = Some((cancel.clone(), stop.clone()));
        self.busy = true;
        self.preview = None;
        self.charts_solved = None;
        self.stage = None;
        let request = Request {
            generation: self.newest,
            mesh,
            topology,
            settings,
            cancel,
            stop,
        };
        // The thread only ends with the app.
        let _ = self.requests.send(request);
    }

    /// Ends the newest request's iterations with the iterate reached; it then finishes as
    /// usual (packing, distortion) and replies.
    pub fn stop_iterating(&self) {
        if let Some((_, stop)) = &self.newest_flags {
            stop.store(true, Ordering::Relaxed);
        }
    }

    /// Cancels the newest request: it stops at its next check and never replies, and the
    /// layout shown stays.
    pub fn cancel(&mut self) {
        if let Some((cancel, _)) = self.newest_flags.take() {
            cancel.store(true, Ordering::Relaxed);
        }
        self.busy = false;
        self.preview = None;
        self.charts_solved = None;
        self.stage = None;
    }

    /// The reply to the newest request, if it has arrived (older replies are dropped); the
    /// newest preview waiting is kept for [`Self::take_preview`].
    pub fn poll(&mut self) -> Option<Reply> {
        let mut newest = None;
        while let Ok(message) = self.replies.try_recv() {
            self.receive(message, &mut newest);
        }
        newest
    }

    /// The newest preview of the running request, once.
    pub fn take_preview(&mut self) -> Option<Preview> {
        self.preview.take()
    }

    fn receive(&mut self, message: Message, newest: &mut Option<Reply>) {
        match message {
            Message::Preview(preview) if preview.generation == self.newest && self.busy => {
                self.preview = Some(preview);
            }
            Message::Charts(count) if count.generation == self.newest && self.busy => {
                self.charts_solved = Some(count);
            }
            Message::Stage(generation, stage) if generation == self.newest && self.busy => {
                self.stage = Some(stage);
            }
            Message::Reply(reply) if reply.generation == self.newest && self.busy => {
                self.busy = false;
                self.preview = None;
                self.charts_solved = None;
                self.stage = None;
                *newest = Some(*reply);
            }
            _ => {}
        }
    }

    /// Blocks until the newest request's reply arrives (tests and the headless paths only).
    pub fn wait(&mut self) -> Option<Reply> {
        let mut newest = None;
        while self.busy {
            match self.replies.recv() {
                Ok(message) => self.receive(message, &mut newest),
                Err(_) => return None,
            }
        }
        newest
    }
}

/// The thread's loop: newest request first, from the cache when it can.
fn serve(inbox: Receiver<Request>, outbox: Sender<Message>, wake: impl Fn() + Send + Sync) {
    let mut cache: Vec<(Arc<TriMesh>, Settings, Outcome)> = Vec::new();
    // The charts of the newest solve of one mesh: an edit re-solves only those it touched.
    let mut charts = ChartCache::new();
    let mut charts_mesh: Option<Arc<TriMesh>> = None;
    while let Ok(mut request) = inbox.recv() {
        // Newest wins: skip everything that queued up behind it.
        loop {
            match inbox.try_recv() {
                Ok(newer) => request = newer,
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => return,
            }
        }
        cache.retain(|(mesh, _, _)| Arc::ptr_eq(mesh, &request.mesh));
        let hit = cache.iter().position(|(_, s, _)| *s == request.settings);
        let (result, history, cached) = match hit {
            Some(index) => {
                let entry = cache.remove(index);
                let outcome = entry.2.clone();
                cache.push(entry);
                (Ok(outcome), Arc::default(), true)
            }
            None => {
                if !charts_mesh
                    .as_ref()
                    .is_some_and(|m| Arc::ptr_eq(m, &request.mesh))
                {
                    charts = ChartCache::new();
                    charts_mesh = Some(request.mesh.clone());
                }
                let (result, history) = run(&request, &mut charts, &outbox, &wake);
                let result = match result {
                    Ok(outcome) => Ok(outcome),
                    Err(PipelineError::Cancelled) => continue,
                    Err(error) => Err(error.to_string()),
                };
                let stopped = request.stop.load(Ordering::Relaxed);
                if let (Ok(outcome), false) = (&result, stopped) {
                    if cache.len() >= CACHED_RESULTS {
                        cache.remove(0);
                    }
                    cache.push((
                        request.mesh.clone(),
                        request.settings.clone(),
                        outcome.clone(),
                    ));
                }
                (result, Arc::new(history), false)
            }
        };
        if request.cancel.load(Ordering::Relaxed) {
            continue;
        }
        let reply = Reply {
            generation: request.generation,
            result,
            history,
            cached,
            settings: request.settings.clone(),
        };
        if outbox.send(Message::Reply(Box::new(reply))).is_err() {
            return;
        }
        wake();
    }
}

/// The preview of an iterate of the request `generation`: its chart's corner UVs.
fn preview_of(generation: u64, it: &ChartIterate) -> Preview {
    let corner_uvs = it
        .chart_mesh
        .triangles
        .iter()
        .map(|t| t.map(|v| it.iterate.uvs[v as usize]))
        .collect();
    Preview {
        generation,
        progress: IterationProgress {
            chart: it.chart,
            charts: it.charts,
            iteration: it.iterate.iteration,
            iterations: it.iterations,
            energy: it.iterate.energy,
            elapsed_ms: it.iterate.elapsed_ms,
        },
        faces: it.faces.to_vec(),
        corner_uvs,
    }
}

/// One request through the pipeline, keeping its iterates and sending previews.
fn run(
    request: &Request,
    charts: &mut ChartCache,
    outbox: &Sender<Message>,
    wake: &(impl Fn() + Send + Sync),
) -> (Result<Outcome, PipelineError>, IterateHistory) {
    // Each message wakes the app to repaint (unless the app is gone).
    let send = |message: Message| {
        if outbox.send(message).is_ok() {
            wake();
        }
    };
    let history = std::cell::RefCell::new(IterateHistory::default());
    let last_preview = std::cell::Cell::new(None::<Instant>);
    let on_iterate = |it: &ChartIterate| {
        history
            .borrow_mut()
            .remember_chart(it.chart, || ChartShape {
                faces: it.faces.to_vec(),
                triangles: it.chart_mesh.triangles.clone(),
            });
        history.borrow_mut().push(KeptIterate {
            chart: it.chart,
            iteration: it.iterate.iteration,
            energy: it.iterate.energy,
            uvs: Arc::new(it.iterate.uvs.to_vec()),
        });
        if last_preview
            .get()
            .is_some_and(|t| t.elapsed() < PREVIEW_INTERVAL)
        {
            return;
        }
        last_preview.set(Some(Instant::now()));
        send(Message::Preview(preview_of(request.generation, it)));
    };
    let last_count = std::cell::Cell::new(None::<Instant>);
    let on_charts_solved = |done: usize, total: usize| {
        let due = last_count
            .get()
            .is_none_or(|t| t.elapsed() >= PREVIEW_INTERVAL);
        if due || done == total {
            last_count.set(Some(Instant::now()));
            send(Message::Charts(ChartsSolved {
                generation: request.generation,
                done,
                total,
            }));
        }
    };
    let on_stage = |stage: Stage| send(Message::Stage(request.generation, stage));
    let progress = Progress {
        cancel: Some(&request.cancel),
        stop_iterating: Some(&request.stop),
        on_iterate: Some(&on_iterate),
        on_charts_solved: Some(&on_charts_solved),
        on_stage: Some(&on_stage),
    };
    let result = pipeline::compute_reusing(
        &request.mesh,
        &request.topology,
        &request.settings,
        &progress,
        charts,
    );
    (result, history.into_inner())
}
