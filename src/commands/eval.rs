//! `hexopt eval`: costs of search vectors read from stdin, one per line, so any outside
//! optimizer can drive hexopt.

use std::io::{BufRead, Write};
use std::sync::mpsc;

use hexopt_core::evaluate::Evaluator;
use hexopt_core::run::Workers;
use hexopt_core::{HexoptError, Scenario};

/// Options of `hexopt eval`.
#[derive(Debug, Clone, Copy, Default)]
pub struct EvalOptions {
    /// Write each evaluation as a JSON object (cost, time, reached, terms) instead of the cost.
    pub json: bool,
    /// Threads that evaluate the lines waiting at once (a population a driver sends together).
    pub threads: usize,
}

/// The most lines one batch takes, per thread.
const BATCH_PER_THREAD: usize = 64;

/// Reads vectors from `input` and writes one answer per line to `output`, in order, flushed
/// after each batch. A batch is the line the loop waited for and every line already waiting
/// behind it, so a driver that sends one line and waits for its answer is answered at once, and
/// one that sends a whole population has it evaluated on `options.threads` threads, one evaluator
/// each, as a run's batch is ([`Workers`]; the answers
/// are the same with any number). Blank lines (and lines of only spaces) are skipped; a reader
/// that stops listening (`head`) ends the loop quietly.
pub fn eval(
    scenario: &Scenario,
    options: EvalOptions,
    input: impl BufRead + Send + 'static,
    mut output: impl Write,
) -> Result<usize, HexoptError> {
    let threads = options.threads.max(1);
    let mut evaluator = scenario.evaluator()?;
    let dimension = evaluator.search().dimension();
    let workers = Workers::for_scenario(scenario, threads)?;
    let stdout_error = |e: std::io::Error| HexoptError::io("(standard output)", e);
    let closed = |e: &std::io::Error| e.kind() == std::io::ErrorKind::BrokenPipe;
    let mut count = 0;
    // The reader runs ahead on its own thread, so the lines a driver has sent are waiting when a
    // batch starts. It is not joined: it may be blocked on a driver that stops answering, and it
    // ends with the process.
    let (sender, lines) = mpsc::channel::<(usize, std::io::Result<String>)>();
    std::thread::spawn(move || {
        for (n, line) in input.lines().enumerate() {
            if sender.send((n + 1, line)).is_err() {
                break;
            }
        }
    });
    while let Ok(first) = lines.recv() {
        let mut batch = vec![first];
        while batch.len() < BATCH_PER_THREAD * threads {
            match lines.try_recv() {
                Ok(next) => batch.push(next),
                Err(_) => break,
            }
        }
        let mut vectors = Vec::with_capacity(batch.len());
        let mut trouble = None;
        for (n, line) in batch {
            let line = match line {
                Ok(line) => line,
                Err(e) => {
                    trouble = Some(HexoptError::io("(standard input)", e));
                    break;
                }
            };
            if line.trim().is_empty() {
                continue;
            }
            match super::parse_vector(&line, dimension) {
                Ok(vector) => vectors.push(vector),
                Err(m) => {
                    trouble = Some(HexoptError::Input(format!("standard input, line {n}: {m}")));
                    break;
                }
            }
        }
        // The lines before a bad one are answered first.
        let answers: Vec<Result<String, HexoptError>> = match &workers {
            Some(workers) => {
                workers.map(&vectors.iter().map(Vec::as_slice).collect::<Vec<_>>(), |e, v| answer(e, v, options.json))
            }
            None => vectors.iter().map(|v| answer(&mut evaluator, v, options.json)).collect(),
        };
        for answer in answers {
            let answer = answer?;
            match writeln!(output, "{answer}") {
                Err(e) if closed(&e) => return Ok(count),
                result => result.map_err(stdout_error)?,
            }
            count += 1;
        }
        match output.flush() {
            Err(e) if closed(&e) => return Ok(count),
            result => result.map_err(stdout_error)?,
        }
        if let Some(e) = trouble {
            return Err(e);
        }
    }
    Ok(count)
}

/// The answer to one vector: its cost, or its whole evaluation as JSON.
fn answer(evaluator: &mut Evaluator, vector: &[f64], json: bool) -> Result<String, HexoptError> {
    if json {
        serde_json::to_string(&evaluator.evaluate(vector))
            .map_err(|e| HexoptError::Output { what: "an evaluation".into(), message: e.to_string() })
    } else {
        Ok(evaluator.cost(vector).to_string())
    }
}
