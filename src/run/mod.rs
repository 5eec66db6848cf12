//! One run: a validated study → scene → model → solver → result.
//!
//! A run never panics on bad physics: divergence or non-convergence ends it with a
//! status and a message, and whatever it computed up to then is kept.

pub mod bench;
pub mod figures;
pub mod tables;
pub mod vtk;

use crate::scene::{self, Body};
use crate::solver::relax::{self, RunOutcome};
use crate::solver::{History, RunStatus, Solver};
use crate::stability::{self, FactorKind, LevelObserver, StabilityResult, Watch};
use crate::study::schema::{AnalysisMethod, Scene, Study, Until};
use serde_json::{Map, Value, json};
use std::time::Instant;

/// Everything a run produced.
pub struct RunResult {
    pub outcome: RunOutcome,
    pub solver: Solver,
    pub history: History,
    pub body: Body,
    pub figures: Map<String, Value>,
    /// The stability analysis, when the study asks for one.
    pub stability: Option<StabilityResult>,
    pub wall_seconds: f64,
}

impl RunResult {
    /// The run's status: the stability analysis's (`ok`, `no_failure`,
    /// `unstable_at_start`, `diverged`) when there is one, else the solver's.
    pub fn status(&self) -> RunStatus {
        match &self.stability {
            Some(s) => s.status,
            None => self.outcome.status(),
        }
    }

    /// What the run says of itself: a stability run explains itself (e.g. "stable up to
    /// max_factor", or which fissure slid at the start); otherwise the solver does.
    pub fn message(&self) -> String {
        self.stability
            .as_ref()
            .map(|s| s.message.clone())
            .filter(|m| !m.is_empty())
            .unwrap_or_else(|| self.outcome.message())
    }

    /// Every step the run computed: for a stability run the geostatic relaxation and every
    /// level, the failed ones included (`steps` is the final state's step counter, and a
    /// search goes back to the last stable state after a failed level, so it leaves
    /// most of them out: 74,130 against 109,360 for the vertical cut at 40 per height).
    pub fn steps_run(&self) -> u64 {
        match &self.stability {
            Some(r) => r.geostatic_steps + r.levels.iter().map(|l| l.steps).sum::<u64>(),
            None => self.solver.step,
        }
    }

    /// The summary.json document.
    pub fn summary(&self, study: &Study) -> Value {
        let s = &self.solver;
        let p = &s.model.particles;
        let counts = match &self.stability {
            Some(r) => (
                r.cracks_tensile,
                r.cracks_shear,
                p.state.iter().filter(|&&x| x == crate::sph::State::Fissure).count() as u64,
            ),
            None => crack_counts(p),
        };
        json!({
            "name": study.name,
            "status": self.status(),
            "message": self.message(),
            "scene": study.scene.kind_name(),
            "n_particles": p.len(),
            "n_solid": p.count(crate::sph::Kind::Solid),
            "n_wall": p.count(crate::sph::Kind::Wall),
            "steps": s.step,
            "steps_run": self.steps_run(),
            "simulated_time": s.time,
            "last_dt": s.dt,
            "wall_seconds": self.wall_seconds,
            "pair_visits": s.pair_visits,
            "neighbour_builds": s.nl.builds,
            // Nonlocal averages formed (`fracture.nonlocal_length`): the failure bound's
            // work, counted over every step run.
            "averages_formed": s.averages_formed,
            "active_effects": s.effects.names(&s.model),
            "figures": self.figures,
            "sf": self.stability.as_ref().and_then(|s| s.sf),
            "sf_low": self.stability.as_ref().and_then(|s| s.sf_low),
            "sf_high": self.stability.as_ref().and_then(|s| s.sf_high),
            "geostatic_steps": self.stability.as_ref().map(|s| s.geostatic_steps),
            "geostatic_seconds": self.stability.as_ref().map(|s| s.geostatic_seconds),
            // The elastic geostatic step is damped apart (`analysis.geostatic_damping`);
            // `active_effects` names the levels' damping.
            "geostatic_damping": self
                .stability
                .as_ref()
                .and(study.analysis.as_ref())
                .and_then(|a| crate::physics::damping::effect_name(a.geostatic_damping)),
            "cracks_tensile": counts.0,
            "cracks_shear": counts.1,
            "cracks_total": counts.0 + counts.1,
            "fissure_particles": counts.2,
        })
    }
}

/// (tensile, shear, fissure) particle counts.
pub fn crack_counts(p: &crate::sph::Particles) -> (u64, u64, u64) {
    use crate::sph::State;
    let mut c = (0, 0, 0);
    for s in &p.state {
        match s {
            State::Tensile => c.0 += 1,
            State::Shear => c.1 += 1,
            State::Fissure => c.2 += 1,
            State::Intact => {}
        }
    }
    c
}

/// Runs one study (which must have passed validation).
pub fn execute(study: &Study, seed: u64) -> anyhow::Result<RunResult> {
    execute_watched(study, seed, &|_| {})
}

/// [`execute`], telling `watch` how a stability search is going while it runs.
pub fn execute_watched(study: &Study, seed: u64, watch: Watch) -> anyhow::Result<RunResult> {
    execute_observed(study, seed, watch, Observers::default())
}

/// Sees a dynamic run's state at every history row (`run.output_every`).
pub type RowObserver<'a> = &'a (dyn Fn(&Solver) + Sync);

/// What a caller sees of a run's states while it runs (`vtk::Series`): the end of every
/// level of a stability search, and every history row of a run without one.
#[derive(Clone, Copy, Default)]
pub struct Observers<'a> {
    pub level: Option<LevelObserver<'a>>,
    pub row: Option<RowObserver<'a>>,
}

impl Observers<'_> {
    fn row(&self, solver: &Solver) {
        if let Some(row) = self.row {
            row(solver)
        }
    }
}

/// [`execute_watched`], showing `observers` the run's states as it goes.
pub fn execute_observed(study: &Study, seed: u64, watch: Watch, observers: Observers) -> anyhow::Result<RunResult> {
    let started = Instant::now();
    let scene = scene::build(study, seed)?;
    let body = scene.body;
    let mut solver = Solver::new(scene.model);
    let mut history = History::default();
    let every = study.run.output_every;
    let analysis = study.analysis.as_ref().filter(|a| a.method != AnalysisMethod::None);
    let mut stab = None;
    let outcome = match (analysis, study.run.until) {
        (Some(a), _) => {
            let kind =
                if a.method == AnalysisMethod::GravityIncrease { FactorKind::Gravity } else { FactorKind::Strength };
            // H for the collapse threshold: the slope's height, else the body's.
            let height = match &study.scene {
                Scene::Slope(s) => s.height.unwrap_or(body.height()),
                _ => body.height(),
            };
            let r =
                stability::search_observed(&mut solver, kind, a, study.run.max_steps, height, watch, observers.level);
            let outcome = match r.status {
                RunStatus::Diverged => RunOutcome::Diverged(crate::solver::checks::Divergence {
                    step: solver.step,
                    time: solver.time,
                    message: r.message.clone(),
                }),
                _ => RunOutcome::Ok,
            };
            stab = Some(r);
            outcome
        }
        (None, _) if matches!(study.scene, Scene::Specimen(_)) => {
            let Scene::Specimen(sp) = &study.scene else { unreachable!() };
            let mut peak = 0.0f64;
            relax::run_until_while(&mut solver, sp.max_strain / sp.strain_rate, study.run.max_steps, every, |s| {
                let row = figures::row(study, s);
                relax::record(s, &mut history, &row);
                observers.row(s);
                let get = |name: &str| row.iter().find(|(n, _)| *n == name).map_or(0.0, |r| r.1);
                let stress = crate::scene::specimen::load_sign(sp) * get("axial_stress");
                peak = peak.max(stress);
                // Only a broken specimen has failed: early load oscillations do not count.
                let broken = get("cracks_tensile") + get("cracks_shear") > 0.0;
                !(sp.stop_below > 0.0 && broken && stress < sp.stop_below * peak)
            })
        }
        (None, Until::Equilibrium) => {
            relax::record(&solver, &mut history, &figures::row(study, &solver));
            observers.row(&solver);
            let r = relax::relax(&mut solver, study.run.max_steps, every, |s| {
                relax::record(s, &mut history, &figures::row(study, s));
                observers.row(s);
            });
            match (r.converged, r.divergence) {
                (_, Some(d)) => RunOutcome::Diverged(d),
                (true, None) => RunOutcome::Ok,
                (false, None) => RunOutcome::NotConverged {
                    message: format!(
                        "no equilibrium after run.max_steps = {} steps: unbalanced-force ratio {:.3e} > numerics.equilibrium_tolerance = {:.1e}",
                        r.steps, r.ratio, solver.model.equilibrium_tolerance
                    ),
                },
            }
        }
        (None, Until::EndTime(t)) if matches!(study.scene, Scene::Plate(_)) => {
            // An elastic plate that tears apart is the tensile instability (Swegle et
            // al. 1995), not a result: watched at every history row, it ends the run
            // `diverged`, naming where and when.
            let bonds = figures::LatticeBonds::of(&solver);
            let mut torn = None;
            let outcome = relax::run_until_while(&mut solver, t, study.run.max_steps, every, |s| {
                relax::record(s, &mut history, &figures::row(study, s));
                observers.row(s);
                let (stretch, i, j) = bonds.most_stretched(s);
                if stretch >= figures::INTACT_STRETCH {
                    torn = Some(tensile_instability(s, stretch, (i, j)));
                }
                torn.is_none()
            });
            torn.map_or(outcome, RunOutcome::Diverged)
        }
        (None, Until::EndTime(t)) => relax::run_until(&mut solver, t, study.run.max_steps, every, |s| {
            relax::record(s, &mut history, &figures::row(study, s));
            observers.row(s);
        }),
    };
    let mut figures = figures::compute(study, &solver, &history, &body);
    if let Some(r) = &stab {
        figures::stability(r, study, &solver, &body, &mut figures);
    }
    Ok(RunResult {
        outcome,
        solver,
        history,
        body,
        figures,
        stability: stab,
        wall_seconds: started.elapsed().as_secs_f64(),
    })
}

/// What a torn elastic body reports: the step, the bond and its stretch.
fn tensile_instability(s: &Solver, stretch: f64, (i, j): (usize, usize)) -> crate::solver::checks::Divergence {
    let p = &s.model.particles;
    crate::solver::checks::Divergence {
        step: s.step,
        time: s.time,
        message: format!(
            "step {} (t = {:.6e} s): tensile instability: the lattice bond of particles {i} and {j} (at ({:.4}, {:.4}) and ({:.4}, {:.4})) is stretched {stretch:.2}× (intact below {}); the elastic body is tearing apart numerically, which numerics.artificial_stress (Gray et al. 2001) suppresses",
            s.step,
            s.time,
            p.x_ref[i],
            p.y_ref[i],
            p.x_ref[j],
            p.y_ref[j],
            figures::INTACT_STRETCH
        ),
    }
}
