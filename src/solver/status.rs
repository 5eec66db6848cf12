//! How a run ended: the one list of statuses that the run table, `summary.json`, the
//! progress display and the sweep summaries use (serialized as the snake_case names).

use serde::{Deserialize, Serialize};
use std::fmt;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// Finished; a stability analysis found its factor of safety.
    Ok,
    /// Stable up to the analysis's `max_factor`.
    NoFailure,
    /// Not stable at the analysis's starting factor.
    UnstableAtStart,
    /// The solver diverged.
    Diverged,
    /// The relaxation did not reach equilibrium within `run.max_steps`.
    NotConverged,
    /// The run could not be set up or run (bad input, I/O).
    Error,
    /// iksph panicked (a bug).
    Panic,
}

impl RunStatus {
    pub const ALL: [RunStatus; 7] = [
        RunStatus::Ok,
        RunStatus::NoFailure,
        RunStatus::UnstableAtStart,
        RunStatus::Diverged,
        RunStatus::NotConverged,
        RunStatus::Error,
        RunStatus::Panic,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            RunStatus::Ok => "ok",
            RunStatus::NoFailure => "no_failure",
            RunStatus::UnstableAtStart => "unstable_at_start",
            RunStatus::Diverged => "diverged",
            RunStatus::NotConverged => "not_converged",
            RunStatus::Error => "error",
            RunStatus::Panic => "panic",
        }
    }

    /// The status named `s` (as stored in a run table).
    pub fn parse(s: &str) -> Option<RunStatus> {
        RunStatus::ALL.into_iter().find(|r| r.as_str() == s)
    }

    /// Whether the run gave no stability answer: counted as failed in progress and
    /// summaries, and it stops a `--fail-fast` sweep.
    pub fn is_failure(self) -> bool {
        matches!(self, RunStatus::Error | RunStatus::Panic | RunStatus::Diverged | RunStatus::NotConverged)
    }
}

/// A status equals its stored name (`status == "ok"`).
impl PartialEq<&str> for RunStatus {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

impl fmt::Display for RunStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The names round-trip, match serde's, and only the four failures count as failed.
    #[test]
    fn names_round_trip() {
        for s in RunStatus::ALL {
            assert_eq!(RunStatus::parse(s.as_str()), Some(s));
            assert_eq!(serde_json::to_string(&s).unwrap(), format!("\"{s}\""));
        }
        assert_eq!(RunStatus::parse("fine"), None);
        let failed: Vec<_> = RunStatus::ALL.into_iter().filter(|s| s.is_failure()).map(RunStatus::as_str).collect();
        assert_eq!(failed, ["diverged", "not_converged", "error", "panic"]);
    }
}
