//! Helpers shared by the integration tests.
#![allow(dead_code)] // each test module uses a different part

use iksph::run::{RunResult, execute};
use iksph::study::{expand, load_study};
use std::path::Path;

/// Loads a shipped study with overrides, checks it is one run, and runs it.
pub fn run_study(path: &str, overrides: &[&str]) -> RunResult {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let sets: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let loaded = load_study(&root.join(path), &sets).unwrap_or_else(|e| panic!("{e}"));
    let specs = expand(&loaded).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(specs.len(), 1);
    execute(&specs[0].study, specs[0].seed).expect("run")
}

pub fn figure(r: &RunResult, name: &str) -> f64 {
    r.figures.get(name).and_then(|v| v.as_f64()).unwrap_or_else(|| panic!("figure {name} missing: {:?}", r.figures))
}

/// Runs `f` on a rayon pool of `threads` workers.
pub fn with_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(f)
}
