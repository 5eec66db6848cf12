//! Cases that break solvers (issue 14 §2): each ends with a meaningful status and a
//! finite state in which no particle has gone through the base. The vertical cut
//! (H = 10 m, c = 100 kPa, φ = 0; N = γH·SF/c, reference 3.78) runs at 10 particles per
//! height unless said otherwise: at that spacing it gives N = 4.35 (SF 2.22), the
//! figure the cases below are held against.

use crate::common::run_study;
use iksph::run::RunResult;
use iksph::sph::Kind;

const CUT: &str = "studies/validation/vertical_cut.yaml";
const SLOPE: &str = "studies/paper/simple_slope.yaml";
/// γH/c of the vertical cut: N = SF·γH/c.
const GAMMA_H_OVER_C: f64 = 2000.0 * 9.81 * 10.0 / 1.0e5;

/// Every solid particle finite and above the base's wall layers (y = 0 is the base;
/// half a spacing of overlap allowed); returns the SF.
fn check_state(r: &RunResult, dx: f64) -> Option<f64> {
    let p = &r.solver.model.particles;
    for i in (0..p.len()).filter(|&i| p.kind[i] == Kind::Solid) {
        let finite = [p.x[i], p.y[i], p.vx[i], p.vy[i], p.rho[i], p.p[i], p.txx[i], p.tyy[i], p.txy[i]];
        assert!(finite.iter().all(|v| v.is_finite()), "particle {i} not finite: {finite:?}");
        assert!(p.y[i] > -0.5 * dx, "particle {i} went through the base: y = {}", p.y[i]);
    }
    r.stability.as_ref().and_then(|s| s.sf)
}

/// Nearly incompressible (ν = 0.49, bulk modulus 25× the shear modulus, a time step
/// 2.6× shorter): the user sees the same answer as at ν = 0.3, within 10%.
#[test]
fn nearly_incompressible_cut_gives_the_same_answer() {
    let r = run_study(CUT, &["scene.spacing=1.0", "material.poisson_ratio=0.49"]);
    assert_eq!(r.status(), "ok", "{}", r.outcome.message());
    let n = check_state(&r, 1.0).unwrap() * GAMMA_H_OVER_C;
    assert!((n / 4.35 - 1.0).abs() < 0.10, "N = {n:.2} at ν = 0.49 (4.35 at ν = 0.3)");
}

/// The largest time step a study may ask for (CFL 1, four times the default) stays
/// stable and gives the same SF within 5%; CFL 2 is refused before anything runs.
#[test]
fn time_step_at_the_cfl_limit_is_stable_and_beyond_it_refused() {
    let r = run_study(CUT, &["scene.spacing=1.0", "numerics.cfl=1.0"]);
    assert_eq!(r.status(), "ok", "{}", r.outcome.message());
    let n = check_state(&r, 1.0).unwrap() * GAMMA_H_OVER_C;
    assert!((n / 4.35 - 1.0).abs() < 0.05, "N = {n:.2} at CFL 1");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let err = iksph::study::load_study(&root.join(CUT), &["numerics.cfl=2.0".to_string()]).unwrap_err().to_string();
    assert!(err.contains("numerics.cfl") && err.contains("0 < C ≤ 1"), "{err}");
}

/// Eight particles per height: coarse, still an answer, on the safe side of the
/// reference (SPH overestimates N at coarse spacing: 4.35 / 4.11 / 3.80 at 10 / 20 / 40).
#[test]
fn very_coarse_cut_still_answers() {
    let r = run_study(CUT, &["scene.spacing=1.25"]);
    assert_eq!(r.status(), "ok", "{}", r.outcome.message());
    let n = check_state(&r, 1.25).unwrap() * GAMMA_H_OVER_C;
    assert!(n > 3.78 && n < 5.0, "N = {n:.2} at H/8");
}

/// A cohesionless vertical cut (c = 0, φ = 30°) cannot stand: `unstable_at_start`,
/// with its bound, not a diverged or hanging run.
#[test]
fn cohesionless_vertical_cut_is_unstable_at_start() {
    let r = run_study(CUT, &["scene.spacing=1.0", "material.cohesion=0.0", "material.friction_angle=30.0"]);
    assert_eq!(r.status(), "unstable_at_start", "{}", r.outcome.message());
    check_state(&r, 1.0);
    assert_eq!(r.stability.as_ref().and_then(|s| s.sf_high), Some(1.0));
}

/// A very strong slope (β = 45°, φ = 30°, c = 10 MPa, so SF in the thousands) at
/// gravity factors 50–60: `no_failure` at max_factor, the state finite.
#[test]
fn strong_slope_at_gravity_factor_50_does_not_fail() {
    let r = run_study(
        CUT,
        &[
            "scene.spacing=1.0",
            "scene.angle=45.0",
            "material.friction_angle=30.0",
            "material.cohesion=1.0e7",
            "analysis.start=50.0",
            "analysis.max_factor=60",
        ],
    );
    assert_eq!(r.status(), "no_failure", "{}", r.outcome.message());
    assert_eq!(check_state(&r, 1.0), Some(60.0));
}

/// Brittle rock with no tensile strength, and very heterogeneous rock (Weibull m = 1.5,
/// weakest particles a few per cent of the mean): they crack at once, and say so
/// (`unstable_at_start`, cracks counted), with a finite state.
#[test]
fn brittle_rock_without_tension_or_very_heterogeneous_cracks_and_says_so() {
    let weak = [
        vec!["scene.spacing=1.0", "material.tensile_strength=0.0"],
        vec![
            "scene.spacing=1.0",
            "heterogeneity={weibull_m: 1.5, properties: [youngs_modulus, cohesion, tensile_strength], mean_is: mean, correlation_length: 0}",
        ],
    ];
    for sets in weak {
        let r = run_study(SLOPE, &sets);
        assert!(matches!(r.status().as_str(), "unstable_at_start" | "ok"), "{sets:?}: {}", r.status());
        check_state(&r, 1.0);
        let s = r.stability.as_ref().unwrap();
        assert!(s.cracks_tensile + s.cracks_shear > 0, "{sets:?}: no cracks");
    }
}

/// A long run after collapse (issue 14 §2): a cohesionless vertical cut (c = 0,
/// φ = 30°) run dynamically for 10 s (`analysis.method: none`, `run.until: {end_time:
/// 10}`). On a 5 m foundation with a 20 m toe flat the rock slumps onto the toe and
/// comes to rest as a heap inside the section, every particle finite and above the
/// base. Without a toe (base 0) part of the heap falls past the section's end for ever:
/// still `ok` (it ended `diverged` at t = 4.1 s when a thinning surface particle of the
/// cohesionless sand reached ρ = 0.2 ρ0), and only particles beyond the end are below
/// the base.
#[test]
fn a_collapsed_cut_run_on_for_ten_seconds_comes_to_rest_on_its_toe() {
    let dynamic =
        ["material.cohesion=0.0", "material.friction_angle=30.0", "analysis.method=none", "run.until={end_time: 10.0}"];
    let on_toe: Vec<&str> =
        ["scene.spacing=1.0", "scene.base=5.0", "scene.toe=20.0"].into_iter().chain(dynamic).collect();
    let r = run_study(CUT, &on_toe);
    assert_eq!(r.status(), "ok", "{}", r.outcome.message());
    check_state(&r, 1.0);
    let p = &r.solver.model.particles;
    let solid: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Solid).collect();
    let fastest = solid.iter().map(|&i| p.vx[i].hypot(p.vy[i])).fold(0.0, f64::max);
    assert!(fastest < 0.1, "still moving at {fastest:.3} m/s after 10 s");
    let moved = solid.iter().filter(|&&i| p.x_ref[i] - p.x[i] > 2.0).count();
    assert!(moved > 20, "only {moved} particles slumped toward the toe");
    assert!(solid.iter().all(|&i| p.x[i] > 0.0), "a particle left the section over the toe");

    let no_toe: Vec<&str> = ["scene.spacing=1.0"].into_iter().chain(dynamic).collect();
    let r = run_study(CUT, &no_toe);
    assert_eq!(r.status(), "ok", "{}", r.outcome.message());
    let p = &r.solver.model.particles;
    for i in (0..p.len()).filter(|&i| p.kind[i] == Kind::Solid) {
        assert!(p.x[i].is_finite() && p.y[i].is_finite() && p.rho[i].is_finite(), "particle {i} not finite");
        assert!(
            p.y[i] > -0.5 || p.x[i] < 0.0,
            "particle {i} below the base inside the section: ({}, {})",
            p.x[i],
            p.y[i]
        );
    }
}

/// Dense, overlapping fissures (issue 14 §2): the quickstart's slope cut by 40 fissures
/// of about 8 m (it ships 6; in Table 1's C4, 40 fissures of 20 m share a 509 × 486 m
/// box, so this is far denser): most particles lie in a fissure band, the joints cross
/// each other, and the run still ends with an answer, here `unstable_at_start` naming
/// the fissure a block slid on, with a finite state.
#[test]
fn dense_overlapping_fissures_end_with_an_answer() {
    let r = run_study(
        "studies/quickstart.yaml",
        &["design=null", "fissures.count=40", "fissures.length.normal.mean=8.0", "run.max_steps=4000"],
    );
    assert!(matches!(r.status().as_str(), "ok" | "unstable_at_start"), "{}: {}", r.status(), r.outcome.message());
    check_state(&r, 1.0);
    let p = &r.solver.model.particles;
    let solid = (0..p.len()).filter(|&i| p.kind[i] == Kind::Solid).count();
    let band = (0..p.len()).filter(|&i| p.state[i] == iksph::sph::State::Fissure).count();
    assert!(2 * band > solid, "{band} of {solid} particles in a band: not dense");
    if r.status() == "unstable_at_start" {
        assert!(r.message().contains("fissure "), "{}", r.message());
    }
}

/// The cut held just below and just above its collapse factor (issue 14 §2; the search
/// brackets it in 2.219–2.234 at this spacing): started directly at 0.99× (2.20) it
/// stands, `no_failure`, with its crest well short of collapse; at 1.01× (2.25) it
/// runs away, `unstable_at_start`. The verdict does not depend on reaching the factor
/// by the search's path or in one jump from the elastic state.
#[test]
fn the_cut_held_just_below_and_above_its_collapse_factor() {
    let held = |f: &str| {
        let sets = [
            "scene.spacing=1.0".to_string(),
            format!("analysis.start={f}"),
            format!("analysis.max_factor={f}01"),
            "analysis.step=1.0".to_string(),
        ];
        run_study(CUT, &sets.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let below = held("2.20");
    assert_eq!(below.status(), "no_failure", "{}", below.message());
    check_state(&below, 1.0);
    let above = held("2.25");
    assert_eq!(above.status(), "unstable_at_start", "{}", above.message());
    check_state(&above, 1.0);
    assert_eq!(above.stability.as_ref().and_then(|s| s.sf_high), Some(2.25));
}

/// The oscillating plate with artificial stress and hourglass control off (issue 14
/// §2): the tensile instability tears the elastic plate apart within a tenth of a
/// period, and the run says so (`diverged`, naming the step, the bond and its stretch)
/// instead of passing off a period. (With hourglass control on and artificial stress
/// off the shipped plate stays intact: largest bond stretch 1.10, period −1.2%.)
#[test]
fn the_plate_without_artificial_stress_reports_the_tensile_instability() {
    let r = run_study(
        "studies/validation/oscillating_plate.yaml",
        &["numerics.artificial_stress=0.0", "numerics.hourglass=0.0"],
    );
    assert_eq!(r.status(), "diverged", "{}", r.message());
    let m = r.message();
    assert!(m.contains("tensile instability") && m.contains("step ") && m.contains("stretched"), "{m}");
    assert!(r.solver.time < 0.1 * 0.254, "detected at t = {} s", r.solver.time);
}

/// The spread of σ1 (Pa, tension positive) over the solid particles more than three
/// spacings from every edge of the confined-specimen study, and its mean.
fn interior_sigma1(overrides: &[&str]) -> (f64, f64) {
    let r = run_study("tests/all/confined_specimen.yaml", overrides);
    assert_eq!(r.status(), "ok", "{}", r.outcome.message());
    let p = &r.solver.model.particles;
    let (dx, edge) = (0.02, 0.06);
    let v: Vec<f64> = (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Solid && p.x[i] > edge && p.x[i] < 1.0 - edge)
        .filter(|&i| p.y[i] > edge && p.y[i] < 1.0 - edge)
        .map(|i| iksph::analysis::run_pictures::largest_principal(p.stress(i)))
        .collect();
    assert!(v.len() > 1000, "{} interior particles at dx = {dx}", v.len());
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let sd = (v.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt();
    (mean, sd)
}

/// A specimen in uniaxial compression (3–5 MPa axially, the sides free) has σ1 ≈ 0
/// throughout its interior: the stress field `stress.png` draws is uniform where it
/// must be (a control for the confined case below).
#[test]
fn an_unconfined_specimen_has_a_uniform_lateral_stress() {
    let (mean, sd) = interior_sigma1(&["scene.confining_pressure=0"]);
    assert!(mean.abs() < 0.1e6 && sd < 0.1e6, "σ1 mean {mean:.3e} Pa, spread {sd:.3e} Pa");
}

/// A confined specimen (p_c = 1 MPa on its sides, 3–5 MPa axially) has σ1 = −p_c
/// throughout its interior. Found by hand with `stress.png` (2026-12-18) and fixed:
/// the confining traction was stored per particle before the solver sorted the
/// particles by cell and was not reordered with them, so it pushed on whichever
/// particles took the edge columns' indices: the interior's mean σ1 was +0.05 MPa
/// and the field striped, ±4 MPa (spread 1.3 MPa).
#[test]
fn a_confined_specimen_has_a_uniform_lateral_stress() {
    let (mean, sd) = interior_sigma1(&[]);
    assert!((mean + 1.0e6).abs() < 0.1e6 && sd < 0.1e6, "σ1 mean {mean:.3e} Pa, spread {sd:.3e} Pa");
}
