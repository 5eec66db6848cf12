//! Progress of a sweep: an indicatif bar when stderr is a terminal, plain log lines
//! (at most one every [`LOG_EVERY`], plus one per failed run) when it is not, e.g. in
//! a SLURM log, and nothing with `--quiet`.

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::row::{RunRecord, failure_status};
use crate::solver::RunStatus;
use crate::stability::SearchProgress;

/// The shortest interval between two periodic log lines.
pub const LOG_EVERY: Duration = Duration::from_secs(10);

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProgressMode {
    Bar,
    Log,
    Quiet,
}

impl ProgressMode {
    /// A bar on a terminal, log lines otherwise, nothing when `quiet`.
    pub fn auto(quiet: bool) -> ProgressMode {
        if quiet {
            ProgressMode::Quiet
        } else if std::io::stderr().is_terminal() {
            ProgressMode::Bar
        } else {
            ProgressMode::Log
        }
    }
}

/// Counts of this invocation's runs, and how they are shown.
pub struct Progress {
    mode: ProgressMode,
    bar: Option<ProgressBar>,
    pending: u64,
    pub done: u64,
    pub failed: u64,
    sf_sum: f64,
    sf_n: u64,
    started: Instant,
    last_log: Instant,
    /// The latest progress of each run in progress (by run index).
    running: BTreeMap<u64, SearchProgress>,
}

impl Progress {
    /// Shows `header` and starts counting `pending` runs.
    pub fn start(mode: ProgressMode, header: &str, pending: u64) -> Progress {
        let bar = (mode == ProgressMode::Bar).then(|| {
            let style = ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:30.cyan/blue} {pos}/{len} runs · ETA {eta} · {msg}",
            )
            .expect("a valid template")
            .progress_chars("=> ");
            let bar = ProgressBar::with_draw_target(Some(pending), ProgressDrawTarget::stderr()).with_style(style);
            bar.println(header);
            bar.enable_steady_tick(Duration::from_millis(200));
            bar
        });
        let now = Instant::now();
        let p = Progress {
            mode,
            bar,
            pending,
            done: 0,
            failed: 0,
            sf_sum: 0.0,
            sf_n: 0,
            started: now,
            last_log: now,
            running: BTreeMap::new(),
        };
        if mode == ProgressMode::Log {
            eprintln!("{header}");
        }
        p
    }

    fn counts(&self) -> String {
        let sf = match self.sf_n {
            0 => "SF mean –".to_string(),
            n => format!("SF mean {:.3} (n = {n})", self.sf_sum / n as f64),
        };
        format!("{} failed · {sf}", self.failed)
    }

    /// The bar's message: the counts, and the run in progress with the lowest index.
    fn message(&self) -> String {
        match self.running.iter().next() {
            Some((run, p)) => format!("{} · run {run}: {}", self.counts(), p.describe()),
            None => self.counts(),
        }
    }

    /// The latest progress of a run in progress (`stability::progress`).
    pub fn running(&mut self, run_index: u64, p: SearchProgress) {
        self.running.insert(run_index, p);
        if let Some(bar) = &self.bar {
            bar.set_message(self.message());
        }
    }

    /// Counts a finished run; a failed one is reported on a line of its own.
    pub fn record(&mut self, rec: &RunRecord) {
        self.done += 1;
        self.running.remove(&rec.run_index);
        if failure_status(&rec.status) {
            self.failed += 1;
            let why = rec.message.as_deref().unwrap_or("");
            self.line(&format!("run {}: {}: {why}", rec.run_index, rec.status));
        }
        if let (Some(sf), Some(RunStatus::Ok)) = (rec.sf, RunStatus::parse(&rec.status)) {
            self.sf_sum += sf;
            self.sf_n += 1;
        }
        if let Some(bar) = &self.bar {
            bar.set_message(self.message());
            bar.inc(1);
        }
        self.tick();
    }

    /// A line above the bar, or on the log.
    pub fn line(&self, text: &str) {
        match (&self.bar, self.mode) {
            (Some(bar), _) => bar.println(text),
            (None, ProgressMode::Log) => eprintln!("{text}"),
            _ => {}
        }
    }

    /// The periodic log line, when it is due.
    pub fn tick(&mut self) {
        if self.mode != ProgressMode::Log || self.last_log.elapsed() < LOG_EVERY {
            return;
        }
        self.last_log = Instant::now();
        eprintln!("{}", self.status_line());
        for (run, p) in &self.running {
            eprintln!("  run {run}: {}", p.describe());
        }
    }

    fn status_line(&self) -> String {
        let elapsed = self.started.elapsed();
        let eta = match self.done {
            0 => "?".to_string(),
            d => duration(elapsed.mul_f64((self.pending - d) as f64 / d as f64)),
        };
        format!("[{}] {}/{} runs done · {} · ETA {eta}", duration(elapsed), self.done, self.pending, self.counts())
    }

    /// Ends the display with a last status line.
    pub fn finish(&mut self) {
        match (&self.bar, self.mode) {
            (Some(bar), _) => bar.finish_and_clear(),
            (None, ProgressMode::Log) => {}
            _ => return,
        }
        eprintln!("{}", self.status_line());
    }
}

/// Progress inside a single run (a study without design): a spinner with the search's
/// state on a terminal, a line at most every [`LOG_EVERY`] (and one per finished
/// level) in a log, nothing when quiet.
pub struct RunWatch {
    mode: ProgressMode,
    bar: Option<ProgressBar>,
    started: Instant,
    log: Throttle,
}

impl RunWatch {
    pub fn start(mode: ProgressMode) -> RunWatch {
        let bar = (mode == ProgressMode::Bar).then(|| {
            let style = ProgressStyle::with_template("{spinner} [{elapsed_precise}] {msg}").expect("a valid template");
            let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr()).with_style(style);
            bar.enable_steady_tick(Duration::from_millis(200));
            bar
        });
        let now = Instant::now();
        RunWatch { mode, bar, started: now, log: Throttle::new(LOG_EVERY) }
    }

    /// Shows the search's latest state.
    pub fn update(&self, p: &SearchProgress) {
        if let Some(bar) = &self.bar {
            bar.set_message(p.describe());
            return;
        }
        if self.mode != ProgressMode::Log {
            return;
        }
        if self.log.due(p.level_done) {
            eprintln!("[{}] {}", duration(self.started.elapsed()), p.describe());
        }
    }

    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// At most one event per interval, from any thread, besides the forced ones.
pub struct Throttle {
    every: Duration,
    last: Mutex<Instant>,
}

impl Throttle {
    pub fn new(every: Duration) -> Throttle {
        Throttle { every, last: Mutex::new(Instant::now()) }
    }

    /// Whether to act now: when `forced`, or `every` after the last time it said yes.
    pub fn due(&self, forced: bool) -> bool {
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        let due = forced || last.elapsed() >= self.every;
        if due {
            *last = Instant::now();
        }
        due
    }
}

/// `42s`, `5m 12s`, `3h 04m`.
pub fn duration(d: Duration) -> String {
    let s = d.as_secs();
    match s {
        0..60 => format!("{:.1}s", d.as_secs_f64()),
        60..3600 => format!("{}m {:02}s", s / 60, s % 60),
        _ => format!("{}h {:02}m", s / 3600, (s % 3600) / 60),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations() {
        assert_eq!(duration(Duration::from_millis(4200)), "4.2s");
        assert_eq!(duration(Duration::from_secs(312)), "5m 12s");
        assert_eq!(duration(Duration::from_secs(3 * 3600 + 240)), "3h 04m");
    }
}
