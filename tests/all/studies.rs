//! Every shipped study loads, validates and expands: a key renamed in the schema must
//! not leave a study in `studies/` that `iksph run` refuses.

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
    yaml_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("studies"), &mut files);
    assert!(files.len() >= 15, "found only {files:?}");
    for f in &files {
        let loaded = iksph::study::load_study(f, &[]).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let runs = iksph::study::expand(&loaded).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert!(!runs.is_empty(), "{}: no runs", f.display());
    }
}
