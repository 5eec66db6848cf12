//! The paper's condition studies answer (issue 11 §4). Regression: as shipped until
//! 2026-12-17 (`damaged: contact`, the local criterion, smooth 30° joints) the long
//! fissures' case A4 ended `unstable_at_start` at every spacing tried: the brittle rock
//! cracked under its own weight (~210 tensile cracks at F = 1) and, with broken rock
//! kept, a 39 m fissure dipping 42° cut out a block below the crest that slid.

use iksph::output::parquet_io::read_parquet;
use iksph::output::table::ColumnData;
use std::process::Command;

/// Condition A's smoke variant (its header: spacing 10 m) on the long fissures alone
/// (A4, fl = 40 m, replicate 0): `ok`, with an SF at or below the unfissured slope's
/// (2.78 at this spacing, bracket 2.78–2.81) and above the first level (the slope stands
/// under its own weight), and every level converges or runs away.
#[test]
fn condition_a_long_fissures_end_ok_below_the_unfissured_slope() {
    let dir = tempfile::tempdir().unwrap();
    let study = concat!(env!("CARGO_MANIFEST_DIR"), "/studies/paper/condition_a.yaml");
    let out = Command::new(env!("CARGO_BIN_EXE_iksph"))
        .args(["run", study, "--quiet", "--threads", "2", "--out"])
        .arg(dir.path())
        .args(["--set", "scene.spacing=10.0", "--set", "design.replicates=1"])
        .args(["--set", "design.grid={fissures.length.normal.mean: [40.0]}"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let runs = read_parquet(&dir.path().join("runs.parquet")).unwrap().0;
    let Some(ColumnData::Str(status)) = runs.column("status") else { panic!("status column") };
    let Some(ColumnData::OptF64(sf)) = runs.column("sf") else { panic!("sf column") };
    assert_eq!(status, &["ok"], "{sf:?}");
    let sf = sf[0].expect("an ok run has an SF");
    assert!((1.5..=2.8125).contains(&sf), "SF {sf}: the unfissured slope's is 2.78 at 10 m");
    let levels = read_parquet(&dir.path().join("histories.parquet")).unwrap().0;
    let Some(ColumnData::Str(reasons)) = levels.column("stop_reason") else { panic!("stop_reason column") };
    assert!(
        reasons.iter().all(|r| r == "converged" || r == "runaway"),
        "every level converges or runs away: {reasons:?}"
    );
}
