//! Slope stability by gravity increase and strength reduction on the elastic–perfectly
//! plastic Mohr–Coulomb material (validation-references.md, "Slope stability").
//!
//! Coarse (dx = 1 m, 10 particles per height) so that each test runs in seconds in
//! release. At this spacing the figures are a few per cent above the converged ones
//! (README "Verified figures": the vertical cut converges to N ≈ BAND_NOTE), so the
//! bands asserted are the ones reached at dx = 1 m, each narrow enough to catch a wrong
//! factor of 2, a bisection that never ran, or a failure criterion that ignores a
//! slumped crest.

use crate::common::{figure, run_study};
use iksph::run::RunResult;
use iksph::scene;
use iksph::solver::Solver;
use iksph::sph::{Kind, State};
use iksph::stability::{self, FactorKind, Level};
use iksph::study::{expand, load_study};
use std::sync::OnceLock;

const CUT: &str = "studies/validation/vertical_cut.yaml";
const CPHI: &str = "studies/validation/slope_cphi.yaml";
const SLOPE_60: &str = "studies/validation/slope_60.yaml";
const COARSE: &str = "scene.spacing=1.0";

/// The coarse vertical cut, run once and shared by the tests that read it.
fn coarse_cut() -> &'static RunResult {
    static CUT_RUN: OnceLock<RunResult> = OnceLock::new();
    CUT_RUN.get_or_init(|| run_study(CUT, &[COARSE]))
}

/// `iksph run` of the vertical cut with `key=value` is refused (exit 2) naming the key.
fn assert_out_of_range(key: &str, value: &str) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_iksph"))
        .args(["run", CUT, "--quiet", "--out"])
        .arg(std::env::temp_dir().join(format!("iksph-refused-{key}-{}", std::process::id())))
        .args(["--set", &format!("{key}={value}")])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(key) && err.contains("out of range"), "{err}");
}

fn levels(r: &RunResult) -> &[Level] {
    &r.stability.as_ref().expect("a stability analysis").levels
}

/// The search itself: the bracket is bisected down to the tolerance, SF is its lower
/// end (the last stable level), and every level restarts from the last stable state.
fn assert_bisection(r: &RunResult, start: f64, step: f64, tolerance: f64) {
    let s = r.stability.as_ref().unwrap();
    let (low, high) = (s.sf_low.unwrap(), s.sf_high.unwrap());
    assert_eq!(s.sf, Some(low));
    assert!(high > low && high - low <= tolerance + 1e-12, "bracket [{low}, {high}], tolerance {tolerance}");
    let stable = |l: &&Level| l.stable;
    let highest_stable = s.levels.iter().filter(stable).map(|l| l.factor).fold(f64::MIN, f64::max);
    let lowest_failed = s.levels.iter().filter(|l| !l.stable).map(|l| l.factor).fold(f64::MAX, f64::min);
    assert_eq!((low, high), (highest_stable, lowest_failed));
    // The bisection ran: levels off the stepping grid start + k·step.
    let off_grid = s.levels.iter().filter(|l| ((l.factor - start) / step).fract().abs() > 1e-9).count();
    assert!(off_grid >= 2, "only {off_grid} bisection levels: {:?}", s.levels);
    // Every level starts from the last stable state before it.
    let mut last_stable = start;
    for (k, l) in s.levels.iter().enumerate() {
        assert_eq!(l.start_factor, last_stable, "level {k} at F = {} started from F = {}", l.factor, l.start_factor);
        if l.stable {
            last_stable = l.factor;
        }
    }
    // Stable levels converge; they do not run into run.max_steps.
    for l in s.levels.iter().filter(stable) {
        assert_eq!(l.stop_reason.name(), "converged", "{l:?}");
    }
}

#[test]
fn vertical_cut_bisects_to_its_stability_number_at_dx_1m() {
    let r = coarse_cut();
    assert_eq!(r.status(), "ok", "{}", r.outcome.message());
    let n = figure(r, "stability_number");
    assert!((3.6..=4.7).contains(&n), "N = {n} (reference 3.78, 3.64-3.83)");
    assert_bisection(r, 1.0, 0.5, 0.02);
    // The scaled start begins near equilibrium: an elastic level's unbalanced force at
    // its start is a small fraction of the old load step's (F_new − F_old)/F_new.
    let first_step = &levels(r)[1];
    assert!(first_step.start_unbalanced_force_ratio < 0.05, "{first_step:?}");
}

/// The run's cost counts every step it computed: the geostatic relaxation and every
/// level, the failed ones too, which the final state's step counter (`steps`) leaves out
/// because the search went back to the last stable state after each.
#[test]
fn steps_run_counts_the_failed_levels_that_steps_leaves_out() {
    let r = coarse_cut();
    let s = r.stability.as_ref().unwrap();
    let failed: u64 = s.levels.iter().filter(|l| !l.stable).map(|l| l.steps).sum();
    assert!(failed > 0, "a bisection has failed levels");
    assert_eq!(r.steps_run(), s.geostatic_steps + s.levels.iter().map(|l| l.steps).sum::<u64>());
    // The final state is the last failed level's end: the other failed levels are not
    // in its counter.
    let kept = s.levels.iter().filter(|l| !l.stable).map(|l| l.steps).max().unwrap();
    assert!(
        r.steps_run() >= r.solver.step + failed - kept,
        "run {} against the counter {}",
        r.steps_run(),
        r.solver.step
    );
    assert!(r.steps_run() > r.solver.step);
}

/// SF does not depend on how the bracket is approached: steps 0.5 and 0.25 agree within
/// the analysis tolerance.
#[test]
fn vertical_cut_stability_number_does_not_depend_on_the_step() {
    let a = coarse_cut();
    let b = run_study(CUT, &[COARSE, "analysis.step=0.25"]);
    let (fa, fb) = (a.stability.as_ref().unwrap().sf.unwrap(), b.stability.as_ref().unwrap().sf.unwrap());
    assert!((fa - fb).abs() <= 0.02, "SF {fa} (step 0.5) vs {fb} (step 0.25)");
}

/// φ > 0: the flat c–φ slope (2:1, φ = 20°, c/γH = 0.05, no foundation) against
/// Bishop's F_g = 3.39 (bench/bishop.py --fine), approached from above: 4.19 at this
/// spacing (10 per height) with the study's corrected divergence, 3.48 at 20 per height
/// (ν = 0.45; README "What accuracy costs"). The band is ±6%: the plain divergence's
/// 4.5 falls outside it.
#[test]
fn flat_c_phi_slope_gravity_factor_from_above_bishop() {
    let r = run_study(CPHI, &[COARSE]);
    assert_eq!(r.status(), "ok", "{}", r.outcome.message());
    let sf = r.stability.as_ref().unwrap().sf.unwrap();
    assert!((3.95..=4.45).contains(&sf), "F_g = {sf} (Bishop 3.39)");
    assert_bisection(&r, 1.0, 0.5, 0.02);
}

/// φ = 0: the gravity factor equals the strength-reduction factor (within 3%).
#[test]
fn gravity_increase_equals_strength_reduction_for_phi_0() {
    let gi = coarse_cut();
    let sr = run_study(CUT, &[COARSE, "analysis.method=strength_reduction"]);
    assert_eq!(gi.status(), "ok", "{}", gi.outcome.message());
    assert_eq!(sr.status(), "ok", "{}", sr.outcome.message());
    let (a, b) = (figure(gi, "stability_number"), figure(&sr, "stability_number"));
    assert!((a - b).abs() / a < 0.03, "gravity increase N = {a}, strength reduction N = {b}");
}

/// A cohesionless slope flatter than φ cannot be failed by raising gravity: the search
/// reports `no_failure` at once (only the first level is judged, no walk up to max_factor).
#[test]
fn cohesionless_slope_flatter_than_phi_is_no_failure() {
    let r = run_study(
        SLOPE_60,
        &[
            COARSE,
            "scene.angle=25",
            "material.cohesion=0",
            "material.friction_angle=35",
            "material.dilation_angle=0",
            "analysis.max_factor=10",
        ],
    );
    assert_eq!(r.status(), "no_failure", "{}", r.outcome.message());
    assert!(figure(&r, "levels") <= 1.0, "levels: {}", figure(&r, "levels"));
    assert_eq!(r.stability.as_ref().and_then(|s| s.sf), Some(10.0));
}

/// The dx-scaled keys of the old criterion are refused with their replacement named;
/// the new ones are range-checked.
#[test]
fn old_failure_keys_name_their_replacement() {
    let run = |set: &str| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_iksph"))
            .args(["run", CUT, "--quiet", "--out"])
            .arg(std::env::temp_dir().join(format!("iksph-slope-keys-{}", std::process::id())))
            .args(["--set", set])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        (out.status.code(), String::from_utf8_lossy(&out.stderr).to_string())
    };
    let (code, err) = run("analysis.failure_displacement=0.2");
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("analysis.collapse_displacement"), "{err}");
    let (code, err) = run("analysis.creep_displacement=0");
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("analysis.creep_displacement") && err.contains("out of range"), "{err}");
}

/// A cohesionless slope steeper than φ (45° against φ = 35°) cannot stand: under gravity
/// increase it is `unstable_at_start` (the counterpart of the flatter slope above), and
/// strength reduction finds the infinite-slope answer SF = tan φ / tan β = 0.700: the
/// bracket must hold it within 5% (tan(φ/F) in place of tan φ / F would give 0.78). At
/// 20 particles per height (10 per height gives [0.75, 0.775]: the coarse lattice's
/// excess strength, README "What accuracy costs").
#[test]
fn cohesionless_slope_steeper_than_phi_fails_at_tan_phi_over_tan_beta() {
    let gi = run_study(SLOPE_60, &[&["scene.spacing=0.5"], &COHESIONLESS_45[..]].concat());
    assert_eq!(gi.status(), "unstable_at_start", "{}", gi.outcome.message());
    let (low, high) = cohesionless_45_bracket(&["scene.spacing=0.5"]);
    let exact = tan_phi_over_tan_beta();
    assert!(low <= 1.05 * exact && high >= 0.95 * exact, "bracket [{low}, {high}] against {exact:.3}");
}

/// The 60° slope's section turned into a cohesionless 45° slope with φ = 35°, ψ = 0.
const COHESIONLESS_45: [&str; 4] =
    ["scene.angle=45", "material.cohesion=0", "material.friction_angle=35", "material.dilation_angle=0"];

/// tan φ / tan β = 0.700 for the cohesionless 45° slope: the infinite slope's SF.
fn tan_phi_over_tan_beta() -> f64 {
    35f64.to_radians().tan() / 45f64.to_radians().tan()
}

/// The strength-reduction bracket (sf_low, sf_high) of the cohesionless 45° slope with
/// `extra` settings, searched from 0.4 in steps of 0.2 to a tolerance of 0.05.
fn cohesionless_45_bracket(extra: &[&str]) -> (f64, f64) {
    let search = [
        "analysis.method=strength_reduction",
        "analysis.start=0.4",
        "analysis.step=0.2",
        "analysis.tolerance=0.05",
        "analysis.max_factor=2",
    ];
    let r = run_study(SLOPE_60, &[&COHESIONLESS_45[..], &search, extra].concat());
    assert_eq!(r.status(), "ok", "{}", r.outcome.message());
    let s = r.stability.as_ref().unwrap();
    (s.sf_low.unwrap(), s.sf_high.unwrap())
}

/// The coarse lattice's excess frictional strength is the plain SPH divergence's: once a
/// slip band shears the lattice, the plain divergence of its isochoric shear is a
/// compression (`physics::kernel_correction`'s test), which raises the band's pressure
/// and so its Drucker–Prager strength. At 10 particles per height the cohesionless 45°
/// slope's strength-reduction bracket is [0.75, 0.775] with the plain divergence, above
/// tan φ / tan β = 0.700, and [0.70, 0.75) with the Bonet–Lok corrected one, which holds
/// it (README "What accuracy costs", the flat c–φ slope).
#[test]
fn corrected_divergence_removes_the_coarse_frictional_excess() {
    let bracket = |correct: &str| cohesionless_45_bracket(&[COARSE, correct]);
    let exact = tan_phi_over_tan_beta();
    // The criterion of the 20-per-height test above: the bracket holds it within 5%.
    let holds = |(low, high): (f64, f64)| low <= 1.05 * exact && high >= 0.95 * exact;
    let corrected = bracket("numerics.kernel_correction=true");
    assert!(holds(corrected), "corrected: bracket {corrected:?} against {exact:.3}");
    let plain = bracket("numerics.kernel_correction=false");
    assert!(!holds(plain), "plain: bracket {plain:?} (the excess this test documents) against {exact:.3}");
}

/// Broken rock under `fracture.damaged: residual` is the cohesionless Mohr–Coulomb
/// material of its residual friction φ_r: a 45° brittle slope whose every particle is
/// broken from the start has the strength-reduction answer SF = tan φ_r / tan β of the
/// infinite slope, 0.700 for φ_r = 35° and 0.466 for φ_r = 25° (the rock's own φ = 35°
/// in both, so the second bracket moves only if φ_r is what holds the slope), within 5%,
/// at 20 particles per height (as the test above).
#[test]
fn fully_broken_residual_slope_fails_at_tan_phi_r_over_tan_beta() {
    for phi_r in [35.0f64, 25.0] {
        let sets = [
            "scene.spacing=0.5".to_string(),
            "scene.angle=45".into(),
            "material.model=brittle".into(),
            "material.friction_angle=35".into(),
            "material.tensile_strength=3e5".into(),
            "material.dilation_angle=null".into(),
            format!("fracture={{coupling: pairwise, damaged: residual, residual_friction_angle: {phi_r}}}"),
            "analysis.method=strength_reduction".into(),
            "analysis.start=0.3".into(),
            "analysis.step=0.2".into(),
            "analysis.tolerance=0.05".into(),
            "analysis.max_factor=2".into(),
        ];
        let loaded = load_study(std::path::Path::new(SLOPE_60), &sets).unwrap_or_else(|e| panic!("{e}"));
        let spec = &expand(&loaded).unwrap()[0];
        let mut model = scene::build(&spec.study, spec.seed).expect("scene").model;
        let p = &mut model.particles;
        for i in 0..p.len() {
            if p.kind[i] == Kind::Solid {
                p.state[i] = State::Shear;
            }
        }
        let mut solver = Solver::new(model);
        let a = spec.study.analysis.as_ref().unwrap();
        let r = stability::search(&mut solver, FactorKind::Strength, a, spec.study.run.max_steps, 10.0, &|_| {});
        let (low, high) = (r.sf_low.expect("a stable level"), r.sf_high.expect("a failed level"));
        let exact = phi_r.to_radians().tan() / 45f64.to_radians().tan();
        assert!(
            low <= 1.05 * exact && high >= 0.95 * exact,
            "φ_r = {phi_r}: bracket [{low}, {high}] against {exact:.3}"
        );
    }
}

/// The paper's simple slope at a 2 m spacing (46 particles, 2 s): a brittle slope
/// that fails gets `failure_sequence.png` beside `damage.png`, its first failed level's
/// cracks in the order they formed; a Mohr–Coulomb slope (no fracture, no crack order)
/// gets none.
#[test]
fn a_failed_brittle_slope_draws_its_failure_sequence() {
    use crate::common::{iksph, s, scratch};
    let png = |p: &std::path::Path| std::fs::read(p).is_ok_and(|b| b.starts_with(b"\x89PNG"));
    let study = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/paper/simple_slope.yaml");
    let out = scratch("slope/failure_sequence");
    let o = iksph(&["run", s(&study), "--out", s(&out), "--threads", "1", "--quiet", "--set", "scene.spacing=2.0"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(png(&out.join("damage.png")) && png(&out.join("failure_sequence.png")));
    assert!(png(&out.join("failed_level.png")));
    let plastic = scratch("slope/failure_sequence_mc");
    let o = iksph(&[
        "run",
        s(&study),
        "--out",
        s(&plastic),
        "--quiet",
        "--set",
        "scene.spacing=2.0",
        "--set",
        "material.model=mohr_coulomb",
        "--set",
        "material.dilation_angle=0",
        "--set",
        "material.tensile_strength=null",
        "--set",
        "fracture=null",
        "--set",
        "analysis.max_factor=2.0",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(png(&plastic.join("levels.png")) && !plastic.join("failure_sequence.png").exists());
    assert!(!plastic.join("failed_level.png").exists());
}

/// `analysis.geostatic_tolerance` sets the elastic geostatic step's tolerance alone: with
/// it at the default 1e-4 and the levels at 1e-5, the geostatic step is the default
/// run's to the step while the first level runs longer; without it the geostatic step
/// takes the levels' 1e-5. Out of range it is refused by name.
#[test]
fn geostatic_tolerance_applies_to_the_geostatic_step_only() {
    let one_level = [COARSE, "analysis.start=2.0", "analysis.max_factor=2.001"];
    let with = |extra: &[&str]| {
        let sets: Vec<&str> = one_level.iter().chain(extra).copied().collect();
        let r = run_study(CUT, &sets);
        let s = r.stability.expect("a stability analysis");
        (s.geostatic_steps, s.levels[0].steps)
    };
    let (geo, level) = with(&[]);
    let (geo_split, level_split) = with(&["numerics.equilibrium_tolerance=1e-5", "analysis.geostatic_tolerance=1e-4"]);
    let (geo_tight, _) = with(&["numerics.equilibrium_tolerance=1e-5"]);
    assert_eq!(geo_split, geo, "the geostatic step kept its own tolerance");
    assert!(level_split > level, "levels at 1e-5 ran {level_split} steps against {level} at 1e-4");
    assert!(geo_tight > geo, "the geostatic step at 1e-5 ran {geo_tight} steps against {geo} at 1e-4");

    assert_out_of_range("analysis.geostatic_tolerance", "0");
}

/// `analysis.geostatic_damping` damps the elastic geostatic step, and only it: kinetic
/// (the default) relaxes the coarse cut in a fraction of the adaptive damping's steps
/// (README "Cost of a safety factor": 2,020 against 10,800 at 10 per height), and the
/// levels after it are damped by `numerics.damping` (adaptive here, whose coefficient
/// is positive). Until 2026-12-22 the solver kept the damping it was built with, so the
/// key did nothing and every geostatic step ran adaptive.
#[test]
fn geostatic_damping_damps_the_geostatic_step_only() {
    let one_level = [COARSE, "analysis.start=2.0", "analysis.max_factor=2.001"];
    let with = |extra: &[&str]| {
        let sets: Vec<&str> = one_level.iter().chain(extra).copied().collect();
        let r = run_study(CUT, &sets);
        let damping = r.solver.damping_coefficient();
        (r.stability.expect("a stability analysis").geostatic_steps, damping)
    };
    let (kinetic, level_damping) = with(&[]);
    let (adaptive, _) = with(&["analysis.geostatic_damping=adaptive"]);
    assert!(2 * kinetic < adaptive, "geostatic steps: kinetic {kinetic}, adaptive {adaptive}");
    assert!(level_damping > 0.0, "the levels are damped adaptively, c = {level_damping}");

    // summary.json says which damping the geostatic step had.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sets = [COARSE.to_string(), "analysis.max_factor=1.001".to_string()];
    let study = expand(&load_study(&root.join(CUT), &sets).unwrap()).unwrap().remove(0).study;
    let r = iksph::run::execute(&study, 1).unwrap();
    assert_eq!(r.summary(&study)["geostatic_damping"], "damping_kinetic");
}

/// The viscous hourglass control carries no load where the spring does: at 10 per height
/// the vertical cut's SF with `numerics.hourglass_viscosity: 0.1` is the plain cut's (the
/// same bracket; 2.219 on 2026-12-21, in 2.4x the steps: the dashpot is left out of the
/// unbalanced force, so a level waits until the modes it damps have settled), while the
/// spring α = 0.2 raises it by more than 5% (2.484). Each is named in the run's effects
/// only when on.
#[test]
fn hourglass_dashpot_leaves_the_safety_factor_where_the_spring_raises_it() {
    let sf = |r: &RunResult| r.stability.as_ref().unwrap().sf.unwrap();
    let names = |r: &RunResult| r.solver.effects.names(&r.solver.model);
    let plain = coarse_cut();
    let dashpot = run_study(CUT, &[COARSE, "numerics.hourglass_viscosity=0.1"]);
    let spring = run_study(CUT, &[COARSE, "numerics.hourglass=0.2"]);
    assert_eq!(dashpot.status(), "ok", "{}", dashpot.outcome.message());
    assert_eq!(sf(&dashpot), sf(plain), "SF with the dashpot {} against {} without", sf(&dashpot), sf(plain));
    assert!(sf(&spring) > 1.05 * sf(plain), "SF with the spring {} against {} without", sf(&spring), sf(plain));
    assert!(names(&dashpot).contains(&"hourglass_viscosity".to_string()));
    assert!(!names(&dashpot).contains(&"hourglass_control".to_string()));
    assert!(names(&spring).contains(&"hourglass_control".to_string()));
    assert!(!names(plain).iter().any(|n| n.starts_with("hourglass")));
}

/// What "converged" means (README "What converged means"). The equilibrium tolerance is
/// on the net acceleration, and that counts the artificial viscosity, a force that
/// vanishes at rest. A level of the coarse cut at F = 1.5 converges at a net ratio below
/// 1e-4 while its force at rest is 2.0e-4 averaged over the kernel and 1.14e-3 per
/// particle (2026-12-22; the difference is the zero-energy modes, which the average
/// removes). `numerics.equilibrium_at_rest` asks for the averaged force at rest too:
/// the level then runs longer (2,610 steps against 1,410) and ends with it below the
/// tolerance, the zero-energy modes still above it. Measuring it leaves the run as it
/// was: a state that has been asked steps on bit for bit like one that has not.
#[test]
fn equilibrium_at_rest_is_stricter_than_the_net_force() {
    let one_level = [COARSE, "analysis.start=1.5", "analysis.max_factor=1.501", "run.max_steps=40000"];
    let level = |at_rest: &str| {
        let sets: Vec<&str> = one_level.iter().copied().chain([at_rest]).collect();
        let r = run_study(CUT, &sets);
        let l = levels(&r)[0].clone();
        (l, r.solver)
    };
    let tol = 1e-4;
    let (net, mut solver) = level("numerics.equilibrium_at_rest=false");
    assert!(net.converged && net.unbalanced_force_ratio < tol, "{net:?}");
    assert!(net.unbalanced_force_ratio_at_rest > 1.5 * tol, "{net:?}");
    assert!(net.unbalanced_force_ratio_at_rest_particles > 3.0 * net.unbalanced_force_ratio_at_rest, "{net:?}");
    let (rest, _) = level("numerics.equilibrium_at_rest=true");
    assert!(rest.converged && rest.unbalanced_force_ratio_at_rest < tol, "{rest:?}");
    assert!(rest.unbalanced_force_ratio_at_rest_particles > tol, "{rest:?}");
    assert!(rest.steps > net.steps + net.steps / 2, "{} steps at rest against {}", rest.steps, net.steps);

    let mut untouched = solver.clone();
    let asked = solver.unbalanced_force_at_rest();
    assert!(asked.field > 0.0 && asked.particles > asked.field);
    for _ in 0..50 {
        solver.advance().unwrap();
        untouched.advance().unwrap();
    }
    let p = (&solver.model.particles, &untouched.model.particles);
    assert!(p.0.x == p.1.x && p.0.y == p.1.y && p.0.vx == p.1.vx && p.0.txy == p.1.txy);
}

/// `analysis.creep_window` is simulated time, not a number of steps: a level that has
/// not converged by then stops (`creep_window`) after the same simulated time at every
/// spacing, so at half the spacing (half the time step) after about twice the steps, and
/// is judged by the creep rule (the cut at F = 2, far below its SF, is only settling:
/// stable). Without the key the same level runs on until it converges. A window of 0 is
/// refused with the key and its range.
#[test]
fn creep_window_is_simulated_time_not_steps() {
    let one_level = ["analysis.start=2.0", "analysis.max_factor=2.001"];
    let first = |spacing: &str, extra: &[&str]| {
        let sets: Vec<&str> = [spacing].iter().chain(&one_level).chain(extra).copied().collect();
        let r = run_study(CUT, &sets);
        r.stability.expect("a stability analysis").levels[0].clone()
    };
    let free = first(COARSE, &[]);
    assert_eq!(free.stop_reason.name(), "converged", "{free:?}");
    let window = ["analysis.creep_window=0.5"];
    let (coarse, fine) = (first(COARSE, &window), first("scene.spacing=0.5", &window));
    for l in [&coarse, &fine] {
        assert_eq!(l.stop_reason.name(), "creep_window", "{l:?}");
        assert!(l.stable && !l.converged, "{l:?}");
    }
    assert!(coarse.steps < free.steps, "window {} steps, converged after {}", coarse.steps, free.steps);
    let ratio = fine.steps as f64 / coarse.steps as f64;
    assert!((1.7..2.3).contains(&ratio), "{} steps at 0.5 m against {} at 1 m", fine.steps, coarse.steps);

    assert_out_of_range("analysis.creep_window", "0");
}

/// The creep rule at the window tells a collapse from a settling level before either has
/// ended (what condition A's 1 s window relies on at 1.07 m). The coarse cut at F = 3
/// (N = 5.9, far above its 4.35) runs away after about 0.37 s; stopped at a window of
/// 0.2 s it is still short of the collapse threshold (0.2 m) but accelerating, and is
/// judged failed. At F = 2, below its SF, the same window finds it settling: stable. A
/// window that let a collapse through as stable, or a rule that read the displacement
/// and not its trend, would fail one of the two.
#[test]
fn the_creep_window_fails_a_collapse_it_cuts_off() {
    let level = |f: &str, extra: &[&str]| {
        let (start, max) = (format!("analysis.start={f}"), format!("analysis.max_factor={f}01"));
        let sets: Vec<&str> = [COARSE, start.as_str(), max.as_str()].iter().chain(extra).copied().collect();
        levels(&run_study(CUT, &sets))[0].clone()
    };
    let free = level("3.0", &[]);
    assert_eq!((free.stop_reason.name(), free.stable), ("runaway", false), "{free:?}");
    let window = ["analysis.creep_window=0.2", "analysis.creep_displacement=0.0005"];
    let (collapse, settling) = (level("3.0", &window), level("2.0", &window));
    assert_eq!(collapse.stop_reason.name(), "creep_window", "{collapse:?}");
    assert!(!collapse.stable, "{collapse:?}");
    assert!(collapse.steps < free.steps, "window {} steps, runaway after {}", collapse.steps, free.steps);
    let judged = collapse.crest_inelastic.max(collapse.mechanism_inelastic);
    assert!(judged < 0.2, "failed by the trend, not by passing the threshold: {judged} m");
    assert_eq!(settling.stop_reason.name(), "creep_window", "{settling:?}");
    assert!(settling.stable, "{settling:?}");
}

/// The mechanism measure (`analysis.mechanism`, the inelastic displacement that 1% of
/// the body's mass exceeds) finds a collapse that the monitor does not show. With the
/// first monitor at the back of the coarse vertical cut's base, far from its wedge, the
/// monitor alone never sees the cut fail (stable through F = 3, though the cut's SF is
/// 2.22 with the crest monitor); judged, the mechanism brackets the SF within 3% of the
/// crest's (2.1875 against 2.21875 on 2026-12-25).
#[test]
fn the_mechanism_fails_a_level_that_the_monitor_does_not_see() {
    let far = "monitors=[{name: back, at: [19.5, 0.5]}]";
    let blind = run_study(CUT, &[COARSE, far, "analysis.max_factor=3.0", "run.max_steps=4000"]);
    let blind = blind.stability.expect("a stability analysis");
    assert_eq!(blind.sf, Some(3.0), "{:?}", blind.levels);
    let crest = coarse_cut().stability.as_ref().unwrap().sf.unwrap();
    let judged = run_study(CUT, &[COARSE, far, "analysis.mechanism=judged"]);
    let s = judged.stability.as_ref().expect("a stability analysis");
    let sf = s.sf.expect("an SF");
    assert!((sf / crest - 1.0).abs() < 0.03, "SF {sf} with the mechanism judged, {crest} by the crest");
    // The failed levels failed by the mechanism, the stable ones stayed below it.
    let threshold = 0.02 * 10.0;
    for l in &s.levels {
        if l.stable {
            assert!(l.mechanism_inelastic < threshold, "{l:?}");
        } else {
            assert!(l.mechanism_inelastic > threshold && l.crest_inelastic < threshold, "{l:?}");
        }
    }
}
