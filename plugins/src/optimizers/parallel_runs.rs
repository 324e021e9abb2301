//! Independent optimizer runs side by side, in lockstep: each run works on its own thread against
//! its own share of the budget, and asks for one cost at a time; every round takes the next point
//! of each run still going, in run order, and evaluates them as one batch
//! ([`Problem::evaluate_batch`], on the run's `--threads`). A run's points depend only on its own
//! costs and its own random numbers, and a round's order only on the runs, so the result is the
//! same with any number of threads.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::thread::JoinHandle;

use hexopt_core::Rng;
use hexopt_core::optimize::{Observer, Problem, minimize};
use hexopt_core::traits::{Optimizer, StepReport, Termination};

/// What a run sends: its next point, or that it has ended.
enum Message {
    Point(Vec<f64>),
    Done(Termination),
}

/// One run on its thread.
struct Run {
    messages: Receiver<Message>,
    costs: Sender<f64>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
    /// How it ended, once it has.
    ended: Option<Termination>,
}

/// A run's thread sees no steps.
struct Quiet;
impl Observer for Quiet {}

/// Runs in lockstep (see the module's documentation).
pub struct Lockstep {
    runs: Vec<Run>,
}

impl Lockstep {
    /// Starts `optimizers[i]` from `starts[i]` with `rngs[i]` and `share` evaluations each.
    pub fn start(
        optimizers: Vec<Box<dyn Optimizer>>,
        starts: Vec<Vec<f64>>,
        rngs: Vec<Rng>,
        dimension: usize,
        share: usize,
    ) -> Lockstep {
        let runs = optimizers
            .into_iter()
            .zip(starts)
            .zip(rngs)
            .map(|((mut optimizer, x0), mut rng)| {
                let (to_main, messages) = channel();
                let (costs, from_main) = channel::<f64>();
                let stop = Arc::new(AtomicBool::new(false));
                let halt = Arc::clone(&stop);
                let thread = std::thread::spawn(move || {
                    let ask = to_main.clone();
                    // A main loop that has gone away answers nothing: the run sees infinite
                    // costs and its stop flag, and ends.
                    let mut objective = |x: &[f64]| {
                        if ask.send(Message::Point(x.to_vec())).is_err() {
                            return f64::INFINITY;
                        }
                        from_main.recv().unwrap_or(f64::INFINITY)
                    };
                    let mut problem = Problem::new(&mut objective, dimension, share).with_stop(&halt);
                    let outcome = minimize(optimizer.as_mut(), &mut problem, &x0, &mut rng, &mut Quiet);
                    let _ = to_main.send(Message::Done(outcome.termination));
                });
                Run { messages, costs, stop, thread: Some(thread), ended: None }
            })
            .collect();
        Lockstep { runs }
    }

    /// One round: the next point of every run still going, evaluated together. `None` once every
    /// run has ended.
    pub fn round(&mut self, problem: &mut Problem<'_>) -> Option<StepReport> {
        let mut asking = Vec::new();
        let mut points = Vec::new();
        for (i, run) in self.runs.iter_mut().enumerate() {
            if run.ended.is_some() {
                continue;
            }
            match run.messages.recv() {
                Ok(Message::Point(x)) => {
                    asking.push(i);
                    points.push(x);
                }
                Ok(Message::Done(termination)) => run.ended = Some(termination),
                Err(_) => run.ended = Some(Termination::finished("run_lost")),
            }
            if run.ended.is_some() {
                if let Some(thread) = run.thread.take() {
                    let _ = thread.join();
                }
            }
        }
        if asking.is_empty() {
            return None;
        }
        // The main problem's budget or stop ends the runs: what it does not evaluate is infinite.
        let costs = problem.evaluate_batch(&points);
        let stopped = problem.interrupted() || problem.budget_spent();
        for (&i, &cost) in asking.iter().zip(&costs) {
            if stopped {
                self.runs[i].stop.store(true, Ordering::Relaxed);
            }
            let _ = self.runs[i].costs.send(cost);
        }
        let current = costs.iter().copied().fold(f64::INFINITY, f64::min);
        Some(StepReport { current, best: problem.best().1, accepted: asking.len(), run: 0 })
    }

    /// How the last run to end ended.
    pub fn last_termination(&self) -> Option<Termination> {
        self.runs.iter().rev().find_map(|r| r.ended.clone())
    }
}

impl Drop for Lockstep {
    fn drop(&mut self) {
        // Runs still going (an interrupted optimization) are told to stop; their threads end on
        // their own once they see the closed channels.
        for run in &self.runs {
            run.stop.store(true, Ordering::Relaxed);
        }
    }
}
