//! The shipped quickstart answers (regressions: after the level-start and joint-contact
//! changes met, the joint history missed the Verlet rebuild of a scaled level start and
//! the run panicked with an index out of bounds; then an opening joint pair's negative
//! Coulomb cap panicked in `clamp`; then, with the paper's ξ = 0 fissure band, a band
//! particle drained out where its fissure daylights and kept every level of run 1 from
//! converging, and three levels of other runs diverged).

use iksph::output::parquet_io::read_parquet;
use iksph::output::table::ColumnData;
use std::process::Command;

/// Runs 0 and 1 of the quickstart (short fissures, replicates 0 and 1): both end `ok`
/// with an SF near the unfissured slope's (the fissures are short), no level diverges,
/// and every level either converges or runs away (no verdict from a relaxation that
/// ran out of steps).
#[test]
fn quickstart_runs_end_ok_with_levels_that_converge_or_run_away() {
    let dir = tempfile::tempdir().unwrap();
    let study = concat!(env!("CARGO_MANIFEST_DIR"), "/studies/quickstart.yaml");
    let out = Command::new(env!("CARGO_BIN_EXE_iksph"))
        .args(["run", study, "--quiet", "--threads", "2", "--out"])
        .arg(dir.path())
        .args(["--set", "design.replicates=2", "--set", "design.grid={fissures.length.normal.mean: [4.0]}"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let runs = read_parquet(&dir.path().join("runs.parquet")).unwrap().0;
    let Some(ColumnData::Str(status)) = runs.column("status") else { panic!("status column") };
    let Some(ColumnData::OptF64(sf)) = runs.column("sf") else { panic!("sf column") };
    assert_eq!(status, &["ok", "ok"], "{sf:?}");
    for s in sf {
        let s = s.expect("an ok run has an SF");
        assert!((3.5..=5.0).contains(&s), "SF {s}: the unfissured slope's is 4.25 (bracket 4.25–4.5)");
    }
    let levels = read_parquet(&dir.path().join("histories.parquet")).unwrap().0;
    let Some(ColumnData::Str(reasons)) = levels.column("stop_reason") else { panic!("stop_reason column") };
    assert!(
        reasons.iter().all(|r| r == "converged" || r == "runaway"),
        "every level converges or runs away: {reasons:?}"
    );
}
