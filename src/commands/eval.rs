//! `hexopt eval`: costs of search vectors read from stdin, one per line, so any outside
//! optimizer can drive hexopt.

use std::io::{BufRead, Write};
use std::sync::mpsc;

use hexopt_core::evaluate::Evaluator;
use hexopt_core::{HexoptError, Scenario};
use rayon::prelude::*;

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
/// one that sends a whole population has it evaluated on `options.threads` threads (the answers
/// are the same with any number). Blank lines (and lines of only spaces) are skipped; a reader
/// that stops listening (`head`) ends the loop quietly.
pub fn eval(
    scenario: &Scenario,
    options: EvalOptions,
    input: impl BufRead + Send + 'static,
    mut output: impl Write,
) -> Result<usize, HexoptError> {
    let threads = options.threads.max(1);
    let mut evaluators = (0..threads).map(|_| scenario.evaluator()).collect::<Result<Vec<Evaluator>, _>>()?;
    let dimension = evaluators[0].search().dimension();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| HexoptError::Input(format!("--threads {threads}: {e}")))?;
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
        for answer in answer(&pool, &mut evaluators, &vectors, options.json)? {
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

/// The answers to `vectors`, in order: each evaluator takes a contiguous share.
fn answer(
    pool: &rayon::ThreadPool,
    evaluators: &mut [Evaluator],
    vectors: &[Vec<f64>],
    json: bool,
) -> Result<Vec<String>, HexoptError> {
    let share = vectors.len().div_ceil(evaluators.len()).max(1);
    let one = |evaluator: &mut Evaluator, vector: &Vec<f64>| -> Result<String, HexoptError> {
        if json {
            serde_json::to_string(&evaluator.evaluate(vector))
                .map_err(|e| HexoptError::Output { what: "an evaluation".into(), message: e.to_string() })
        } else {
            Ok(evaluator.cost(vector).to_string())
        }
    };
    let parts: Vec<Result<Vec<String>, HexoptError>> = pool.install(|| {
        evaluators
            .par_iter_mut()
            .zip(vectors.par_chunks(share))
            .map(|(evaluator, chunk)| chunk.iter().map(|v| one(evaluator, v)).collect())
            .collect()
    });
    let mut answers = Vec::with_capacity(vectors.len());
    for part in parts {
        answers.extend(part?);
    }
    Ok(answers)
}
