//! Damping for quasi-static states (physics-notes.md "Stabilisation"). Not in the
//! paper, which does not say how each gravity level reaches equilibrium.
//!
//! * `Adaptive`: mass-proportional viscous damping c = 2ω̂ (critical for the lowest
//!   mode), with ω̂² the Rayleigh quotient of the displacement since the relaxation
//!   started: ω̂² = −Σ m u·Δa / Σ m |u|², Δa the change of the internal-plus-body
//!   acceleration since the start (adaptive dynamic relaxation, Underwood 1983).
//! * `Kinetic`: all velocities are zeroed whenever the kinetic energy has peaked.
//! * `Viscous`: a fixed coefficient.
//!
//! Velocities are updated semi-implicitly, v ← (v + ½dt·a)/(1 + ½dt·c), which is stable
//! for any c ≥ 0.

use crate::sph::{Kind, Particles, reduce};
use serde::{Deserialize, Serialize};

/// Semi-implicit damped half kick.
#[inline]
pub fn damped_kick(v: f64, a: f64, half_dt: f64, c: f64) -> f64 {
    (v + half_dt * a) / (1.0 + half_dt * c)
}

/// ω̂ from the Rayleigh-quotient sums, clamped to [omega_min, omega_max]; `None` while
/// the displacement is too small to say anything.
pub fn rayleigh_omega(num: f64, den: f64, omega_min: f64, omega_max: f64) -> Option<f64> {
    if den <= 0.0 || !num.is_finite() || !den.is_finite() {
        return None;
    }
    let w2 = num / den;
    if w2 <= 0.0 {
        return Some(omega_min);
    }
    Some(w2.sqrt().clamp(omega_min, omega_max))
}

/// Damping for quasi-static states. Only applied while relaxing to equilibrium; a
/// dynamic run (`run.end_time`) is undamped unless `viscous` is given explicitly.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Damping {
    /// No damping.
    None,
    /// Mass-proportional viscous damping c = 2·ω̂ with ω̂ the lowest frequency,
    /// estimated each step by a Rayleigh quotient (adaptive dynamic relaxation,
    /// Underwood 1983).
    Adaptive,
    /// Kinetic damping: all velocities are zeroed whenever the kinetic energy peaks.
    Kinetic,
    /// Mass-proportional viscous damping with a fixed coefficient (1/s).
    Viscous { coefficient: f64 },
}

/// The damping policy of a run: the current coefficient c and what the adaptive and
/// kinetic forms remember since the relaxation began.
#[derive(Debug, Clone)]
pub struct Damper {
    pub policy: Damping,
    /// Current coefficient c (1/s).
    pub coefficient: f64,
    /// Positions and accelerations at the start of the relaxation (while relaxing).
    reference: Option<Reference>,
    ke_prev: f64,
}

#[derive(Debug, Clone)]
struct Reference {
    x: Vec<f64>,
    y: Vec<f64>,
    acc: Vec<[f64; 2]>,
}

/// The body's scales for the frequency estimate: the largest wave speed and a length.
#[derive(Debug, Clone, Copy)]
pub struct BodyScale {
    pub wave_speed: f64,
    pub length: f64,
}

impl Damper {
    pub fn new(policy: Damping) -> Damper {
        Damper { policy, coefficient: 0.0, reference: None, ke_prev: 0.0 }
    }

    /// Marks the current state as the start of a relaxation (adaptive damping measures
    /// the lowest frequency from the displacement since here).
    pub fn begin(&mut self, p: &Particles, acc: &[[f64; 2]], body: BodyScale) {
        self.reference = Some(Reference { x: p.x.clone(), y: p.y.clone(), acc: acc.to_vec() });
        self.ke_prev = 0.0;
        self.coefficient = match self.policy {
            Damping::None => 0.0,
            Damping::Viscous { coefficient } => coefficient,
            Damping::Kinetic => 0.0,
            // First guess: a quarter wave across the body, fixed–free.
            Damping::Adaptive => 2.0 * std::f64::consts::PI * body.wave_speed / (4.0 * body.length),
        };
    }

    /// Ends quasi-static damping (dynamic runs): only an explicit viscous one stays.
    pub fn end(&mut self) {
        self.reference = None;
        self.coefficient = match self.policy {
            Damping::Viscous { coefficient } => coefficient,
            _ => 0.0,
        };
    }

    /// After a step: zero the velocities at a kinetic-energy peak (kinetic), or update
    /// c = 2ω̂ from the Rayleigh quotient (adaptive).
    pub fn after_step(&mut self, p: &mut Particles, acc: &[[f64; 2]], dt: f64, body: BodyScale) {
        match self.policy {
            Damping::Kinetic if self.reference.is_some() => {
                let ke = kinetic_energy(p);
                if ke < self.ke_prev {
                    for i in 0..p.len() {
                        if p.kind[i] == Kind::Solid {
                            p.vx[i] = 0.0;
                            p.vy[i] = 0.0;
                        }
                    }
                    self.ke_prev = 0.0;
                } else {
                    self.ke_prev = ke;
                }
            }
            Damping::Adaptive => {
                let Some(r) = &self.reference else { return };
                let (num, den) = rayleigh_sums(p, acc, r);
                let omega_max = 0.5 / dt;
                let omega_min = 1e-3 * body.wave_speed / body.length;
                if let Some(w) = rayleigh_omega(num, den, omega_min, omega_max) {
                    self.coefficient = 2.0 * w;
                }
            }
            _ => {}
        }
    }
}

/// −Σ m u·Δa and Σ m |u|² over the solid, u and Δa since the reference.
fn rayleigh_sums(p: &Particles, acc: &[[f64; 2]], r: &Reference) -> (f64, f64) {
    let solid = |i: usize| p.kind[i] == Kind::Solid;
    let num = reduce::sum(p.len(), |i| {
        if !solid(i) {
            return 0.0;
        }
        let (ux, uy) = (p.x[i] - r.x[i], p.y[i] - r.y[i]);
        -p.mass[i] * (ux * (acc[i][0] - r.acc[i][0]) + uy * (acc[i][1] - r.acc[i][1]))
    });
    let den = reduce::sum(p.len(), |i| {
        if !solid(i) {
            return 0.0;
        }
        let (ux, uy) = (p.x[i] - r.x[i], p.y[i] - r.y[i]);
        p.mass[i] * (ux * ux + uy * uy)
    });
    (num, den)
}

/// Kinetic energy of the solid, Σ ½ m |v|².
pub fn kinetic_energy(p: &Particles) -> f64 {
    reduce::sum(p.len(), |i| {
        if p.kind[i] == Kind::Solid { 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) } else { 0.0 }
    })
}

/// The name of a policy in `active_effects` (`None` for no damping).
pub fn effect_name(policy: Damping) -> Option<&'static str> {
    match policy {
        Damping::None => None,
        Damping::Adaptive => Some("damping_adaptive"),
        Damping::Kinetic => Some("damping_kinetic"),
        Damping::Viscous { .. } => Some("damping_viscous"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One oscillator m ü + k u = 0: the Rayleigh quotient of any displacement is k/m,
    /// and critical damping c = 2ω brings it to rest without overshoot.
    #[test]
    fn critical_damping_of_a_single_oscillator() {
        let (k, m) = (400.0f64, 1.0f64);
        let omega = (k / m).sqrt();
        let u = 0.3;
        let a = -k * u / m;
        let w = rayleigh_omega(-m * u * a, m * u * u, 0.0, 1e9).unwrap();
        assert!((w - omega).abs() < 1e-12);
        // Integrate with c = 2ω: no sign change of u (no overshoot), decays below 1e-6.
        let (mut x, mut v) = (1.0f64, 0.0f64);
        let dt = 0.01 / omega;
        let c = 2.0 * w;
        let mut a = -k * x;
        for _ in 0..20_000 {
            v = damped_kick(v, a, 0.5 * dt, c);
            x += dt * v;
            a = -k * x;
            v = damped_kick(v, a, 0.5 * dt, c);
            assert!(x > -1e-3, "overshoot {x}");
        }
        assert!(x.abs() < 1e-6, "{x}");
    }
}
