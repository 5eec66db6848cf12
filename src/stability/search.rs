//! The bracketing search shared by gravity increase and strength reduction.
//!
//! 1. Geostatic: relax elastically at F = start (its cost is reported apart), then relax
//!    again at F = start with plasticity/fracture on: the first level judged.
//! 2. Raise F by `step` until a level fails (or `max_factor` is reached: `no_failure`),
//!    each level starting from the last stable state.
//!    A level whose relaxation diverges (the violent collapse of a failing slope can
//!    collapse the time step) counts as failed; only a diverging geostatic or first
//!    level makes the run `diverged`.
//! 3. Bisect [sf_low, sf_high], restarting every trial from the last stable state, until
//!    sf_high − sf_low ≤ `tolerance`. SF = sf_low, the last stable factor (Eq. 13).
//!
//! A material that raising gravity cannot fail (elastic; or purely frictional, c = 0 and
//! no tensile strength, whose stress states scale with g) is reported `no_failure`
//! (sf = `max_factor`) as soon as the first level is stable, without stepping there.

use super::failure::{self, Verdict};
use super::settings::Analysis;
use crate::solver::constitutive::Constitutive;
use crate::solver::relax;
use crate::solver::{RunStatus, Solver};
use crate::sph::{Kind, State};
use std::time::Instant;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FactorKind {
    /// g·F (Eq. 13).
    Gravity,
    /// c/F, tan φ/F, σt/F at fixed gravity.
    Strength,
}

/// One level's history row.
#[derive(Debug, Clone, PartialEq)]
pub struct Level {
    pub factor: f64,
    pub steps: u64,
    pub converged: bool,
    pub stable: bool,
    /// Unbalanced-force ratio at the end of the relaxation.
    pub unbalanced_force_ratio: f64,
    /// Largest crest displacement during the level, from its start (m).
    pub crest_moved: f64,
    pub monitor_dx: Vec<f64>,
    pub monitor_dy: Vec<f64>,
    pub kinetic_energy: f64,
    pub cracks_tensile: u64,
    pub cracks_shear: u64,
    pub wall_seconds: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct StabilityResult {
    /// `Ok`, `NoFailure`, `UnstableAtStart` or `Diverged`.
    pub status: RunStatus,
    pub message: String,
    pub sf: Option<f64>,
    pub sf_low: Option<f64>,
    pub sf_high: Option<f64>,
    pub levels: Vec<Level>,
    pub geostatic_steps: u64,
    pub geostatic_seconds: f64,
    /// Crack counts in the first failed state (at sf_high), else at the end.
    pub cracks_tensile: u64,
    pub cracks_shear: u64,
}

/// Tensile and shear crack counts (fissure particles are counted apart).
pub fn crack_counts(solver: &Solver) -> (u64, u64) {
    let p = &solver.model.particles;
    let (mut t, mut s) = (0, 0);
    for k in 0..p.len() {
        match p.state[k] {
            State::Tensile => t += 1,
            State::Shear => s += 1,
            _ => {}
        }
    }
    (t, s)
}

fn set_factor(solver: &mut Solver, kind: FactorKind, f: f64) {
    match kind {
        FactorKind::Gravity => solver.model.gravity_factor = f,
        FactorKind::Strength => solver.model.strength_factor = f,
    }
}

/// Whether raising gravity can fail the material at all.
fn gravity_cannot_fail(solver: &Solver) -> bool {
    let m = &solver.model;
    let p = &m.particles;
    let solid = (0..p.len()).filter(|&i| p.kind[i] == Kind::Solid);
    match m.constitutive {
        Constitutive::Elastic => m.fissures.is_empty(),
        Constitutive::MohrCoulomb | Constitutive::Brittle => {
            solid.clone().all(|i| p.cohesion[i] == 0.0)
                && solid.clone().all(|i| p.tensile[i] <= 0.0 || p.tensile[i].is_infinite())
        }
    }
}

/// Relaxes at factor f from the solver's current state and judges the level.
fn level(
    solver: &mut Solver,
    kind: FactorKind,
    f: f64,
    analysis: &Analysis,
    max_steps: u64,
) -> (Level, Verdict, Option<String>) {
    let started = Instant::now();
    set_factor(solver, kind, f);
    let step0 = solver.step;
    let mut trace = Vec::new();
    let crest = 0;
    let has_monitor = !solver.model.monitors.is_empty();
    let sample_every = (max_steps / 200).max(1);
    let threshold = analysis.failure_displacement * solver.model.dx;
    let start = if has_monitor { solver.monitor_displacement(crest) } else { [0.0; 2] };
    let creep = analysis.failure_creep * solver.model.dx;
    let outcome = relax::relax_while(
        solver,
        max_steps,
        sample_every,
        |s| {
            if has_monitor {
                let d = s.monitor_displacement(crest);
                trace.push(((d[0] - start[0]).powi(2) + (d[1] - start[1]).powi(2)).sqrt());
            }
        },
        // A crest that has run away by ten times the failure threshold has failed: stop
        // rather than follow the collapse (which only costs time, and can collapse the
        // time step as the debris piles up).
        |s| {
            if !has_monitor {
                return true;
            }
            let d = s.monitor_displacement(crest);
            ((d[0] - start[0]).powi(2) + (d[1] - start[1]).powi(2)).sqrt() <= 10.0 * threshold
        },
    );
    let verdict = if outcome.divergence.is_some() {
        Verdict::Failed
    } else {
        failure::judge(outcome.converged, &trace, threshold, creep)
    };
    let (t, s) = crack_counts(solver);
    let n = solver.model.monitors.len();
    let disp: Vec<[f64; 2]> = (0..n).map(|k| solver.monitor_displacement(k)).collect();
    let lvl = Level {
        factor: f,
        steps: solver.step - step0,
        converged: outcome.converged,
        stable: verdict == Verdict::Stable,
        unbalanced_force_ratio: outcome.ratio,
        crest_moved: trace.iter().copied().fold(0.0, f64::max),
        monitor_dx: disp.iter().map(|d| d[0]).collect(),
        monitor_dy: disp.iter().map(|d| d[1]).collect(),
        kinetic_energy: solver.kinetic_energy(),
        cracks_tensile: t,
        cracks_shear: s,
        wall_seconds: started.elapsed().as_secs_f64(),
    };
    (lvl, verdict, outcome.divergence.map(|d| d.message))
}

/// Runs the search. On return `solver` holds the first failed state (the failure
/// mechanism) when there is one, else the last stable state.
pub fn search(solver: &mut Solver, kind: FactorKind, analysis: &Analysis, max_steps: u64) -> StabilityResult {
    let started = Instant::now();
    // Geostatic: the in-situ stress under the starting factor, elastically (so that the
    // sudden application of gravity, whose dynamic overshoot would double the stress,
    // breaks nothing); then the material limits are switched on and the same factor is
    // the first level judged.
    solver.model.material_limits = false;
    let (_, _, diverged) = level(solver, kind, analysis.start, analysis, max_steps);
    solver.model.material_limits = true;
    let geostatic_steps = solver.step;
    let geostatic_seconds = started.elapsed().as_secs_f64();
    let (first, verdict, diverged_first) = match diverged {
        Some(d) => (None, Verdict::Failed, Some(d)),
        None => {
            let (l, v, d) = level(solver, kind, analysis.start, analysis, max_steps);
            (Some(l), v, d)
        }
    };
    let diverged = diverged_first;
    let mut levels: Vec<Level> = first.into_iter().collect();
    let result = |status: RunStatus,
                  message: String,
                  low: Option<f64>,
                  high: Option<f64>,
                  levels: Vec<Level>,
                  solver: &Solver| {
        let (t, s) = crack_counts(solver);
        StabilityResult {
            status,
            message,
            sf: low,
            sf_low: low,
            sf_high: high,
            levels,
            geostatic_steps,
            geostatic_seconds,
            cracks_tensile: t,
            cracks_shear: s,
        }
    };
    if let Some(msg) = diverged {
        return result(RunStatus::Diverged, msg, None, None, levels, solver);
    }
    if verdict == Verdict::Failed {
        return result(
            RunStatus::UnstableAtStart,
            format!("the slope is not stable at the starting factor {}", analysis.start),
            None,
            Some(analysis.start),
            levels,
            solver,
        );
    }
    if kind == FactorKind::Gravity && gravity_cannot_fail(solver) {
        // Its stress states scale with g and so does its strength: stable at `start`,
        // stable at every factor. (Relaxing at max_factor in one jump only measures how
        // far the loose surface particles settle, which the displacement criterion can
        // mistake for a failure.)
        return result(
            RunStatus::NoFailure,
            format!(
                "stable at the starting factor {} and gravity cannot fail it (no cohesion, no tensile strength): reported at analysis.max_factor = {}",
                analysis.start, analysis.max_factor
            ),
            Some(analysis.max_factor),
            None,
            levels,
            solver,
        );
    }
    let mut low = analysis.start;
    let mut low_state = solver.clone();
    let mut failed_state: Option<Solver> = None;
    let mut high = None;
    let mut f = (low + analysis.step).min(analysis.max_factor);
    while high.is_none() {
        let (lvl, verdict, diverged) = level(solver, kind, f, analysis, max_steps);
        levels.push(lvl);
        match verdict {
            Verdict::Stable => {
                low = f;
                low_state = solver.clone();
                if f >= analysis.max_factor {
                    return result(
                        RunStatus::NoFailure,
                        format!("stable up to analysis.max_factor = {}", analysis.max_factor),
                        Some(low),
                        None,
                        levels,
                        solver,
                    );
                }
                f = (f + analysis.step).min(analysis.max_factor);
            }
            Verdict::Failed => {
                high = Some(f);
                if diverged.is_none() {
                    failed_state = Some(solver.clone());
                }
            }
        }
    }
    let mut high = high.expect("bracketed");
    while high - low > analysis.tolerance {
        let mid = 0.5 * (low + high);
        *solver = low_state.clone();
        let (lvl, verdict, diverged) = level(solver, kind, mid, analysis, max_steps);
        levels.push(lvl);
        match verdict {
            Verdict::Stable => {
                low = mid;
                low_state = solver.clone();
            }
            Verdict::Failed => {
                high = mid;
                if diverged.is_none() {
                    failed_state = Some(solver.clone());
                }
            }
        }
    }
    // The snapshot shows the failure mechanism; a level that blew up is not worth
    // showing, so then the last stable state is kept.
    *solver = failed_state.unwrap_or(low_state);
    result(RunStatus::Ok, String::new(), Some(low), Some(high), levels, solver)
}
