//! The bracketing search shared by gravity increase and strength reduction.
//!
//! 1. Geostatic: relax elastically at F = start (its cost is reported apart), then relax
//!    again at F = start with plasticity/fracture on: the first level judged.
//! 2. Raise F by `step` until a level fails (or `max_factor` is reached: `no_failure`),
//!    each level starting from the last stable state, scaled to the new factor
//!    (`analysis.level_start: scaled`, `stability::start`) or as it is (`previous`).
//!    A level whose relaxation diverges (the violent collapse of a failing slope can
//!    collapse the time step) counts as failed; only a diverging geostatic or first
//!    level makes the run `diverged`.
//! 3. Bisect [sf_low, sf_high], restarting every trial from the last stable state, until
//!    sf_high − sf_low ≤ `tolerance`. SF = sf_low, the last stable factor (Eq. 13).
//!
//! Under `analysis.elastic_levels: skipped` (the default; gravity increase with the
//! scaled start) a level that the last stable state reaches by scaling alone, with
//! nothing that has a strength of its own giving way (`solver::reach`), is recorded as
//! stable without relaxing (`stop_reason` `elastic`): its state *is* the scaled one.
//! The next level relaxed starts from the last relaxed state, scaled.
//!
//! A material that raising gravity cannot fail (elastic; or purely frictional, c = 0 and
//! no tensile strength, whose stress states scale with g) is reported `no_failure`
//! (sf = `max_factor`) as soon as the first level is stable, without stepping there.

use super::failure::{self, StopReason, Verdict};
use super::progress::{Balance, LevelObserver, SearchProgress, Tracker, Watch};
use super::settings::{Analysis, ElasticLevels, LevelStart, Mechanism};
use super::start;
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
    /// Factor of the state the level started from (the last stable level; for the first
    /// level, the elastic geostatic state at the same factor).
    pub start_factor: f64,
    pub steps: u64,
    pub converged: bool,
    pub stable: bool,
    /// Why the relaxation stopped.
    pub stop_reason: StopReason,
    /// Unbalanced-force ratio at the level's start (after the scaled start, if any) and
    /// at its end.
    pub start_unbalanced_force_ratio: f64,
    pub unbalanced_force_ratio: f64,
    /// The same at the level's end with every velocity set to zero
    /// (`Solver::unbalanced_force_at_rest`): how far from a static equilibrium a
    /// converged level is, the artificial viscosity's share taken out; averaged over
    /// the kernel (the load-carrying field) and per particle (zero-energy modes too).
    pub unbalanced_force_ratio_at_rest: f64,
    pub unbalanced_force_ratio_at_rest_particles: f64,
    /// Largest non-elastic crest displacement δ during the level (m, `failure`).
    pub crest_inelastic: f64,
    /// Largest inelastic displacement that 1% of the body's mass exceeded during the
    /// level (m, `failure::mass_quantile`): where the body moves, crest or not.
    pub mechanism_inelastic: f64,
    pub monitor_dx: Vec<f64>,
    pub monitor_dy: Vec<f64>,
    pub kinetic_energy: f64,
    /// The damping coefficient c at the level's end (1/s; adaptive: 2ω̂, the Rayleigh
    /// estimate of the lowest frequency); 0 for a level not relaxed.
    pub damping_coefficient: f64,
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

fn factor_of(solver: &Solver, kind: FactorKind) -> f64 {
    match kind {
        FactorKind::Gravity => solver.model.gravity_factor,
        FactorKind::Strength => solver.model.strength_factor,
    }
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

/// What every level is judged against.
struct Criterion {
    kind: FactorKind,
    /// Crest displacement of the elastic geostatic state and its gravity factor; `None`
    /// during the geostatic relaxation itself (nothing is judged then).
    elastic: Option<([f64; 2], f64)>,
    /// Every particle's displacement in that state (empty before it).
    elastic_field: Vec<[f64; 2]>,
    /// Whether the mechanism measure fails a level too (`analysis.mechanism`).
    judge_mechanism: bool,
    /// d and c of `failure`, in metres.
    threshold: f64,
    creep: f64,
    /// `analysis.creep_window` (s): how long a judged level may run without converging.
    window: Option<f64>,
    scaled_start: bool,
    /// Whether levels that the state reaches by scaling are skipped (`elastic_level`).
    skip_elastic: bool,
    max_steps: u64,
}

impl Criterion {
    /// u_el at the solver's current gravity factor.
    fn reference(&self, solver: &Solver) -> Option<[f64; 2]> {
        let (u, f0) = self.elastic?;
        let r = solver.model.gravity_factor / f0;
        Some([u[0] * r, u[1] * r])
    }

    /// The mechanism measure of the solver's state against the elastic field at its
    /// gravity factor (`failure::mass_quantile`); 0 before the geostatic state exists.
    fn mechanism(&self, solver: &Solver) -> f64 {
        let Some((_, f0)) = self.elastic else { return 0.0 };
        if self.elastic_field.is_empty() {
            return 0.0;
        }
        let r = solver.model.gravity_factor / f0;
        let p = &solver.model.particles;
        let debris = solver.debris();
        let samples = (0..p.len())
            .filter(|&i| p.kind[i] == Kind::Solid && !debris[i])
            .map(|i| {
                let u = [p.x[i] - p.x_ref[i], p.y[i] - p.y_ref[i]];
                let e = self.elastic_field[i];
                (failure::inelastic(u, [e[0] * r, e[1] * r]), p.mass[i])
            })
            .collect();
        failure::mass_quantile(samples, failure::MECHANISM_FRACTION)
    }
}

/// Starts from the solver's current state (scaled to f where that applies), relaxes at
/// factor f and judges the level.
fn level(solver: &mut Solver, f: f64, c: &Criterion, t: &Tracker) -> (Level, Verdict, Option<String>) {
    let started = Instant::now();
    let judged = c.elastic.is_some();
    if judged {
        t.next_level();
    }
    let start_factor = factor_of(solver, c.kind);
    let has_monitor = !solver.model.monitors.is_empty();
    let crest = 0;
    let raw =
        |s: &Solver, u_el: Option<[f64; 2]>| u_el.map_or(0.0, |u| failure::inelastic(s.monitor_displacement(crest), u));
    let before = raw(solver, if has_monitor { c.reference(solver) } else { None });
    let mechanism_before = c.mechanism(solver);
    if c.scaled_start && c.kind == FactorKind::Gravity && c.elastic.is_some() && start_factor > 0.0 {
        start::scale_state(solver, f / start_factor);
    }
    set_factor(solver, c.kind, f);
    // Forces under the new factor (the first half kick must not use the old gravity).
    solver.state_changed();
    let start_ratio = solver.unbalanced_force_ratio();
    let step0 = solver.step;
    let reference = if has_monitor { c.reference(solver) } else { None };
    // What the scaled start itself did to the crest's inelastic displacement (it scales
    // the inelastic part by r too); not movement of this level (stability::failure).
    let jump = (raw(solver, reference) - before).max(0.0);
    let delta = |s: &Solver| (raw(s, reference) - jump).max(0.0);
    // The same for the mechanism measure; judged (`analysis.mechanism`), the level's δ
    // is the larger of the two.
    let mechanism_jump = (c.mechanism(solver) - mechanism_before).max(0.0);
    let mechanism = |s: &Solver| (c.mechanism(s) - mechanism_jump).max(0.0);
    let mut crest_inelastic: f64 = 0.0;
    let mut mechanism_inelastic: f64 = 0.0;
    let last_judged = std::cell::Cell::new(0.0);
    let mut trace = Vec::new();
    let mut runaway = false;
    // A judged level with a creep window ends when that much simulated time has passed,
    // sampled about 200 times over it (at the level's first time step) as a
    // `run.max_steps` relaxation is over its steps.
    let window = c.window.filter(|_| judged);
    let (t0, mut windowed) = (solver.time, false);
    let every = match window {
        Some(w) => ((w / solver.dt / 200.0) as u64).clamp(1, (c.max_steps / 200).max(1)),
        None => (c.max_steps / 200).max(1),
    };
    let outcome = relax::relax_while(
        solver,
        c.max_steps,
        every,
        |s| {
            let (d, m) = (delta(s), mechanism(s));
            crest_inelastic = crest_inelastic.max(d);
            mechanism_inelastic = mechanism_inelastic.max(m);
            let level_delta = if c.judge_mechanism { d.max(m) } else { d };
            trace.push(level_delta);
            last_judged.set(level_delta);
            t.report(f, (s.step - step0, s.step), (d, m, c.threshold), false, Some(Balance::of(s)));
        },
        // Past the collapse threshold the verdict is in: stop rather than follow the
        // collapse (which only costs time, and can collapse the time step as the debris
        // piles up).
        // Asked right after `on_output`, on the same state: its δ is read, not measured again.
        |s| {
            runaway = last_judged.get() > c.threshold;
            windowed = window.is_some_and(|w| s.time - t0 >= w);
            !runaway && !windowed
        },
    );
    let (verdict, stop_reason) = if outcome.divergence.is_some() {
        (Verdict::Failed, StopReason::Diverged)
    } else {
        let reason = if outcome.converged {
            StopReason::Converged
        } else if runaway {
            StopReason::Runaway
        } else if windowed {
            StopReason::CreepWindow
        } else {
            StopReason::MaxSteps
        };
        (failure::judge(outcome.converged, &trace, c.threshold, c.creep), reason)
    };
    if judged {
        t.judged(f, verdict == Verdict::Stable);
    }
    t.report(f, (solver.step - step0, solver.step), (crest_inelastic, mechanism_inelastic, c.threshold), true, None);
    let (tensile, shear) = crack_counts(solver);
    let at_rest = solver.unbalanced_force_at_rest();
    let n = solver.model.monitors.len();
    let disp: Vec<[f64; 2]> = (0..n).map(|k| solver.monitor_displacement(k)).collect();
    let lvl = Level {
        factor: f,
        start_factor,
        steps: solver.step - step0,
        converged: outcome.converged,
        stable: verdict == Verdict::Stable,
        stop_reason,
        start_unbalanced_force_ratio: start_ratio,
        unbalanced_force_ratio: outcome.ratio,
        unbalanced_force_ratio_at_rest: at_rest.field,
        unbalanced_force_ratio_at_rest_particles: at_rest.particles,
        crest_inelastic,
        mechanism_inelastic,
        monitor_dx: disp.iter().map(|d| d[0]).collect(),
        monitor_dy: disp.iter().map(|d| d[1]).collect(),
        kinetic_energy: solver.kinetic_energy(),
        damping_coefficient: solver.damping_coefficient(),
        cracks_tensile: tensile,
        cracks_shear: shear,
        wall_seconds: started.elapsed().as_secs_f64(),
    };
    t.level_end(solver, &lvl);
    (lvl, verdict, outcome.divergence.map(|d| d.message))
}

/// A skipped level's factor must stay this fraction below the reach of the state it is
/// scaled from (the state is only relaxed to the equilibrium tolerance).
const ELASTIC_MARGIN: f64 = 0.01;

/// How far the state the solver holds scales (`Solver::elastic_reach`), worked out once
/// per state: `reach` is cleared whenever the state changes.
fn reach_of(solver: &Solver, reach: &mut Option<f64>) -> f64 {
    *reach.get_or_insert_with(|| solver.elastic_reach())
}

/// Level f without relaxing, when the state the solver holds (at factor F) scaled by
/// f/F reaches no strength (`solver::reach`, with [`ELASTIC_MARGIN`]): its row, the state
/// left as it is (the next level relaxed is scaled from it). `None` when f must be
/// relaxed.
fn elastic_level(solver: &mut Solver, f: f64, c: &Criterion, t: &Tracker, reach: &mut Option<f64>) -> Option<Level> {
    let from = solver.model.gravity_factor;
    if !c.skip_elastic || from <= 0.0 || f < from || f * (1.0 + ELASTIC_MARGIN) > from * reach_of(solver, reach) {
        return None;
    }
    let started = Instant::now();
    let r = f / from;
    t.next_level();
    t.judged(f, true);
    let n = solver.model.monitors.len();
    let disp: Vec<[f64; 2]> = (0..n).map(|k| solver.monitor_displacement(k)).map(|d| [r * d[0], r * d[1]]).collect();
    // The inelastic displacement of the state scaled, as a relaxed level that did not
    // move would report it (its jump is the scaling's, `level`).
    let mechanism_inelastic = c.mechanism(solver);
    let crest_inelastic = match c.reference(solver) {
        Some(u_el) if n > 0 => failure::inelastic(solver.monitor_displacement(0), u_el),
        _ => 0.0,
    };
    let ratio = solver.unbalanced_force_ratio();
    let at_rest = solver.unbalanced_force_at_rest();
    let (tensile, shear) = crack_counts(solver);
    let lvl = Level {
        factor: f,
        start_factor: from,
        steps: 0,
        converged: true,
        stable: true,
        stop_reason: StopReason::Elastic,
        start_unbalanced_force_ratio: ratio,
        unbalanced_force_ratio: ratio,
        unbalanced_force_ratio_at_rest: at_rest.field,
        unbalanced_force_ratio_at_rest_particles: at_rest.particles,
        crest_inelastic,
        mechanism_inelastic,
        monitor_dx: disp.iter().map(|d| d[0]).collect(),
        monitor_dy: disp.iter().map(|d| d[1]).collect(),
        kinetic_energy: 0.0,
        damping_coefficient: 0.0,
        cracks_tensile: tensile,
        cracks_shear: shear,
        wall_seconds: started.elapsed().as_secs_f64(),
    };
    t.report(f, (0, solver.step), (crest_inelastic, mechanism_inelastic, c.threshold), true, None);
    if t.observes_levels() {
        let mut scaled = solver.clone();
        start::scale_state(&mut scaled, r);
        scaled.model.gravity_factor = f;
        scaled.state_changed();
        t.level_end(&scaled, &lvl);
    }
    Some(lvl)
}

/// The elastic geostatic state under the starting factor (level 0 of the search):
/// relaxed with the material limits off and `analysis.geostatic_damping`, which are then
/// put back; `criterion` learns the elastic crest displacement. Some(message) if the
/// relaxation diverged.
fn geostatic(solver: &mut Solver, analysis: &Analysis, criterion: &mut Criterion, tracker: &Tracker) -> Option<String> {
    // Geostatic: the in-situ stress under the starting factor, elastically (so that the
    // sudden application of gravity, whose dynamic overshoot would double the stress,
    // breaks nothing, and slips no joint: joints stick while the limits are off); then the
    // material limits are switched on and the same factor is the first level judged.
    // Kinetic damping (`analysis.geostatic_damping`) relaxes an elastic body about five
    // times faster than the adaptive damping, which overdamps its slow modes.
    solver.model.material_limits = false;
    let level_damping = std::mem::replace(&mut solver.model.damping, analysis.geostatic_damping);
    let level_tolerance = solver.model.equilibrium_tolerance;
    solver.model.equilibrium_tolerance = analysis.geostatic_tolerance.unwrap_or(level_tolerance);
    let (_, _, diverged) = level(solver, analysis.start, criterion, tracker);
    solver.model.damping = level_damping;
    solver.model.equilibrium_tolerance = level_tolerance;
    solver.model.material_limits = true;
    if !solver.model.monitors.is_empty() {
        criterion.elastic = Some((solver.monitor_displacement(0), solver.model.gravity_factor));
        let p = &solver.model.particles;
        criterion.elastic_field = (0..p.len()).map(|i| [p.x[i] - p.x_ref[i], p.y[i] - p.y_ref[i]]).collect();
    }
    diverged
}

/// The state a search's first judged level starts from: the elastic geostatic
/// relaxation alone, with the limits then on (`iksph bench --slope --relaxed` times the
/// steps after it). Err(message) if it diverged.
pub fn relax_geostatic(solver: &mut Solver, analysis: &Analysis, max_steps: u64) -> Result<(), String> {
    let mut criterion = Criterion {
        kind: FactorKind::Gravity,
        elastic: None,
        elastic_field: Vec::new(),
        judge_mechanism: false,
        threshold: f64::INFINITY,
        creep: f64::INFINITY,
        window: None,
        scaled_start: false,
        skip_elastic: false,
        max_steps,
    };
    let quiet = |_: &SearchProgress| {};
    let tracker = Tracker::observed(&quiet, None);
    geostatic(solver, analysis, &mut criterion, &tracker).map_or(Ok(()), Err)
}

/// Runs the search. On return `solver` holds the first failed state (the failure
/// mechanism) when there is one, else the last stable state.
///
/// `height` is the slope height H that scales the collapse and creep thresholds;
/// `watch` hears the progress (`stability::progress`) every few hundred steps.
pub fn search(
    solver: &mut Solver,
    kind: FactorKind,
    analysis: &Analysis,
    max_steps: u64,
    height: f64,
    watch: Watch,
) -> StabilityResult {
    search_observed(solver, kind, analysis, max_steps, height, watch, None)
}

/// `search`, with `on_level` shown the state at the end of every level.
pub fn search_observed(
    solver: &mut Solver,
    kind: FactorKind,
    analysis: &Analysis,
    max_steps: u64,
    height: f64,
    watch: Watch,
    on_level: Option<LevelObserver>,
) -> StabilityResult {
    let started = Instant::now();
    let tracker = Tracker::observed(watch, on_level);
    let mut criterion = Criterion {
        kind,
        elastic: None,
        elastic_field: Vec::new(),
        judge_mechanism: analysis.mechanism == Mechanism::Judged,
        threshold: analysis.collapse_displacement * height,
        creep: analysis.creep_displacement * height,
        window: analysis.creep_window,
        scaled_start: analysis.level_start == LevelStart::Scaled,
        skip_elastic: kind == FactorKind::Gravity
            && analysis.level_start == LevelStart::Scaled
            && analysis.elastic_levels == ElasticLevels::Skipped,
        max_steps,
    };
    let diverged = geostatic(solver, analysis, &mut criterion, &tracker);
    let geostatic_steps = solver.step;
    let geostatic_seconds = started.elapsed().as_secs_f64();
    // How far the state the solver holds scales; cleared whenever that state changes.
    let mut reach = None;
    let (first, verdict, diverged_first) = match diverged {
        Some(d) => (None, Verdict::Failed, Some(d)),
        None => match elastic_level(solver, analysis.start, &criterion, &tracker, &mut reach) {
            Some(l) => (Some(l), Verdict::Stable, None),
            None => {
                reach = None;
                let (l, v, d) = level(solver, analysis.start, &criterion, &tracker);
                (Some(l), v, d)
            }
        },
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
            format!(
                "the slope is not stable at the starting factor {}{}",
                analysis.start,
                super::diagnose::sliding_fissure(solver, criterion.threshold)
                    .map_or(String::new(), |why| format!(": {why}"))
            ),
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
        let (lvl, verdict, diverged) = match elastic_level(solver, f, &criterion, &tracker, &mut reach) {
            // The solver keeps the state it is scaled from, which stays `low_state`.
            Some(lvl) => (lvl, Verdict::Stable, None),
            None => {
                reach = None;
                level(solver, f, &criterion, &tracker)
            }
        };
        let relaxed = lvl.stop_reason != StopReason::Elastic;
        levels.push(lvl);
        match verdict {
            Verdict::Stable => {
                low = f;
                if relaxed {
                    low_state = solver.clone();
                }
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
        go_back(solver, low_state.clone());
        reach = None;
        let (lvl, verdict, diverged) = match elastic_level(solver, mid, &criterion, &tracker, &mut reach) {
            Some(lvl) => (lvl, Verdict::Stable, None),
            None => level(solver, mid, &criterion, &tracker),
        };
        let relaxed = lvl.stop_reason != StopReason::Elastic;
        levels.push(lvl);
        match verdict {
            Verdict::Stable => {
                low = mid;
                if relaxed {
                    low_state = solver.clone();
                }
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
    go_back(solver, failed_state.unwrap_or(low_state));
    result(RunStatus::Ok, String::new(), Some(low), Some(high), levels, solver)
}

/// Goes back to an earlier `state` (a stable one, or the failed level kept for the
/// pictures) but keeps the cost counters running: the pair visits, neighbour builds and
/// nonlocal averages count what the run computed, failed levels included (like
/// `RunResult::steps_run`; the step counter itself goes back with the state).
fn go_back(solver: &mut Solver, state: Solver) {
    let (visits, builds, averages) = (solver.pair_visits, solver.nl.builds, solver.averages_formed);
    *solver = state;
    solver.pair_visits = visits;
    solver.nl.builds = builds;
    solver.averages_formed = averages;
}
