//! Per-step health checks: a run ends `diverged` with a message naming the step, the
//! particle and the quantity, rather than producing garbage rows or panicking.

use crate::sph::{Kind, Particles, State};
use rayon::prelude::*;

#[derive(Debug, Clone, PartialEq)]
pub struct Divergence {
    pub step: u64,
    pub time: f64,
    pub message: String,
}

/// The first (lowest-index) solid particle with a non-finite or absurd quantity. A
/// damaged particle (broken or in a fissure band, with ξ = 0 or under
/// `fracture.damaged: residual`) and a cohesionless one (c = 0: its Drucker–Prager apex
/// is at zero stress) may lose density freely: they carry no tension, and broken rock
/// or sand that spreads apart is not a numerical failure (a cohesionless vertical cut
/// collapsing onto its toe ended `diverged` at t = 4.1 s with a thinning surface
/// particle at ρ = 0.2 ρ0).
pub fn check_particles(p: &Particles, step: u64, time: f64) -> Result<(), Divergence> {
    let bad = (0..p.len()).into_par_iter().find_first(|&i| {
        p.kind[i] == Kind::Solid
            && !(p.x[i].is_finite()
                && p.y[i].is_finite()
                && p.vx[i].is_finite()
                && p.vy[i].is_finite()
                && p.rho[i].is_finite()
                && p.p[i].is_finite()
                && p.txx[i].is_finite()
                && p.tyy[i].is_finite()
                && p.txy[i].is_finite()
                && (p.xi[i] == 0.0
                    || p.state[i] != State::Intact
                    || p.cohesion[i] == 0.0
                    || p.rho[i] > 0.2 * p.rho0[i])
                && p.rho[i] < 5.0 * p.rho0[i])
    });
    let Some(i) = bad else { return Ok(()) };
    let quantity = [
        ("x", p.x[i]),
        ("y", p.y[i]),
        ("vx", p.vx[i]),
        ("vy", p.vy[i]),
        ("rho", p.rho[i]),
        ("p", p.p[i]),
        ("sxx", p.txx[i]),
        ("syy", p.tyy[i]),
        ("sxy", p.txy[i]),
    ]
    .into_iter()
    .find(|(_, v)| !v.is_finite())
    .map(|(name, v)| format!("{name} = {v}"))
    .unwrap_or_else(|| format!("rho = {} (rho0 = {}): density ratio outside [0.2, 5]", p.rho[i], p.rho0[i]));
    Err(Divergence {
        step,
        time,
        message: format!(
            "step {step} (t = {time:.6e} s): particle {i} at ({:.4}, {:.4}): {quantity}",
            p.x_ref[i], p.y_ref[i]
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_step_particle_and_quantity() {
        let mut p = Particles::default();
        for k in 0..3 {
            p.push(None, k as f64, 0.0, 1.0, 1000.0, 1e6, 1e6);
        }
        assert!(check_particles(&p, 7, 0.1).is_ok());
        p.vy[1] = f64::NAN;
        let err = check_particles(&p, 7, 0.1).unwrap_err();
        assert!(
            err.message.contains("step 7") && err.message.contains("particle 1") && err.message.contains("vy = NaN"),
            "{}",
            err.message
        );
    }

    /// The density bounds: an intact particle below 0.2 ρ0 or any above 5 ρ0 is a
    /// divergence naming the ratio; a broken particle (ξ = 0) may spread apart freely.
    #[test]
    fn density_outside_its_bounds_is_named() {
        let mut p = Particles::default();
        for k in 0..3 {
            p.push(None, k as f64, 0.0, 1.0, 1000.0, 1e6, 1e6);
        }
        p.rho[2] = 0.19 * p.rho0[2];
        let err = check_particles(&p, 3, 0.0).unwrap_err();
        assert!(err.message.contains("particle 2") && err.message.contains("outside [0.2, 5]"), "{}", err.message);
        p.xi[2] = 0.0;
        assert!(check_particles(&p, 3, 0.0).is_ok(), "a broken particle may thin out");
        // So may one broken under `fracture.damaged: residual`, which keeps ξ = 1.
        (p.xi[2], p.state[2]) = (1.0, State::Shear);
        assert!(check_particles(&p, 3, 0.0).is_ok(), "a residual broken particle may thin out");
        p.rho[0] = 5.01 * p.rho0[0];
        let err = check_particles(&p, 3, 0.0).unwrap_err();
        assert!(err.message.contains("particle 0") && err.message.contains("density ratio"), "{}", err.message);
        p.rho[0] = 4.99 * p.rho0[0];
        assert!(check_particles(&p, 3, 0.0).is_ok());
    }
}
