//! Damping for quasi-static states (physics-notes.md "Stabilisation"). Not in the
//! paper, which does not say how each gravity level reaches equilibrium.
//!
//! * `Adaptive`: mass-proportional viscous damping c = 2ω̂ (critical for the lowest
//!   mode), with ω̂² the Rayleigh quotient of the displacement since the relaxation
//!   started: ω̂² = −Σ m u·Δa / Σ m |u|², Δa the change of the internal-plus-body
//!   acceleration since the start (adaptive dynamic relaxation, Underwood 1983).
//! * `Kinetic`: all velocities are zeroed whenever the kinetic energy has peaked.
//! * `Viscous`: a fixed coefficient.
//! * `Local`: Cundall's local non-viscous damping (Cundall 1987; the static solver of
//!   Itasca's FLAC and PFC): every velocity component is kicked by the unbalanced
//!   acceleration less a fraction α of its magnitude against the motion,
//!   a − α|a| sgn(v). The damping force is a fraction of the out-of-balance force, not
//!   of the velocity, so it does not depend on a frequency: a region flowing plastically
//!   or a block sliding on a joint (whose stiffness, and with it the Rayleigh ω̂ of the
//!   adaptive form, is near zero) is damped as much as an elastic mode, and at
//!   equilibrium it vanishes with the force. A body that keeps an unbalanced force
//!   (a collapse) still accelerates, at (1 − α) of its rate when it moves one way.
//!
//! Velocities are updated semi-implicitly, v ← (v + ½dt·a)/(1 + ½dt·c), which is stable
//! for any c ≥ 0; the local form, |α|a|| ≤ |a|, cannot overshoot either.

use crate::sph::{Kind, Particles, reduce};
use serde::{Deserialize, Serialize};

/// Semi-implicit damped half kick.
#[inline]
pub fn damped_kick(v: f64, a: f64, half_dt: f64, c: f64) -> f64 {
    (v + half_dt * a) / (1.0 + half_dt * c)
}

/// Half kick with local damping: v + ½dt·(a − α|a| sgn(v)), sgn(0) = 0 (a particle at
/// rest is not damped: the damping never starts a motion).
#[inline]
pub fn local_kick(v: f64, a: f64, half_dt: f64, alpha: f64) -> f64 {
    let damping = if v > 0.0 {
        alpha * a.abs()
    } else if v < 0.0 {
        -alpha * a.abs()
    } else {
        0.0
    };
    v + half_dt * (a - damping)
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
    /// Cundall's local damping: a fraction `fraction` (0 < α < 1; Itasca's default 0.8)
    /// of each particle's unbalanced force, against its velocity.
    Local { fraction: f64 },
}

impl Damping {
    /// The local damping's fraction α, if that is the policy.
    pub fn local_fraction(self) -> Option<f64> {
        match self {
            Damping::Local { fraction } => Some(fraction),
            _ => None,
        }
    }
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
            Damping::Kinetic | Damping::Local { .. } => 0.0,
            // First guess: a quarter wave across the body, fixed–free.
            Damping::Adaptive => 2.0 * std::f64::consts::PI * body.wave_speed / (4.0 * body.length),
        };
    }

    /// The local damping's fraction α while relaxing (`None` for the other policies and
    /// after `end`: a dynamic run is never locally damped).
    pub fn local_fraction(&self) -> Option<f64> {
        self.reference.as_ref().and(self.policy.local_fraction())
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
        Damping::Local { .. } => Some("damping_local"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Local damping (α = 0.8) brings one oscillator to rest, like critical viscous
    /// damping, and a body under a constant unbalanced force still accelerates, at
    /// (1 − α) of its undamped rate: it slows a collapse but never hides one.
    #[test]
    fn local_damping_settles_an_oscillator_and_lets_a_collapse_run() {
        let (k, alpha) = (400.0f64, 0.8);
        let dt = 0.01 / k.sqrt();
        let (mut x, mut v) = (1.0f64, 0.0f64);
        let mut a = -k * x;
        let mut steps = 0;
        while (x.abs() > 1e-6 || v.abs() > 1e-6 * k.sqrt()) && steps < 100_000 {
            v = local_kick(v, a, 0.5 * dt, alpha);
            x += dt * v;
            a = -k * x;
            v = local_kick(v, a, 0.5 * dt, alpha);
            steps += 1;
        }
        // Energy: ½k A'²(1 + α) = ½k A²(1 − α) over each half cycle, which keeps
        // √((1 − α)/(1 + α)) = 1/3 of the amplitude and lasts 1.49 undamped half periods:
        // 1e-6 after 12.6 half cycles, 9.4 periods (one period is 628 steps here).
        // (Critical viscous damping needs 2.7 for one mode; the local form's gain is where
        // no single frequency describes the motion.)
        assert!((8 * 628..11 * 628).contains(&steps), "{steps} steps, x = {x}");
        // Constant force g: v = (1 − α) g t.
        let (g, mut v) = (9.81f64, 0.0f64);
        for _ in 0..1000 {
            v = local_kick(v, g, 0.5 * dt, alpha);
            v = local_kick(v, g, 0.5 * dt, alpha);
        }
        let t = 1000.0 * dt;
        assert!((v - (1.0 - alpha) * g * t).abs() < 1e-3 * g * t, "{v} against {}", (1.0 - alpha) * g * t);
        // At rest without force nothing starts.
        assert_eq!(local_kick(0.0, 0.0, 0.5 * dt, alpha), 0.0);
    }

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
