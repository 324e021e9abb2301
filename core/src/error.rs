//! Error types: one per failure domain, each saying what was wrong and where.

use std::path::PathBuf;

/// A configuration value that a plugin's `build` step rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{key}`: {message}")]
pub struct BuildError {
    /// Key path inside the plugin's table (for example `tau_swing_in`), or inside the scenario.
    pub key: String,
    /// What was wrong and what is allowed.
    pub message: String,
}

impl BuildError {
    /// A rejected value at `key`, with a message that says what is allowed.
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self { key: key.into(), message: message.into() }
    }

    /// The same error with `prefix.` put in front of its key path.
    pub fn within(mut self, prefix: &str) -> Self {
        self.key = if self.key.is_empty() { prefix.to_string() } else { format!("{prefix}.{}", self.key) };
        self
    }

    /// Checks that `value` is finite and strictly positive.
    pub fn check_positive(key: &str, value: f64) -> Result<(), BuildError> {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(BuildError::new(key, format!("must be a finite number > 0, got {value}")))
        }
    }

    /// Checks that `value` is finite and not negative.
    pub fn check_non_negative(key: &str, value: f64) -> Result<(), BuildError> {
        if value.is_finite() && value >= 0.0 {
            Ok(())
        } else {
            Err(BuildError::new(key, format!("must be a finite number >= 0, got {value}")))
        }
    }

    /// Checks that `value` lies in the closed interval `[lo, hi]`.
    pub fn check_range(key: &str, value: f64, lo: f64, hi: f64) -> Result<(), BuildError> {
        if value.is_finite() && (lo..=hi).contains(&value) {
            Ok(())
        } else {
            Err(BuildError::new(key, format!("must lie in [{lo}, {hi}], got {value}")))
        }
    }

    /// Checks that a count lies in `[min, max]`.
    pub fn check_count_range(key: &str, value: usize, min: usize, max: usize) -> Result<(), BuildError> {
        if (min..=max).contains(&value) {
            Ok(())
        } else {
            Err(BuildError::new(key, format!("must be an integer in [{min}, {max}], got {value}")))
        }
    }

    /// Checks that a count is at least `min`.
    pub fn check_count(key: &str, value: usize, min: usize) -> Result<(), BuildError> {
        if value >= min {
            Ok(())
        } else {
            Err(BuildError::new(key, format!("must be an integer >= {min}, got {value}")))
        }
    }
}

/// Why one rollout stopped early. The evaluation that hit it gets a penalty cost and the reason
/// is counted in the result; the optimization goes on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimulationError {
    /// A state or rate became NaN or infinite.
    #[error("non-finite {quantity} of joint `{joint}` at t = {t:.4} s")]
    NonFinite {
        /// Which quantity (position, velocity, command).
        quantity: &'static str,
        /// The joint's name.
        joint: String,
        /// Simulated time at which it happened, in s.
        t: f64,
    },
    /// The actuator model reported that it could not go on (for example, a solver that diverged).
    #[error("the actuator model diverged at t = {t:.4} s: {reason}")]
    Diverged {
        /// Simulated time, in s.
        t: f64,
        /// What the model saw.
        reason: String,
    },
    /// An actuator's force left the limits its model states
    /// ([`ActuatorModel::force_limits`](crate::traits::ActuatorModel::force_limits)).
    #[error(
        "the {joint} actuator's force {force:.4e} at t = {t:.4} s is beyond what it can exert ({least:.4e} to \
         {greatest:.4e}): the model has left its physical envelope"
    )]
    ForceBeyondLimits {
        /// The joint's name.
        joint: String,
        /// The force the model reported, in its unit (N or N·m).
        force: f64,
        /// The least force it can exert.
        least: f64,
        /// The greatest force it can exert.
        greatest: f64,
        /// Simulated time, in s.
        t: f64,
    },
    /// A search vector could not be turned into a command program.
    #[error("the search space rejected the vector: {reason}")]
    Decode {
        /// Why.
        reason: String,
    },
}

/// Every error a hexopt command can report to its user.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum HexoptError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// A scenario file that does not parse, or whose values a plugin rejected.
    #[error("{file}: at `{key}`: {message}")]
    Scenario {
        /// The scenario file.
        file: PathBuf,
        /// The key path inside the file (`machine.actuator.tau_swing_in`), or `(file)`.
        key: String,
        /// What was wrong and what is allowed.
        message: String,
    },
    /// Bad input on the command line or on standard input.
    #[error("{0}")]
    Input(String),
    /// A result could not be serialized.
    #[error("cannot write {what}: {message}")]
    Output {
        /// What was being written.
        what: String,
        /// The serializer's message.
        message: String,
    },
}

impl HexoptError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        HexoptError::Io { path: path.into(), source }
    }
}
