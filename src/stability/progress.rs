//! What a stability search reports while it runs, for a progress display (the search
//! itself prints nothing: lower layers know no terminal).

use super::search::Level;
use crate::solver::Solver;
use crate::sph::Kind;
use std::cell::Cell;

/// Why a level has not ended yet: how far the body is from the equilibrium test
/// (`solver::relax`: both figures must fall below 1) and where it moves fastest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Balance {
    /// Unbalanced-force ratio over `numerics.equilibrium_tolerance`.
    pub forces: f64,
    /// Kinetic over strain energy of the body, over the same tolerance.
    pub motion: f64,
    /// The fastest particle of the body (debris left out): position (m) and speed (m/s).
    pub fastest: ([f64; 2], f64),
    /// The damping coefficient (1/s; adaptive: 2ω̂, which falls to its floor when a
    /// mechanism without stiffness carries the level's displacement).
    pub damping: f64,
}

impl Balance {
    /// The solver's body now, against its own tolerance.
    pub fn of(solver: &Solver) -> Balance {
        let tol = solver.model.equilibrium_tolerance;
        let p = &solver.model.particles;
        let debris = solver.debris();
        let mut fastest = ([0.0; 2], 0.0);
        for i in (0..p.len()).filter(|&i| p.kind[i] == Kind::Solid && !debris[i]) {
            let speed = p.vx[i].hypot(p.vy[i]);
            // Strictly faster: the first of equals (lowest index) is the one named.
            if speed > fastest.1 {
                fastest = ([p.x[i], p.y[i]], speed);
            }
        }
        let energy = solver.strain_energy();
        let motion = if energy > 0.0 { solver.body_kinetic_energy() / energy } else { 0.0 };
        Balance {
            forces: solver.unbalanced_force_ratio() / tol,
            motion: motion / tol,
            fastest,
            damping: solver.damping_coefficient(),
        }
    }

    fn describe(&self) -> String {
        let ([x, y], v) = self.fastest;
        let speed = if v >= 0.1 { format!("{v:.2} m/s") } else { format!("{:.2} cm/s", 100.0 * v) };
        format!(
            "forces at {} and motion at {} the tolerance, fastest {speed} at ({x:.0}, {y:.0}) m, damping {:.3}/s",
            times(self.forces),
            times(self.motion),
            self.damping
        )
    }
}

/// 2.3×, 0.41×, 120×, < 0.01×.
fn times(r: f64) -> String {
    if r < 0.01 {
        "< 0.01×".to_string()
    } else if r >= 10.0 {
        format!("{r:.0}×")
    } else if r >= 1.0 {
        format!("{r:.1}×")
    } else {
        format!("{r:.2}×")
    }
}

/// The state of a running search: sent every few hundred steps of a level and when a
/// level ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchProgress {
    /// Levels judged so far, this one included (0: the elastic geostatic relaxation).
    pub level: usize,
    /// The level's factor.
    pub factor: f64,
    /// Steps of this level so far, and of the whole run.
    pub level_steps: u64,
    pub steps: u64,
    /// The crest's non-elastic displacement and the collapse threshold it is judged
    /// against (m); both 0 without a crest monitor.
    pub crest_inelastic: f64,
    pub threshold: f64,
    /// The mechanism measure (`failure::mass_quantile`), against the same threshold.
    pub mechanism_inelastic: f64,
    /// The highest stable and the lowest failed factor so far.
    pub stable: Option<f64>,
    pub failed: Option<f64>,
    /// The level has ended (and its verdict is in `stable` / `failed`).
    pub level_done: bool,
    /// While the level runs: how far from equilibrium it is and where it moves.
    pub balance: Option<Balance>,
}

impl SearchProgress {
    /// One line, e.g. `level 4, F = 2.250: 1200 steps, crest at 12% and mechanism at 20% of
    /// collapse; SF in [2, 2.5)`.
    pub fn describe(&self) -> String {
        let mut s = match self.level {
            0 => format!("geostatic, F = {:.3}: {} steps", self.factor, self.level_steps),
            n => format!("level {n}, F = {:.3}: {} steps", self.factor, self.level_steps),
        };
        if self.threshold > 0.0 && self.level > 0 {
            let pct = 100.0 * self.crest_inelastic / self.threshold;
            let digits = if pct < 10.0 { 1 } else { 0 };
            let m = 100.0 * self.mechanism_inelastic / self.threshold;
            let m_digits = if m < 10.0 { 1 } else { 0 };
            s += &format!(", crest at {pct:.digits$}% and mechanism at {m:.m_digits$}% of collapse");
        }
        if self.level_done {
            s += ", done";
        } else if let Some(b) = &self.balance {
            s += &format!(" ({})", b.describe());
        }
        match (self.stable, self.failed) {
            (Some(lo), Some(hi)) => s += &format!("; SF in [{lo}, {hi})"),
            (Some(lo), None) => s += &format!("; SF ≥ {lo}"),
            (None, Some(hi)) => s += &format!("; SF < {hi}"),
            (None, None) => {}
        }
        s
    }
}

/// Where a search sends its progress.
pub type Watch<'a> = &'a (dyn Fn(&SearchProgress) + Sync);

/// What hears the state at the end of every level (the geostatic relaxation first),
/// e.g. a ParaView series (`run::vtk::Series`); the search's own result is unchanged.
pub type LevelObserver<'a> = &'a (dyn Fn(&Solver, &Level) + Sync);

/// The search's side of the reporting: level count and bracket so far.
pub(super) struct Tracker<'a> {
    watch: Watch<'a>,
    on_level: Option<LevelObserver<'a>>,
    level: Cell<usize>,
    stable: Cell<Option<f64>>,
    failed: Cell<Option<f64>>,
}

impl<'a> Tracker<'a> {
    pub fn observed(watch: Watch<'a>, on_level: Option<LevelObserver<'a>>) -> Tracker<'a> {
        Tracker { watch, on_level, level: Cell::new(0), stable: Cell::new(None), failed: Cell::new(None) }
    }

    /// A level ended in this state.
    pub fn level_end(&self, solver: &Solver, level: &Level) {
        if let Some(f) = self.on_level {
            f(solver, level);
        }
    }

    /// Whether anyone is shown the levels' end states.
    pub fn observes_levels(&self) -> bool {
        self.on_level.is_some()
    }

    /// A judged level begins (the geostatic relaxation is level 0).
    pub fn next_level(&self) {
        self.level.set(self.level.get() + 1);
    }

    /// The level at factor f ended with this verdict.
    pub fn judged(&self, f: f64, stable: bool) {
        match stable {
            true => self.stable.set(Some(self.stable.get().map_or(f, |s| s.max(f)))),
            false => self.failed.set(Some(self.failed.get().map_or(f, |s| s.min(f)))),
        }
    }

    /// Sends the state of the level at factor `factor` (`balance` while it runs).
    pub fn report(
        &self,
        factor: f64,
        (level_steps, steps): (u64, u64),
        (crest, mechanism, threshold): (f64, f64, f64),
        done: bool,
        balance: Option<Balance>,
    ) {
        (self.watch)(&SearchProgress {
            level: self.level.get(),
            factor,
            level_steps,
            steps,
            crest_inelastic: crest,
            mechanism_inelastic: mechanism,
            threshold,
            stable: self.stable.get(),
            failed: self.failed.get(),
            level_done: done,
            balance,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    /// The bracket narrows as levels are judged, and the line says what a user needs:
    /// level, factor, steps, crest against the threshold, while a level runs how far it
    /// is from equilibrium and where it moves, the bracket.
    #[test]
    fn tracker_reports_level_and_bracket() {
        let seen = Mutex::new(Vec::new());
        let watch = |p: &SearchProgress| seen.lock().unwrap().push(*p);
        let t = Tracker::observed(&watch, None);
        let moving = Balance { forces: 23.4, motion: 0.412, fastest: ([165.2, 204.7], 0.0123), damping: 0.00979 };
        t.report(1.0, (500, 500), (0.0, 0.0, 0.0), true, None);
        t.next_level();
        t.judged(1.0, true);
        t.next_level();
        t.report(1.5, (300, 1800), (0.004, 0.02, 0.16), false, Some(moving));
        t.judged(1.5, false);
        t.report(1.5, (900, 2400), (0.2, 0.24, 0.16), true, None);
        t.next_level();
        t.judged(1.25, true);
        t.report(1.25, (700, 3100), (0.002, 0.0, 0.16), true, None);
        let seen = seen.into_inner().unwrap();
        assert_eq!(seen[0].describe(), "geostatic, F = 1.000: 500 steps, done");
        assert_eq!(
            seen[1].describe(),
            "level 2, F = 1.500: 300 steps, crest at 2.5% and mechanism at 12% of collapse (forces at 23× and motion at 0.41× \
             the tolerance, fastest 1.23 cm/s at (165, 205) m, damping 0.010/s); SF ≥ 1"
        );
        assert_eq!(
            seen[2].describe(),
            "level 2, F = 1.500: 900 steps, crest at 125% and mechanism at 150% of collapse, done; SF in [1, 1.5)"
        );
        assert_eq!((seen[3].stable, seen[3].failed, seen[3].level), (Some(1.25), Some(1.5), 3));
    }
}
