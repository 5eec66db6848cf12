//! Driving a solver: relax to equilibrium (quasi-static) or run to an end time
//! (dynamic), recording history rows.

use super::checks::Divergence;
use super::{History, RunStatus, Solver};

/// How a relaxation ended.
#[derive(Debug, Clone, PartialEq)]
pub struct RelaxOutcome {
    pub converged: bool,
    pub steps: u64,
    /// Unbalanced-force ratio at the end.
    pub ratio: f64,
    pub divergence: Option<Divergence>,
}

/// How a whole run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum RunOutcome {
    Ok,
    NotConverged { message: String },
    Diverged(Divergence),
}

impl RunOutcome {
    pub fn status(&self) -> RunStatus {
        match self {
            RunOutcome::Ok => RunStatus::Ok,
            RunOutcome::NotConverged { .. } => RunStatus::NotConverged,
            RunOutcome::Diverged(_) => RunStatus::Diverged,
        }
    }

    pub fn message(&self) -> String {
        match self {
            RunOutcome::Ok => String::new(),
            RunOutcome::NotConverged { message } => message.clone(),
            RunOutcome::Diverged(d) => d.message.clone(),
        }
    }
}

/// Equilibrium is checked every this many steps (the check costs two reductions).
const CHECK_EVERY: u64 = 10;

/// Records the standard history row: time, kinetic energy, and each monitor's
/// displacement as `<name>_dx`, `<name>_dy`.
pub fn record(solver: &Solver, history: &mut History, extra: &[(&str, f64)]) {
    let mut names: Vec<(String, f64)> = vec![
        ("time".into(), solver.time),
        ("kinetic_energy".into(), solver.kinetic_energy()),
        ("unbalanced_force_ratio".into(), solver.unbalanced_force_ratio()),
        ("damping_coefficient".into(), solver.damping_coefficient()),
    ];
    for (k, m) in solver.model.monitors.iter().enumerate() {
        let d = solver.monitor_displacement(k);
        names.push((format!("{}_dx", m.name), d[0]));
        names.push((format!("{}_dy", m.name), d[1]));
    }
    for (n, v) in extra {
        names.push((n.to_string(), *v));
    }
    let row: Vec<(&str, f64)> = names.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    history.record(solver.step, &row);
}

/// Steps with damping until equilibrium, or `max_steps` have passed. Equilibrium: the
/// unbalanced-force ratio (RMS net acceleration / g) is below the model's tolerance and
/// so is the ratio of kinetic to strain energy, both over the body (debris in free
/// flight left out, `Solver::debris`). `on_output` is called every `output_every`
/// steps (history rows, progress).
pub fn relax(solver: &mut Solver, max_steps: u64, output_every: u64, on_output: impl FnMut(&Solver)) -> RelaxOutcome {
    relax_while(solver, max_steps, output_every, on_output, |_| true)
}

/// [`relax`] that also stops (not converged) as soon as `keep_going` says so; it is
/// asked every `output_every` steps.
pub fn relax_while(
    solver: &mut Solver,
    max_steps: u64,
    output_every: u64,
    mut on_output: impl FnMut(&Solver),
    mut keep_going: impl FnMut(&Solver) -> bool,
) -> RelaxOutcome {
    solver.begin_relaxation();
    let tol = solver.model.equilibrium_tolerance;
    let mut ratio = solver.unbalanced_force_ratio();
    for k in 1..=max_steps {
        if let Err(d) = solver.advance() {
            return RelaxOutcome { converged: false, steps: k, ratio, divergence: Some(d) };
        }
        if k % output_every == 0 {
            on_output(solver);
            if !keep_going(solver) {
                return RelaxOutcome { converged: false, steps: k, ratio, divergence: None };
            }
        }
        if k % CHECK_EVERY == 0 {
            ratio = solver.unbalanced_force_ratio();
            // Both the forces and the motion must have died out: under adaptive damping a
            // creeping plastic body has a small damping coefficient and so a small
            // unbalanced force while it still moves.
            if ratio < tol && solver.body_kinetic_energy() < tol * solver.strain_energy() && at_rest(solver, &mut ratio)
            {
                on_output(solver);
                return RelaxOutcome { converged: true, steps: k, ratio, divergence: None };
            }
        }
    }
    RelaxOutcome { converged: false, steps: max_steps, ratio, divergence: None }
}

/// Under `numerics.equilibrium_at_rest`, whether the forces at rest are balanced too,
/// kernel-averaged so that the zero-energy modes do not count
/// (`Solver::unbalanced_force_at_rest`; `ratio` then becomes that figure); always true
/// without it.
fn at_rest(solver: &mut Solver, ratio: &mut f64) -> bool {
    if !solver.model.equilibrium_at_rest {
        return true;
    }
    *ratio = solver.unbalanced_force_at_rest().field;
    *ratio < solver.model.equilibrium_tolerance
}

/// Steps until `end_time` (dynamic; no quasi-static damping).
pub fn run_until(
    solver: &mut Solver,
    end_time: f64,
    max_steps: u64,
    output_every: u64,
    mut on_output: impl FnMut(&Solver),
) -> RunOutcome {
    run_until_while(solver, end_time, max_steps, output_every, |s| {
        on_output(s);
        true
    })
}

/// Like [`run_until`], but `on_output` may end the run early (`false`), which is `Ok`.
pub fn run_until_while(
    solver: &mut Solver,
    end_time: f64,
    max_steps: u64,
    output_every: u64,
    mut on_output: impl FnMut(&Solver) -> bool,
) -> RunOutcome {
    solver.end_relaxation();
    if !on_output(solver) {
        return RunOutcome::Ok;
    }
    let mut k = 0;
    while solver.time < end_time {
        if k >= max_steps {
            return RunOutcome::NotConverged {
                message: format!(
                    "reached run.max_steps = {max_steps} at t = {:.4e} s before end_time = {end_time} s",
                    solver.time
                ),
            };
        }
        if let Err(d) = solver.advance() {
            return RunOutcome::Diverged(d);
        }
        k += 1;
        if k % output_every == 0 && !on_output(solver) {
            return RunOutcome::Ok;
        }
    }
    RunOutcome::Ok
}
