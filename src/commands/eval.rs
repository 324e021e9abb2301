//! `hexopt eval`: costs of search vectors read from stdin, one per line, so any outside
//! optimizer can drive hexopt.

use std::io::{BufRead, Write};

use hexopt_core::{HexoptError, Scenario};

/// Options of `hexopt eval`.
#[derive(Debug, Clone, Copy, Default)]
pub struct EvalOptions {
    /// Write each evaluation as a JSON object (cost, time, reached, terms) instead of the cost.
    pub json: bool,
}

/// Reads vectors from `input` and writes one answer per line to `output`, flushed after each.
/// Blank lines (and lines of only spaces) are skipped; a reader that stops listening (`head`)
/// ends the loop quietly.
pub fn eval(
    scenario: &Scenario,
    options: EvalOptions,
    input: impl BufRead,
    mut output: impl Write,
) -> Result<usize, HexoptError> {
    let mut evaluator = scenario.evaluator()?;
    let dimension = evaluator.search().dimension();
    let stdout_error = |e: std::io::Error| HexoptError::io("(standard output)", e);
    let closed = |e: &std::io::Error| e.kind() == std::io::ErrorKind::BrokenPipe;
    let mut count = 0;
    for (n, line) in input.lines().enumerate() {
        let line = line.map_err(|e| HexoptError::io("(standard input)", e))?;
        if line.trim().is_empty() {
            continue;
        }
        let vector = super::parse_vector(&line, dimension)
            .map_err(|m| HexoptError::Input(format!("standard input, line {}: {m}", n + 1)))?;
        let answer = if options.json {
            let evaluation = evaluator.evaluate(&vector);
            serde_json::to_string(&evaluation)
                .map_err(|e| HexoptError::Output { what: "an evaluation".into(), message: e.to_string() })?
        } else {
            evaluator.cost(&vector).to_string()
        };
        match writeln!(output, "{answer}").and_then(|()| output.flush()) {
            Err(e) if closed(&e) => break,
            result => result.map_err(stdout_error)?,
        }
        count += 1;
    }
    Ok(count)
}
