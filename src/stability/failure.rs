//! When has a level failed? (Sec. 2.6, Fig. 3: "the displacement of the monitoring point
//! at the crest increases rapidly".)
//!
//! **What is measured.** The crest monitor's *non-elastic* displacement
//! δ(t) = |u(t) − u_el(F)|, where u_el(F) = u_geo·F/F_geo is the crest displacement of
//! the elastic geostatic state (relaxed at F_geo = `analysis.start` before plasticity or
//! fracture act) scaled to the level's gravity factor: the exact elastic answer under
//! gravity F·g, and a *fixed* reference that does not depend on how the level was
//! reached. (Under strength reduction gravity stays at 1, so u_el = u_geo.) δ is sampled
//! during the relaxation (`trace`, about 200 samples over `run.max_steps`).
//!
//! **Less the scaled start's own jump.** A level that starts from the last stable state
//! scaled by r = F_new/F_old (`stability::start`) scales that state's inelastic
//! displacement δ₀ by r as well, so δ jumps by up to (r − 1)·δ₀ before the level has
//! moved at all. That jump is subtracted from the level's δ: the quickstart's level at
//! F = 2 began at δ = 0.39 m from a stable 0.29 m at F = 1.5 and was called `runaway`
//! against 0.02·H = 0.4 m after 20 steps, while the crest was coming to rest.
//!
//! **Verdict.** With d = `analysis.collapse_displacement`·H and c =
//! `analysis.creep_displacement`·H (H the slope height), and the increments Δ₄ (last
//! quarter of the samples) and Δ₃ (the quarter before), a level has **failed** when
//!
//! 1. δ exceeded d during the level, *whether or not the relaxation converged* (SPH
//!    follows large deformation: a collapsing slope slumps into a flatter heap that is
//!    in equilibrium again; the relaxation stops as soon as δ > d, `runaway`); or
//! 2. the relaxation did not converge within `run.max_steps` (or within
//!    `analysis.creep_window` of simulated time, where a study sets one) and the crest
//!    is still moving without slowing down: Δ₄ > c and Δ₄ ≥ 0.9·Δ₃ (Griffiths & Lane
//!    1999: non-convergence with growing displacement);
//!
//! and it diverged (`stability::search`). Otherwise it is **stable**.
//!
//! **Why this rule** (issue 14 §1). The old rule, "the crest moved more than 0.2·dx
//! during the level", failed on two counts. (a) Its threshold shrinks with dx while the
//! contained elastic–plastic movement of a slope before collapse does not (it is a
//! property of the continuum, a fraction of H), so refining turned contained
//! deformation into "failure": on the flat c–φ slope F_g fell by 20% from 20 to 40
//! particles per height, from one side of the limit-analysis answer to the other. The
//! threshold here is a fraction of H: the same physical movement at every spacing.
//! Collapse and contained deformation are far apart (issue 14: crest 0.5–0.7 m for
//! collapses, at most 8.5 cm for stable levels of a 10 m slope), and 0.02·H sits
//! between them. (b) It was measured from the level's start, so it depended on the
//! path: a bisection's small steps from the last stable state each moved less than the
//! first big step, and SF depended on `analysis.step`. δ is measured from a state that
//! only depends on F, so a level's verdict does not depend on the level before it
//! (up to the path dependence of plastic flow itself), and the elastic part of the
//! movement, which grows with F but never fails anything, is not counted at all.

/// The verdict on one level.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    Stable,
    Failed,
}

/// Why a level's relaxation stopped (the history's `stop_reason`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// Equilibrium reached (`numerics.equilibrium_tolerance`).
    Converged,
    /// `run.max_steps` reached without equilibrium.
    MaxSteps,
    /// `analysis.creep_window` of simulated time passed without equilibrium.
    CreepWindow,
    /// The crest's non-elastic displacement passed the collapse threshold.
    Runaway,
    /// The time step collapsed or a particle's state became invalid.
    Diverged,
    /// Not relaxed: the last stable state scaled to the level's factor reaches no
    /// strength (`analysis.elastic_levels: skipped`, `solver::reach`).
    Elastic,
}

impl StopReason {
    pub fn name(self) -> &'static str {
        match self {
            StopReason::Converged => "converged",
            StopReason::MaxSteps => "max_steps",
            StopReason::CreepWindow => "creep_window",
            StopReason::Runaway => "runaway",
            StopReason::Diverged => "diverged",
            StopReason::Elastic => "elastic",
        }
    }
}

/// Δ₄ ≥ this·Δ₃ counts as "not slowing down" (a little slack for sampling noise).
pub const NOT_SLOWING: f64 = 0.9;

/// `trace` holds the crest's non-elastic displacement δ sampled during the relaxation;
/// `threshold` = d and `creep` = c, both in metres.
pub fn judge(converged: bool, trace: &[f64], threshold: f64, creep: f64) -> Verdict {
    let n = trace.len();
    if trace.iter().any(|&u| u > threshold) {
        return Verdict::Failed;
    }
    if converged {
        return Verdict::Stable;
    }
    if n < 4 {
        return Verdict::Failed;
    }
    let k = n / 4;
    let (last, previous) = (trace[n - 1] - trace[n - 1 - k], trace[n - 1 - k] - trace[n - 1 - 2 * k]);
    if last > creep && last >= NOT_SLOWING * previous { Verdict::Failed } else { Verdict::Stable }
}

/// The share of the body's mass whose inelastic displacement the mechanism measure
/// reads ([`mass_quantile`]): 1%, a region of the section (about 1,600 m² of condition
/// A's 160,000), so that a few loose particles do not count and a sliding block does,
/// at every spacing.
pub const MECHANISM_FRACTION: f64 = 0.01;

/// The inelastic displacement δ_i = |u_i − u_el,i| that `fraction` of the body's mass
/// exceeds, from (δ_i, mass_i) pairs: where the body moves, whether the crest shows it or
/// not (a mechanism in the face below the crest moves metres while the crest edge moves
/// centimetres). 0 for an empty body.
pub fn mass_quantile(mut samples: Vec<(f64, f64)>, fraction: f64) -> f64 {
    let total: f64 = samples.iter().map(|s| s.1).sum();
    samples.sort_unstable_by(|a, b| b.0.total_cmp(&a.0));
    let mut mass = 0.0;
    for (delta, m) in samples {
        mass += m;
        if mass >= fraction * total {
            return delta;
        }
    }
    0.0
}

/// δ = |u − u_el| for the crest displacement `u` and its elastic reference `u_el`.
pub fn inelastic(u: [f64; 2], u_el: [f64; 2]) -> f64 {
    ((u[0] - u_el[0]).powi(2) + (u[1] - u_el[1]).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_when_moving_far_or_still_accelerating() {
        let moving: Vec<f64> = (0..100).map(|k| k as f64 * 0.01).collect();
        let settling: Vec<f64> = (0..100).map(|k| 0.5 * (1.0 - (-(k as f64) / 10.0).exp())).collect();
        // Converged but the crest slumped by more than the threshold: failed.
        assert_eq!(judge(true, &moving, 0.5, 0.05), Verdict::Failed);
        assert_eq!(judge(true, &moving, 2.0, 0.05), Verdict::Stable);
        // Not converged, steady creep of 0.25 per quarter: failed.
        assert_eq!(judge(false, &moving, 2.0, 0.05), Verdict::Failed);
        // Not converged, decaying creep: stable.
        assert_eq!(judge(false, &settling, 2.0, 0.05), Verdict::Stable);
        // Not converged, steady but negligible creep: stable.
        let slow: Vec<f64> = (0..100).map(|k| k as f64 * 1e-5).collect();
        assert_eq!(judge(false, &slow, 2.0, 0.05), Verdict::Stable);
    }

    #[test]
    fn the_mechanism_is_what_a_share_of_the_mass_exceeds() {
        // 1,000 equal particles moving 0, 1, ..., 999 mm: 1% of the mass (10 particles)
        // exceeds 990 mm.
        let ramp: Vec<(f64, f64)> = (0..1000).map(|k| (k as f64 * 1e-3, 2.0)).collect();
        assert!((mass_quantile(ramp, 0.01) - 0.990).abs() < 1e-12);
        // One loose particle far away does not make a mechanism...
        let mut loose: Vec<(f64, f64)> = (0..1000).map(|_| (0.001, 1.0)).collect();
        loose[17].0 = 50.0;
        assert_eq!(mass_quantile(loose.clone(), 0.01), 0.001);
        // ...a block of 2% of the mass does, and heavier particles count for more.
        for p in loose.iter_mut().take(20) {
            p.0 = 3.0;
        }
        assert_eq!(mass_quantile(loose, 0.01), 3.0);
        let heavy = vec![(5.0, 1.0), (1.0, 99.0)];
        assert_eq!(mass_quantile(heavy.clone(), 0.01), 5.0);
        assert_eq!(mass_quantile(heavy, 0.02), 1.0);
        assert_eq!(mass_quantile(Vec::new(), 0.01), 0.0);
    }

    #[test]
    fn inelastic_displacement_is_measured_from_the_elastic_reference() {
        // The elastic settlement itself is not movement toward failure...
        assert_eq!(inelastic([0.0, -0.04], [0.0, -0.04]), 0.0);
        // ...what comes on top of it is (3-4-5 triangle).
        assert!((inelastic([0.03, -0.08], [0.0, -0.04]) - 0.05).abs() < 1e-15);
    }
}
