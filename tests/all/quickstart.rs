//! The shipped quickstart answers (regressions: after the level-start and joint-contact
//! changes met, the joint history missed the Verlet rebuild of a scaled level start and
//! the run panicked with an index out of bounds; then an opening joint pair's negative
//! Coulomb cap panicked in `clamp`; then, with the paper's ξ = 0 fissure band, a band
//! particle drained out where its fissure daylights and kept every level of run 1 from
//! converging, and three levels of other runs diverged).

use crate::common::{assert_levels_converge_or_run_away, sweep};
use iksph::output::table::ColumnData;

/// Runs 0 and 1 of the quickstart (short fissures, replicates 0 and 1): both end `ok`
/// with an SF near the unfissured slope's (the fissures are short), no level diverges,
/// and every level either converges or runs away (no verdict from a relaxation that
/// ran out of steps).
#[test]
fn quickstart_runs_end_ok_with_levels_that_converge_or_run_away() {
    let dir = tempfile::tempdir().unwrap();
    let (runs, levels) = sweep(
        "studies/quickstart.yaml",
        dir.path(),
        &["design.replicates=2", "design.grid={fissures.length.normal.mean: [4.0]}"],
    );
    let Some(ColumnData::Str(status)) = runs.column("status") else { panic!("status column") };
    let Some(ColumnData::OptF64(sf)) = runs.column("sf") else { panic!("sf column") };
    assert_eq!(status, &["ok", "ok"], "{sf:?}");
    for s in sf {
        let s = s.expect("an ok run has an SF");
        assert!((3.5..=5.0).contains(&s), "SF {s}: the unfissured slope's is 4.5 (bracket 4.5–4.75)");
    }
    assert_levels_converge_or_run_away(&levels);
}
