//! When has a level failed? (Sec. 2.6, Fig. 3: "the displacement of the monitoring point
//! at the crest increases rapidly".)
//!
//! The crest monitor's displacement since the start of the level, |u(t) − u(0)|, is
//! sampled during the relaxation (`trace`, 200 samples over `run.max_steps`). With
//! d = dx·`analysis.failure_displacement` and the increments Δ₄ (last quarter of the
//! samples) and Δ₃ (the quarter before), a level has **failed** when
//!
//! 1. the crest moved more than d during the level, *whether or not the relaxation
//!    converged*: SPH follows large deformation, so a slope that collapses slumps into
//!    a flatter heap which is in equilibrium again (seen at the vertical cut: levels
//!    that "converged" with the crest 1–3 m lower, counted stable, gave N = 7 at
//!    dx = 1 m); or
//! 2. the relaxation did not converge within `run.max_steps` and the crest is still
//!    moving without slowing down: Δ₄ > dx·`analysis.failure_creep` and
//!    Δ₄ ≥ 0.9·Δ₃ (Griffiths & Lane 1999: non-convergence with growing displacement).
//!
//! Otherwise it is **stable**: it converged (unbalanced-force ratio below
//! `numerics.equilibrium_tolerance` and small kinetic energy) with the crest moving less
//! than d, or it did not converge but the crest creep is decaying or negligible (flagged
//! `converged = false` in the level's history row). A level whose relaxation diverges
//! counts as failed (`stability::search`).

/// The verdict on one level.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    Stable,
    Failed,
}

/// Δ₄ ≥ this·Δ₃ counts as "not slowing down" (a little slack for sampling noise).
pub const NOT_SLOWING: f64 = 0.9;

/// `trace` holds the crest displacement since the level's start, sampled during the
/// relaxation; `threshold` = d and `creep` = dx·`failure_creep`, both in metres.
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
}
