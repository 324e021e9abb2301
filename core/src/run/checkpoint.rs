//! The checkpoint of a run: a log of every evaluation, appended as the run goes. Every part of
//! a run is deterministic for its scenario and seed, so the log is all a resumed run needs: it
//! runs the same optimizer from the same seed again, answering each evaluation from the log (after
//! checking that it asks for the same point) until the log ends, and is then exactly where the
//! interrupted run was, without any optimizer having to serialize its state.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::error::HexoptError;

/// Entries are flushed to the file this often.
const FLUSH_EVERY: usize = 256;

/// One logged evaluation.
#[derive(Debug, Clone, PartialEq)]
struct Entry {
    /// A hash of the point evaluated.
    point: u64,
    /// The cost, bit for bit.
    cost: f64,
    /// Why the simulation failed, when it did.
    failure: Option<String>,
}

/// What the log says of the next evaluation.
pub enum Logged {
    /// The log has it: its cost and failure.
    Known(f64, Option<String>),
    /// The log ended: evaluate it, and record it.
    New,
    /// The log has another point here: it belongs to another run.
    Mismatch,
}

/// The log of a run's evaluations: read back when resuming, appended to as the run goes.
pub struct EvaluationLog {
    path: PathBuf,
    replay: Vec<Entry>,
    next: usize,
    out: BufWriter<File>,
    unflushed: usize,
}

/// A hash of a point's coordinates, bit for bit (FNV-1a).
fn hash(point: &[f64]) -> u64 {
    point
        .iter()
        .flat_map(|x| x.to_bits().to_le_bytes())
        .fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3))
}

impl EvaluationLog {
    /// A new, empty log at `path` (an earlier one there is replaced).
    pub fn create(path: &Path) -> Result<EvaluationLog, HexoptError> {
        let file = File::create(path).map_err(|e| HexoptError::io(path, e))?;
        Ok(EvaluationLog {
            path: path.to_path_buf(),
            replay: Vec::new(),
            next: 0,
            out: BufWriter::new(file),
            unflushed: 0,
        })
    }

    /// The log at `path`, to be replayed and then appended to. A last line cut short by an
    /// interrupt is dropped (and its evaluation done again).
    pub fn resume(path: &Path) -> Result<EvaluationLog, HexoptError> {
        let file = File::open(path).map_err(|e| HexoptError::io(path, e))?;
        let mut replay = Vec::new();
        let mut complete_bytes = 0u64;
        for line in BufReader::new(file).split(b'\n') {
            let line = line.map_err(|e| HexoptError::io(path, e))?;
            let Some(entry) = parse(&String::from_utf8_lossy(&line)) else { break };
            complete_bytes += line.len() as u64 + 1;
            replay.push(entry);
        }
        let file = OpenOptions::new().write(true).open(path).map_err(|e| HexoptError::io(path, e))?;
        file.set_len(complete_bytes).map_err(|e| HexoptError::io(path, e))?;
        let mut out = BufWriter::new(file);
        std::io::Seek::seek(&mut out, std::io::SeekFrom::End(0)).map_err(|e| HexoptError::io(path, e))?;
        Ok(EvaluationLog { path: path.to_path_buf(), replay, next: 0, out, unflushed: 0 })
    }

    /// Evaluations the log held when it was opened.
    pub fn replayable(&self) -> usize {
        self.replay.len()
    }

    /// What the log says of evaluating `point` next.
    pub fn next(&mut self, point: &[f64]) -> Logged {
        let Some(entry) = self.replay.get(self.next) else { return Logged::New };
        if entry.point != hash(point) {
            return Logged::Mismatch;
        }
        self.next += 1;
        Logged::Known(entry.cost, entry.failure.clone())
    }

    /// Records a new evaluation.
    pub fn record(&mut self, point: &[f64], cost: f64, failure: Option<&str>) -> Result<(), HexoptError> {
        let failure = failure.map(|f| format!(" {}", f.replace('\n', " "))).unwrap_or_default();
        writeln!(self.out, "{:016x} {:016x}{failure}", hash(point), cost.to_bits())
            .map_err(|e| HexoptError::io(&self.path, e))?;
        self.unflushed += 1;
        if self.unflushed >= FLUSH_EVERY {
            self.flush()?;
        }
        Ok(())
    }

    /// Writes what is buffered to the file.
    pub fn flush(&mut self) -> Result<(), HexoptError> {
        self.unflushed = 0;
        self.out.flush().map_err(|e| HexoptError::io(&self.path, e))
    }
}

/// One line: the point's hash and the cost's bits in hexadecimal, then the failure, if any.
fn parse(line: &str) -> Option<Entry> {
    let mut parts = line.splitn(3, ' ');
    let point = u64::from_str_radix(parts.next()?, 16).ok()?;
    let cost = f64::from_bits(u64::from_str_radix(parts.next()?, 16).ok()?);
    Some(Entry { point, cost, failure: parts.next().map(str::to_string) })
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "the tests compare results bit for bit")]
mod tests {
    use super::*;

    #[test]
    fn a_log_replays_what_it_recorded_and_then_asks_for_new_evaluations() {
        let path = std::env::temp_dir().join(format!("hexopt-log-{}", std::process::id()));
        let mut log = EvaluationLog::create(&path).unwrap();
        log.record(&[0.1, 0.2], 3.5, None).unwrap();
        log.record(&[0.3, 0.4], 1000.0, Some("diverged at t = 1 s")).unwrap();
        log.flush().unwrap();
        // An interrupt in the middle of a line.
        std::fs::OpenOptions::new().append(true).open(&path).unwrap().write_all(b"00ab").unwrap();
        let mut log = EvaluationLog::resume(&path).unwrap();
        assert_eq!(log.replayable(), 2);
        assert!(matches!(log.next(&[0.1, 0.2]), Logged::Known(c, None) if c == 3.5));
        assert!(matches!(log.next(&[0.9, 0.4]), Logged::Mismatch));
        assert!(matches!(log.next(&[0.3, 0.4]), Logged::Known(c, Some(f)) if c == 1000.0 && f.contains("diverged")));
        assert!(matches!(log.next(&[0.5, 0.5]), Logged::New));
        log.record(&[0.5, 0.5], 2.0, None).unwrap();
        log.flush().unwrap();
        assert_eq!(EvaluationLog::resume(&path).unwrap().replayable(), 3);
        std::fs::remove_file(&path).unwrap();
    }
}
