//! The paper's condition studies answer (issue 11 §4). Regression: as shipped until
//! 2026-12-17 (`damaged: contact`, the local criterion, smooth 30° joints) the long
//! fissures' case A4 ended `unstable_at_start` at every spacing tried: the brittle rock
//! cracked under its own weight (~210 tensile cracks at F = 1) and, with broken rock
//! kept, a 39 m fissure dipping 42° cut out a block below the crest that slid.

use crate::common::{assert_levels_converge_or_run_away, sweep};
use iksph::output::table::ColumnData;

/// Condition A's smoke variant (its header: spacing 10 m) on the long fissures alone
/// (A4, fl = 40 m, replicate 0): `ok`, with an SF at or below the unfissured slope's
/// (2.78 at this spacing, bracket 2.78–2.81) and above the first level (the slope stands
/// under its own weight), and every level converges or runs away.
#[test]
fn condition_a_long_fissures_end_ok_below_the_unfissured_slope() {
    let dir = tempfile::tempdir().unwrap();
    let (runs, levels) = sweep(
        "studies/paper/condition_a.yaml",
        dir.path(),
        &["scene.spacing=10.0", "design.replicates=1", "design.grid={fissures.length.normal.mean: [40.0]}"],
    );
    let Some(ColumnData::Str(status)) = runs.column("status") else { panic!("status column") };
    let Some(ColumnData::OptF64(sf)) = runs.column("sf") else { panic!("sf column") };
    assert_eq!(status, &["ok"], "{sf:?}");
    let sf = sf[0].expect("an ok run has an SF");
    assert!((1.5..=2.8125).contains(&sf), "SF {sf}: the unfissured slope's is 2.78 at 10 m");
    assert_levels_converge_or_run_away(&levels);
    // A face failure: its cracks lie below the face, not half the slope's height in.
    let depth = |k: &str| match runs.column(k) {
        Some(ColumnData::OptF64(v)) => v[0].expect("an ok run with cracks has a crack depth"),
        _ => panic!("{k} column"),
    };
    let (median, p90) = (depth("crack_depth_median"), depth("crack_depth_p90"));
    assert!(0.0 < median && median <= p90 && p90 < 0.5 * 486.0, "crack depth median {median} m, p90 {p90} m");
}
