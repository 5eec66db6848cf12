//! Every shipped study loads, validates and expands: a key renamed or made required in
//! the schema must not leave a study in `studies/` (or the SLURM test's, `tests/slurm/`,
//! which CI runs) that `iksph run` refuses.

use std::path::{Path, PathBuf};

fn yaml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            yaml_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "yaml") {
            out.push(path);
        }
    }
}

#[test]
fn every_shipped_study_loads_and_expands() {
    let mut files = Vec::new();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    yaml_files(&root.join("studies"), &mut files);
    assert!(files.len() >= 15, "found only {files:?}");
    yaml_files(&root.join("tests/slurm"), &mut files);
    for f in &files {
        let loaded = iksph::study::load_study(f, &[]).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let runs = iksph::study::expand(&loaded).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert!(!runs.is_empty(), "{}: no runs", f.display());
    }
}

/// Which shipped studies lie where gravity increase judges the far field: their level
/// ground yields under its own K0 loading below `max_factor` (`iksph run`'s note,
/// `physics::plasticity::level_ground_yield_factor`). The quickstart, the first study a
/// user runs, must not (at ν = 0.25 it yielded from F = 1.978 and reported SFs above
/// that); the validation studies listed here are set up as their references are
/// (ν = 0.3, with the accuracy sweeps over them) and their README figures say what that
/// costs (README, "Known gaps"). A study that joins or leaves this list changes this test.
#[test]
fn only_the_listed_validation_studies_judge_a_yielding_far_field() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    yaml_files(&root.join("studies"), &mut files);
    files.sort();
    let mut yielding = Vec::new();
    for f in &files {
        let loaded = iksph::study::load_study(f, &[]).unwrap();
        let runs = iksph::study::expand(&loaded).unwrap();
        if !iksph::cli::run_notes::level_ground_notes(&runs).is_empty() {
            yielding.push(f.strip_prefix(root).unwrap().display().to_string());
        }
    }
    let expected = [
        "studies/accuracy/slope_60_spacing.yaml",
        "studies/accuracy/vertical_cut_analysis_tolerance.yaml",
        "studies/accuracy/vertical_cut_cfl.yaml",
        "studies/accuracy/vertical_cut_equilibrium.yaml",
        "studies/accuracy/vertical_cut_spacing.yaml",
        "studies/accuracy/vertical_cut_undrained_spacing.yaml",
        "studies/validation/slope_60.yaml",
        "studies/validation/slope_cphi.yaml",
        "studies/validation/vertical_cut.yaml",
    ];
    assert_eq!(yielding, expected, "studies whose level ground yields below max_factor");
}
