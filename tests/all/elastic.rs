//! The SPH elastic core against elasticity (validation-references.md, "Elasticity").

use crate::common::{figure, run_study, with_threads};

const COLUMN: &str = "studies/validation/elastic_column.yaml";
const PLATE: &str = "studies/validation/oscillating_plate.yaml";

/// Confined column under its own weight: σyy = −ρg(H − y) within 2% RMS of ρgH and
/// σxx/σyy within 5% of ν/(1 − ν) = 0.4286, away from the walls.
#[test]
fn confined_column_matches_the_elastic_solution() {
    let r = run_study(COLUMN, &[]);
    assert_eq!(r.outcome.status(), "ok", "{}", r.outcome.message());
    let err = figure(&r, "syy_rms_error");
    let k0 = figure(&r, "k0_relative_error");
    assert!(err < 0.02, "σyy RMS error {err:.4} of ρgH");
    assert!(k0.abs() < 0.05, "σxx/σyy off by {:.2}% (measured {})", 100.0 * k0, figure(&r, "k0_measured"));
}

/// Mie–Grüneisen reduces to the linear law under quasi-static gravity: the same state
/// within 1%.
#[test]
fn mie_gruneisen_column_equals_the_linear_one() {
    let lin = run_study(COLUMN, &[]);
    let mg = run_study(COLUMN, &["material.eos={mie_gruneisen: {gamma: 1.5, b0: 2.0e9, c0: 1.0e9}}"]);
    assert_eq!(mg.outcome.status(), "ok", "{}", mg.outcome.message());
    assert!(mg.solver.effects.names(&mg.solver.model).contains(&"energy".to_string()));
    assert!(!lin.solver.effects.names(&lin.solver.model).contains(&"energy".to_string()));
    let (a, b) = (&lin.solver.model.particles, &mg.solver.model.particles);
    let scale = lin.figures["syy_rms_error"].as_f64().unwrap().max(0.0) + 1.0;
    let rho_g_h = 2000.0 * 9.81 * 2.0 * scale;
    let mut worst = 0.0f64;
    for i in 0..a.len() {
        if a.kind[i] == iksph::sph::Kind::Solid {
            worst = worst.max((a.stress(i)[1] - b.stress(i)[1]).abs() / rho_g_h);
        }
    }
    assert!(worst < 0.01, "σyy differs by {:.3}% of ρgH", 100.0 * worst);
    // σyy is fixed by equilibrium whatever the EOS, so check the pressure itself: every
    // particle's p is Eq. 3 at its own ρ and e, and at the bottom Eq. 3's quadratic
    // Hugoniot term b0η² (a few hundred Pa here) makes it measurably not the linear law.
    let eos = mg.solver.model.eos;
    let mut nonlinear = 0.0f64;
    for i in 0..b.len() {
        if b.kind[i] != iksph::sph::Kind::Solid {
            continue;
        }
        let want = eos.pressure(b.bulk[i], b.rho[i], b.rho0[i], b.e[i]);
        assert!((b.p[i] - want).abs() <= 1e-9 * rho_g_h, "particle {i}: p = {} but Eq. 3 gives {want}", b.p[i]);
        let linear = b.bulk[i] * (b.rho[i] / b.rho0[i] - 1.0);
        nonlinear = nonlinear.max(b.p[i] - linear);
    }
    assert!(nonlinear > 1e-3 * rho_g_h, "p never departs from the linear law (by {nonlinear} Pa)");
}

/// One or two threads: bit-identical final state.
#[test]
fn thread_count_does_not_change_results() {
    let one = with_threads(1, || run_study(COLUMN, &["run.max_steps=400", "run.until=equilibrium"]));
    let two = with_threads(2, || run_study(COLUMN, &["run.max_steps=400", "run.until=equilibrium"]));
    let (a, b) = (&one.solver.model.particles, &two.solver.model.particles);
    assert_eq!(one.solver.step, two.solver.step);
    for i in 0..a.len() {
        assert_eq!(a.x[i].to_bits(), b.x[i].to_bits(), "x of particle {i}");
        assert_eq!(a.vy[i].to_bits(), b.vy[i].to_bits(), "vy of particle {i}");
        assert_eq!(a.tyy[i].to_bits(), b.tyy[i].to_bits(), "tyy of particle {i}");
        assert_eq!(a.p[i].to_bits(), b.p[i].to_bits(), "p of particle {i}");
    }
}

/// Gray et al. (2001) plate: over at least two periods, intact with artificial stress on,
/// energy drift bounded, and the period within 5% of 0.254 s. Without hourglass control
/// the SPH plate is too soft in bending (0.30–0.31 s at dx = 4–2 mm, README "Known
/// gaps"); the shipped study's `hourglass: 1.25` gives 0.2454 s here (−3.4%) and
/// 0.2629 s at dx = 2 mm (+3.5%).
#[test]
fn oscillating_plate_period() {
    // Small amplitude (V_f = 0.01): the 0.254 s reference is linear beam theory; at
    // Gray's V_f = 0.05 the tip swings 60% of the length and the period lengthens.
    let r = run_study(PLATE, &["scene.spacing=0.004", "scene.tip_velocity_ratio=0.01", "run.until={end_time: 0.8}"]);
    assert_eq!(r.outcome.status(), "ok", "{}", r.outcome.message());
    let period = figure(&r, "period");
    assert!(figure(&r, "periods_observed") >= 2.0);
    assert!((period - 0.254).abs() < 0.05 * 0.254, "period {period:.4} s vs 0.254 s ± 5%");
    assert_eq!(r.figures["intact"], serde_json::Value::Bool(true));
    let stretch = figure(&r, "max_bond_stretch");
    assert!(stretch > 1.0 && stretch < 1.1, "largest lattice-bond stretch {stretch}: bending, not breaking");
    let drift = figure(&r, "energy_drift_max");
    assert!(drift.abs() < 0.25, "energy drift {drift}");
}
