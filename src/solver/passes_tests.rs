//! Invariants of the assembled passes: momentum, power balance, hourglass control.

use super::*;
use crate::physics::hourglass::HourglassControl;

/// Pass B's inputs and accelerations with the model's own terms, the hourglass dashpot
/// (a separate loop) added as the kick adds it.
fn forces(model: &Model, nl: &NeighbourList, sound: &[f64]) -> (PairInputs, Vec<[f64; 2]>) {
    let fx = Effects::of(model);
    let hourglass = model.hourglass.map_or(Vec::new(), |h| h.reference_pairs(&model.particles, &model.kernel, nl));
    let pass = Pass { model, effects: &fx, nl, cuts: &[], hourglass: &hourglass, dt: 0.0, intact: false };
    let inputs = pass.pair_inputs();
    let mut acc = vec![[0.0; 2]; model.particles.len()];
    pass.accelerations(&inputs, sound, &mut acc);
    if fx.hourglass_dashpot() {
        let mut dashpot = vec![[0.0; 2]; acc.len()];
        pass.hourglass_dashpot(&inputs, &mut dashpot);
        for (a, d) in acc.iter_mut().zip(&dashpot) {
            a[0] += d[0];
            a[1] += d[1];
        }
    }
    (inputs, acc)
}

/// Particle i's pass-A sums (the velocity gradient after any correction).
fn gather(model: &Model, nl: &NeighbourList, i: usize) -> RateSums {
    let fx = Effects::of(model);
    let p = &model.particles;
    let vol: Vec<f64> = (0..p.len()).map(|i| p.mass[i] / p.rho[i]).collect();
    Pass { model, effects: &fx, nl, cuts: &[], hourglass: &[], dt: 0.0, intact: false }.gather_rates(&vol, i, false).0
}

/// A small plate with the consistent kernel correction on, no viscosity, artificial
/// stress or XSPH, the solid jittered off the lattice and given random velocities,
/// stresses and densities (walls at rest, with their own random stress).
fn corrected_plate() -> (Model, NeighbourList) {
    let study = crate::run::bench::plate_study(400);
    let mut model = crate::scene::build(&study, 1).unwrap().model;
    model.kernel_correction = true;
    model.artificial_stress = None;
    model.xsph = 0.0;
    model.viscosity = None;
    let dx = model.dx;
    let mut s = 7u64;
    let mut rnd = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let p = &mut model.particles;
    for i in 0..p.len() {
        if p.kind[i] == Kind::Solid {
            p.x[i] += 0.2 * dx * rnd();
            p.y[i] += 0.2 * dx * rnd();
            p.vx[i] = rnd();
            p.vy[i] = rnd();
        }
        p.rho[i] *= 1.0 + 0.02 * rnd();
        p.p[i] = 1.0e4 * rnd();
        p.txx[i] = 1.0e4 * rnd();
        p.tyy[i] = 1.0e4 * rnd();
        p.txy[i] = 1.0e4 * rnd();
    }
    let nl = NeighbourList::build(&p.x, &p.y, model.kernel.support(), 0.25 * dx);
    (model, nl)
}

/// The corrected pair force is antisymmetric: over a body without walls Σ m_i a_i = 0
/// to round-off, although each particle's own correction matrix differs.
#[test]
fn corrected_momentum_conserves_linear_momentum() {
    let (mut model, _) = corrected_plate();
    let p = &mut model.particles;
    for i in 0..p.len() {
        p.kind[i] = Kind::Solid;
    }
    let nl = NeighbourList::build(&p.x, &p.y, model.kernel.support(), 0.25 * model.dx);
    let sound = vec![1.0; model.particles.len()];
    let (inputs, acc) = forces(&model, &nl, &sound);
    let c = &inputs.correction;
    assert!(c.iter().any(|c| (c.xx - 1.0).abs() > 0.1), "free-surface particles are corrected");
    let p = &model.particles;
    let (mut fx, mut fy, mut scale) = (0.0, 0.0, 0.0);
    for i in 0..p.len() {
        fx += p.mass[i] * acc[i][0];
        fy += p.mass[i] * acc[i][1];
        scale += p.mass[i] * (acc[i][0].abs() + acc[i][1].abs());
    }
    assert!(fx.abs() < 1e-12 * scale && fy.abs() < 1e-12 * scale, "Σ m a = ({fx}, {fy}) of {scale}");
}

/// Power balance of the corrected scheme: the stress forces do exactly the work of
/// the corrected strain rate, Σ_i m_i a_i·v_i = −Σ_i V_i σ_i : L̃_i (V_i = m_i/ρ_i),
/// over solid and fixed-wall particles (walls at rest), to round-off; and continuity
/// is dρ/dt = −ρ tr L̃.
#[test]
fn corrected_scheme_balances_stress_power() {
    let (model, nl) = corrected_plate();
    let p = &model.particles;
    let sound = vec![1.0; p.len()];
    let (_, acc) = forces(&model, &nl, &sound);
    let (mut kinetic, mut stress, mut scale) = (0.0, 0.0, 0.0);
    for i in 0..p.len() {
        assert!(p.kind[i] == Kind::Solid || p.is_fixed_wall(i));
        kinetic += p.mass[i] * (acc[i][0] * p.vx[i] + acc[i][1] * p.vy[i]);
        let g = gather(&model, &nl, i);
        let l = g.grad;
        let s = p.stress(i);
        let work = p.mass[i] / p.rho[i] * (s[0] * l.xx + s[1] * l.yy + s[2] * (l.xy + l.yx));
        stress += work;
        scale += work.abs();
        assert!((g.drho + p.rho[i] * l.divergence()).abs() <= 1e-12 * g.drho.abs().max(1e-300));
    }
    assert!(scale > 0.0);
    assert!((kinetic + stress).abs() < 1e-10 * scale, "Σ m a·v = {kinetic}, Σ V σ:L̃ = {stress} (of {scale})");
}

/// The hourglass control in the assembled pass B, spring and dashpot each: over a body
/// without walls (the jittered plate with random velocities, x ≠ X) Σ m_i a_i = 0 to
/// round-off, the dashpot's power on the random velocities is negative, and for a
/// linear deformation x = A·X + c moving with a linear velocity field v = B·X + b
/// neither changes any acceleration.
#[test]
fn hourglass_conserves_momentum_and_vanishes_for_linear_fields() {
    for control in [HourglassControl { alpha: 5.0, viscosity: 0.0 }, HourglassControl { alpha: 0.0, viscosity: 0.8 }] {
        hourglass_invariants(control);
    }
}

fn hourglass_invariants(control: HourglassControl) {
    let (mut model, _) = corrected_plate();
    model.kernel_correction = false;
    model.hourglass = Some(control);
    let p = &mut model.particles;
    for i in 0..p.len() {
        p.kind[i] = Kind::Solid;
    }
    let sound = vec![1.0; p.len()];
    let solve = |model: &Model| {
        let p = &model.particles;
        let nl = NeighbourList::build(&p.x, &p.y, model.kernel.support(), 0.25 * model.dx);
        let (inputs, acc) = forces(model, &nl, &sound);
        assert_eq!(inputs.deformation.len(), if model.hourglass.is_some() { p.len() } else { 0 });
        acc
    };
    let acc = solve(&model);
    let mut off = model.clone();
    off.hourglass = None;
    let acc_off = solve(&off);
    let p = &model.particles;
    let (mut fx, mut fy, mut scale) = (0.0, 0.0, 0.0);
    for i in 0..p.len() {
        let (hx, hy) = (acc[i][0] - acc_off[i][0], acc[i][1] - acc_off[i][1]);
        fx += p.mass[i] * acc[i][0];
        fy += p.mass[i] * acc[i][1];
        scale += p.mass[i] * (hx.abs() + hy.abs());
    }
    assert!(scale > 0.0, "{control:?} acts on the jittered cloud");
    assert!(fx.abs() < 1e-12 * scale && fy.abs() < 1e-12 * scale, "{control:?}: Σ m a = ({fx}, {fy}) of {scale}");
    let power: f64 = (0..p.len())
        .map(|i| p.mass[i] * ((acc[i][0] - acc_off[i][0]) * p.vx[i] + (acc[i][1] - acc_off[i][1]) * p.vy[i]))
        .sum();
    // The dashpot dissipates: its power on random velocities is negative (and a sizeable
    // share of its scale, −0.27 on 2026-12-21).
    assert!(control.viscosity == 0.0 || power < -0.05 * scale, "{control:?}: dashpot power {power} of {scale}");
    // Linear: stretch, shear and a rotation of the reference positions, and a linear
    // velocity field.
    let (c, s) = (0.2f64.cos(), 0.2f64.sin());
    let mut lin = model.clone();
    let q = &mut lin.particles;
    for i in 0..q.len() {
        let (u, v) = (1.03 * q.x_ref[i] + 0.05 * q.y_ref[i], -0.02 * q.x_ref[i] + 0.98 * q.y_ref[i]);
        q.x[i] = c * u - s * v + 0.01;
        q.y[i] = s * u + c * v;
        q.vx[i] = 0.4 * q.x_ref[i] - 0.3 * q.y_ref[i] + 0.1;
        q.vy[i] = 0.2 * q.x_ref[i] + 0.5 * q.y_ref[i] - 0.05;
    }
    let acc = solve(&lin);
    lin.hourglass = None;
    let acc_off = solve(&lin);
    for i in 0..acc.len() {
        let d = (acc[i][0] - acc_off[i][0]).abs() + (acc[i][1] - acc_off[i][1]).abs();
        assert!(d < 1e-9 * scale / p.mass[i], "{control:?}, particle {i}: hourglass acceleration {d}");
    }
}

/// Without the correction, the power does not balance to round-off on the jittered
/// cloud (the test above would catch a correction that silently does nothing).
#[test]
fn uncorrected_scheme_does_not_balance_exactly() {
    let (mut model, nl) = corrected_plate();
    model.kernel_correction = false;
    let p = &model.particles;
    let sound = vec![1.0; p.len()];
    let (inputs, acc) = forces(&model, &nl, &sound);
    assert!(inputs.correction.is_empty());
    let (mut kinetic, mut stress, mut scale) = (0.0, 0.0, 0.0);
    for i in 0..p.len() {
        kinetic += p.mass[i] * (acc[i][0] * p.vx[i] + acc[i][1] * p.vy[i]);
        let l = gather(&model, &nl, i).grad;
        let s = p.stress(i);
        let work = p.mass[i] / p.rho[i] * (s[0] * l.xx + s[1] * l.yy + s[2] * (l.xy + l.yx));
        stress += work;
        scale += work.abs();
    }
    assert!((kinetic + stress).abs() > 1e-6 * scale);
}
