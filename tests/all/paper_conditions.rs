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
/// under its own weight), and every level converges, runs away or is judged at the
/// study's 1 s creep window (none runs out of steps).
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

/// `analysis.elastic_levels` (issue 10 §3): condition A2 (fl = 20 m, replicate 0) at the
/// smoke spacing skips the levels its stable state reaches by scaling alone, and ends with
/// the SF of the search that relaxes them, in fewer steps. What makes the skip right is
/// checked on the relaxed search: at every factor the skip left out, the relaxed level
/// broke no particle beyond those of the state it started from (a reach off by a factor
/// of 2 would skip levels that do). On the per-particle field the test was set up on
/// (`heterogeneity.correlation_length=0`): with the shipped 30 m field the skipped
/// levels (1.25–2.5) still break nothing when relaxed, but the two searches end at
/// 2.6875 and 2.594, the brittle search above the skip taking another path.
#[test]
fn elastic_levels_are_skipped_without_changing_the_safety_factor() {
    let run = |how: &str| {
        let dir = tempfile::tempdir().unwrap();
        let set = format!("analysis.elastic_levels={how}");
        let overrides = [
            "scene.spacing=10.0",
            "design.replicates=1",
            "design.grid={fissures.length.normal.mean: [20.0]}",
            "heterogeneity.correlation_length=0",
            &set,
        ];
        sweep("studies/paper/condition_a.yaml", dir.path(), &overrides)
    };
    let (skipped_runs, skipped) = run("skipped");
    let (relaxed_runs, relaxed) = run("relaxed");
    let sf = |t: &iksph::output::table::Table| match t.column("sf") {
        Some(ColumnData::OptF64(v)) => v[0],
        _ => panic!("sf column"),
    };
    assert!(sf(&skipped_runs).is_some());
    assert_eq!(sf(&skipped_runs), sf(&relaxed_runs));
    let f64s = |t: &iksph::output::table::Table, k: &str| match t.column(k) {
        Some(ColumnData::F64(v)) => v.clone(),
        Some(ColumnData::I64(v)) => v.iter().map(|&x| x as f64).collect(),
        Some(ColumnData::U64(v)) => v.iter().map(|&x| x as f64).collect(),
        Some(ColumnData::OptI64(v)) => v.iter().map(|x| x.expect("a value") as f64).collect(),
        _ => panic!("{k} column"),
    };
    let Some(ColumnData::Str(reasons)) = skipped.column("stop_reason") else { panic!("stop_reason column") };
    let (factor, steps) = (f64s(&skipped, "factor"), f64s(&skipped, "steps"));
    let elastic: Vec<f64> = (0..reasons.len()).filter(|&k| reasons[k] == "elastic").map(|k| factor[k]).collect();
    assert!(elastic.len() >= 3, "levels skipped: {elastic:?}");
    assert!((0..reasons.len()).all(|k| (reasons[k] == "elastic") == (steps[k] == 0.0)));
    // Cracks of each relaxed level, and of the stable level it started from.
    let (rf, from) = (f64s(&relaxed, "factor"), f64s(&relaxed, "start_factor"));
    let (tensile, shear) = (f64s(&relaxed, "cracks_tensile"), f64s(&relaxed, "cracks_shear"));
    let cracks = |k: usize| tensile[k] + shear[k];
    let at = |f: f64| (0..rf.len()).find(|&k| rf[k] == f);
    for f in &elastic {
        let Some(k) = at(*f) else { continue };
        let before = at(from[k]).filter(|&b| b != k).map_or(0.0, cracks);
        assert_eq!(cracks(k), before, "the relaxed level at F = {f}, skipped by the other search, broke particles");
    }
    assert!(elastic.iter().filter(|f| at(**f).is_some()).count() >= 3);
    assert!(f64s(&skipped_runs, "steps_run")[0] < f64s(&relaxed_runs, "steps_run")[0]);
    assert_levels_converge_or_run_away(&skipped);
}
