//! The Coulomb joint contact (physics::joint_contact) against analytic answers: a block
//! on an inclined fissure sticks or slides with a = g(sin θ − cos θ tan φ_j), a direct
//! shear test plateaus at c_j + σ_n tan φ_j, the apparent friction angle does not depend
//! on the joint's angle to the particle lattice, momentum is conserved, a stiff joint
//! stays stable, and the result is bit-identical for 1 and 2 threads.
//!
//! The models are built here: two blocks on a square lattice, separated by one fissure
//! at an angle α to the lattice (the fissure band of Sec. 2.5.2 marked as in a scene),
//! the lower block held by a fixed wall below it; "gravity" is a body force in the joint's
//! frame (`Model::external`), so the joint's dip θ and its angle α to the lattice are
//! independent.

use crate::common::with_threads;
use iksph::random::fissures::Fissure;
use iksph::scene;
use iksph::solver::Solver;
use iksph::sph::{Kind, Particles, WallKind};
use iksph::study::{expand, load_study_str};

const TEMPLATE: &str = r#"
name: joint-blocks
seed: 1
scene: {kind: column, width: 0.2, height: 0.2, spacing: 0.05}
material: {model: elastic, density: 2000.0, youngs_modulus: 1.0e8, poisson_ratio: 0.25}
gravity: 0.0
fissures: {count: 1, length: 1.0, dip: 0.0, friction_angle: 30, cohesion: 0}
numerics: {damping: none}
run: {until: {end_time: 1.0}}
"#;

const DX: f64 = 0.05;
const G: f64 = 9.81;

/// Two blocks across a joint.
struct Blocks {
    solver: Solver,
    /// Solid particles above the joint (after the solver's reordering).
    upper: Vec<usize>,
    /// Joint tangent and normal (pointing into the upper block).
    t: [f64; 2],
    n: [f64; 2],
    /// Length of the upper block along the joint: the contact length L.
    length: f64,
    mass_upper: f64,
}

struct Setup {
    /// Joint angle to the lattice (degrees).
    alpha: f64,
    friction: f64,
    cohesion: f64,
    /// Upper block length and height, in spacings.
    upper: (usize, usize),
    /// ξ of the fissure band's particles.
    xi: f64,
}

impl Default for Setup {
    fn default() -> Self {
        Setup { alpha: 0.0, friction: 30.0, cohesion: 0.0, upper: (16, 8), xi: 0.0 }
    }
}

fn blocks(s: &Setup) -> Blocks {
    let sets = [format!("fissures.friction_angle={}", s.friction), format!("fissures.cohesion={}", s.cohesion)];
    let loaded = load_study_str(TEMPLATE, "joints.yaml", &sets).unwrap_or_else(|e| panic!("{e}"));
    let spec = &expand(&loaded).unwrap()[0];
    let mut m = scene::build(&spec.study, spec.seed).expect("scene").model;
    let template = m.particles.clone();
    let w = template.kind.iter().position(|&k| k == Kind::Solid).unwrap();
    let (rho, bulk, shear) = (template.rho0[w], template.bulk[w], template.shear[w]);
    let (sa, ca) = s.alpha.to_radians().sin_cos();
    let (t, n) = ([ca, sa], [-sa, ca]);
    let (lu, hu) = (s.upper.0 as f64 * DX, s.upper.1 as f64 * DX);
    let (ll, hl, hw) = (lu + 12.0 * DX, 7.0 * DX, 3.0 * DX);
    // The joint passes through c; no lattice point lies on it.
    let c = [0.31 * DX, 0.47 * DX];
    let mut p = Particles::default();
    let reach = ((lu.max(ll) + hu + hl) / DX) as i64 + 2;
    for b in -reach..=reach {
        for a in -reach..=reach {
            let (x, y) = (a as f64 * DX, b as f64 * DX);
            let (u, v) = ((x - c[0]) * t[0] + (y - c[1]) * t[1], (x - c[0]) * n[0] + (y - c[1]) * n[1]);
            let kind = if v > 0.0 && v < hu && u.abs() < 0.5 * lu {
                Kind::Solid
            } else if v < 0.0 && v > -hl && u.abs() < 0.5 * ll {
                if v < -hl + hw { Kind::Wall } else { Kind::Solid }
            } else {
                continue;
            };
            let wall = (kind == Kind::Wall).then_some(WallKind::Fixed);
            p.push(wall, x, y, rho * DX * DX, rho, bulk, shear);
        }
    }
    m.fissures = vec![Fissure::from_centre(c[0], c[1], 4.0 * ll, s.alpha)];
    scene::material::mark_fissures(&mut p, &m.fissures, DX, s.xi);
    m.particles = p;
    m.monitors.clear();
    m.external = vec![[0.0; 2]; m.particles.len()];
    let solver = Solver::new(m);
    let q = &solver.model.particles;
    let above = |i: usize| (q.x_ref[i] - c[0]) * n[0] + (q.y_ref[i] - c[1]) * n[1] > 0.0;
    let upper: Vec<usize> = (0..q.len()).filter(|&i| q.kind[i] == Kind::Solid && above(i)).collect();
    let mass_upper = upper.iter().map(|&i| q.mass[i]).sum();
    Blocks { solver, upper, t, n, length: lu, mass_upper }
}

impl Blocks {
    /// Sets the body force: `upper` on the upper block, `lower` on the lower block's solid.
    fn load(&mut self, upper: [f64; 2], lower: [f64; 2]) {
        let m = &mut self.solver.model;
        for i in 0..m.particles.len() {
            m.external[i] = if m.particles.kind[i] != Kind::Solid {
                [0.0; 2]
            } else if self.upper.binary_search(&i).is_ok() {
                upper
            } else {
                lower
            };
        }
    }

    /// Gravity g at dip θ (degrees) in the joint's frame, on both blocks, scaled by `s`.
    fn gravity(&mut self, theta: f64, s: f64) {
        let (st, ct) = theta.to_radians().sin_cos();
        let g = [-s * G * (st * self.t[0] + ct * self.n[0]), -s * G * (st * self.t[1] + ct * self.n[1])];
        self.load(g, g);
    }

    /// Mean displacement of the upper block along the joint (m).
    fn slip(&self) -> f64 {
        let p = &self.solver.model.particles;
        let sum: f64 =
            self.upper.iter().map(|&i| (p.x[i] - p.x_ref[i]) * self.t[0] + (p.y[i] - p.y_ref[i]) * self.t[1]).sum();
        sum / self.upper.len() as f64
    }

    /// Mean velocity of the upper block along the joint (mass-weighted).
    fn velocity(&self) -> f64 {
        let p = &self.solver.model.particles;
        let sum: f64 = self.upper.iter().map(|&i| p.mass[i] * (p.vx[i] * self.t[0] + p.vy[i] * self.t[1])).sum();
        sum / self.mass_upper
    }

    /// The force the joint exerts on the upper block, as (shear along t, normal along −n)
    /// per unit length: Σ m a over the block minus its body force (internal pairs cancel).
    fn joint_traction(&self) -> (f64, f64) {
        let m = &self.solver.model;
        let (mut fx, mut fy) = (0.0, 0.0);
        for &i in &self.upper {
            let mi = m.particles.mass[i];
            fx += mi * (self.solver.acc[i][0] - m.external[i][0]);
            fy += mi * (self.solver.acc[i][1] - m.external[i][1]);
        }
        let shear = fx * self.t[0] + fy * self.t[1];
        let normal = fx * self.n[0] + fy * self.n[1];
        (shear / self.length, normal / self.length)
    }

    fn steps(&mut self, n: usize) {
        for _ in 0..n {
            self.solver.advance().expect("advance");
        }
    }

    /// A damping coefficient near critical for the block's lowest modes.
    fn damp(&mut self, on: bool) {
        let c = 2.0 * std::f64::consts::PI * self.solver.model.wave_speed / (4.0 * 0.75);
        self.solver.set_damping_coefficient(if on { c } else { 0.0 });
    }

    /// Applies the load `set(s)` ramped over `ramp` steps with damping, then holds it
    /// for `hold` more steps.
    fn settle(&mut self, ramp: usize, hold: usize, set: impl Fn(&mut Blocks, f64)) {
        self.damp(true);
        for k in 1..=ramp {
            set(self, k as f64 / ramp as f64);
            self.steps(1);
        }
        self.steps(hold);
    }
}

/// θ = 20° < φ_j = 30°: the block stays, and stops: gravity is ramped in with damping
/// (a sudden load would overshoot the static shear), then held for a long relaxation,
/// with the fissure band as the paper's ξ = 0 particles and as the scenes' default rock
/// with a weak plane (ξ = 1). Without the joint's normal spring the block crept on at
/// ~0.003 dx per 1000 steps (its normal load carried half by the viscous Π_n of a block
/// slowly sinking into the joint), ~0.006 dx over the last third.
#[test]
fn a_block_below_the_friction_angle_stays() {
    for xi in [0.0, 1.0] {
        let (slip, late) = hold_on_incline(30.0, xi);
        eprintln!(
            "θ = 20°, φ = 30°, band ξ = {xi}: slip {:.2e} dx, of which {:.2e} dx in the last third",
            slip / DX,
            late / DX
        );
        assert!(slip.abs() < 0.05 * DX, "ξ = {xi}: the block moved {:.3} dx", slip / DX);
        assert!(
            late.abs() < 1e-4 * DX,
            "ξ = {xi}: the block still creeps, {:.2e} dx over the last 2000 steps",
            late / DX
        );
    }
}

/// The same block without friction slides: the test above can fail.
#[test]
fn a_frictionless_block_slides() {
    let (slip, _) = hold_on_incline(0.0, 0.0);
    assert!(slip.abs() > 0.5 * DX, "slip {:.3} dx", slip / DX);
}

/// Gravity at θ = 20° ramped in with heavy damping, then held for 6000 steps (0.4 s)
/// with light damping (20/s, which would let a free block slide at ~0.17 m/s): the
/// total slip of the upper block, and its slip over the last third.
fn hold_on_incline(friction: f64, xi: f64) -> (f64, f64) {
    let mut b = blocks(&Setup { friction, xi, ..Default::default() });
    b.settle(1500, 0, |b, s| b.gravity(20.0, s));
    b.solver.set_damping_coefficient(20.0);
    b.steps(4000);
    let before = b.slip();
    b.steps(2000);
    (b.slip(), b.slip() - before)
}

/// Measured acceleration of the upper block once the tangential part of gravity is on
/// (the normal part settled first, with damping).
fn sliding_acceleration(theta: f64, friction: f64, alpha: f64) -> f64 {
    let mut b = blocks(&Setup { friction, alpha, ..Default::default() });
    let ct = theta.to_radians().cos();
    let normal_only = |b: &mut Blocks, s: f64| {
        let g = [-s * G * ct * b.n[0], -s * G * ct * b.n[1]];
        b.load(g, g);
    };
    b.settle(800, 400, normal_only);
    b.damp(false);
    b.gravity(theta, 1.0);
    // Least-squares slope of the block's mean velocity along the joint over 0.02–0.12 s.
    let t0 = b.solver.time;
    let (mut ts, mut vs) = (Vec::new(), Vec::new());
    while b.solver.time - t0 < 0.12 {
        b.steps(1);
        if b.solver.time - t0 > 0.02 {
            ts.push(b.solver.time);
            vs.push(-b.velocity());
        }
    }
    let n = ts.len() as f64;
    let (mt, mv) = (ts.iter().sum::<f64>() / n, vs.iter().sum::<f64>() / n);
    let cov: f64 = ts.iter().zip(&vs).map(|(t, v)| (t - mt) * (v - mv)).sum();
    let var: f64 = ts.iter().map(|t| (t - mt) * (t - mt)).sum();
    cov / var
}

/// θ = 40° > φ_j = 30°: a = g(sin θ − cos θ tan φ_j) = 1.97 m/s², within 5%.
#[test]
fn a_block_above_the_friction_angle_slides_at_the_coulomb_acceleration() {
    let (theta, phi) = (40f64, 30f64);
    let expected = G * (theta.to_radians().sin() - theta.to_radians().cos() * phi.to_radians().tan());
    for alpha in [0.0, 17.0] {
        let a = sliding_acceleration(theta, phi, alpha);
        eprintln!(
            "θ = {theta}°, φ = {phi}°, α = {alpha}°: a = {a:.4} m/s² (analytic {expected:.4}, {:+.2}%)",
            100.0 * (a / expected - 1.0)
        );
        assert!((a / expected - 1.0).abs() < 0.05, "α = {alpha}°: a = {a} vs {expected}");
    }
}

/// Direct shear under normal stress σ_n (a body force pressing the upper block on the
/// lower one), the shear force ramped past the strength: the joint's shear traction
/// plateaus at c_j + σ_n tan φ_j. Returns (plateau τ, σ_n during the plateau).
fn direct_shear(alpha: f64, friction: f64, cohesion: f64) -> (f64, f64) {
    let mut b = blocks(&Setup { friction, cohesion, alpha, ..Default::default() });
    let a_n = 2.0 * G;
    let press = move |b: &mut Blocks, s: f64| b.load([-s * a_n * b.n[0], -s * a_n * b.n[1]], [0.0; 2]);
    b.settle(800, 400, press);
    b.damp(false);
    let sigma = b.mass_upper * a_n / b.length;
    let strength = cohesion + sigma * friction.to_radians().tan();
    // Shear load rising to twice the strength over 0.2 s.
    let a_max = 2.0 * strength * b.length / b.mass_upper;
    let t0 = b.solver.time;
    let (mut taus, mut sigmas) = (Vec::new(), Vec::new());
    let x0 = b.slip();
    while b.solver.time - t0 < 0.2 {
        let a_t = a_max * (b.solver.time - t0) / 0.2;
        let f = [a_t * b.t[0] - a_n * b.n[0], a_t * b.t[1] - a_n * b.n[1]];
        b.load(f, [0.0; 2]);
        b.steps(1);
        // The plateau: once the block has slid a tenth of a spacing.
        if b.slip() - x0 > 0.1 * DX {
            let (tau, sig) = b.joint_traction();
            taus.push(-tau);
            sigmas.push(sig);
        }
    }
    assert!(taus.len() > 100, "the block did not slide under twice its strength");
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    (mean(&taus), mean(&sigmas))
}

#[test]
fn direct_shear_plateaus_at_the_coulomb_strength() {
    let (phi, c) = (30.0f64, 2.0e3);
    let (tau, sigma) = direct_shear(0.0, phi, c);
    let nominal = 8.0 * DX * 2000.0 * 2.0 * G;
    let expected = c + sigma * phi.to_radians().tan();
    eprintln!(
        "direct shear: σ_n {sigma:.1} Pa (nominal {nominal:.1}), plateau τ {tau:.1} Pa vs c + σ_n tan φ = {expected:.1} ({:+.2}%)",
        100.0 * (tau / expected - 1.0)
    );
    assert!((sigma / nominal - 1.0).abs() < 0.02, "normal stress {sigma} vs {nominal}");
    assert!((tau / expected - 1.0).abs() < 0.05, "plateau {tau} vs {expected}");
}

/// The same cohesionless joint at 0°, 17° and 45° to the lattice: the same apparent
/// friction angle atan(τ/σ_n) within 2° (and of φ_j).
#[test]
fn the_apparent_friction_angle_does_not_depend_on_the_lattice() {
    let phi = 30.0f64;
    for alpha in [0.0, 17.0, 45.0] {
        let (tau, sigma) = direct_shear(alpha, phi, 0.0);
        let apparent = (tau / sigma).atan().to_degrees();
        eprintln!("joint at {alpha}° to the lattice: apparent friction angle {apparent:.2}° (φ_j = {phi}°)");
        assert!((apparent - phi).abs() < 2.0, "α = {alpha}°: {apparent}°");
    }
}

fn momentum(s: &Solver) -> ([f64; 2], f64) {
    let p = &s.model.particles;
    let (mut total, mut scale) = ([0.0; 2], 0.0);
    for i in 0..p.len() {
        total[0] += p.mass[i] * p.vx[i];
        total[1] += p.mass[i] * p.vy[i];
        scale += p.mass[i] * p.vx[i].hypot(p.vy[i]);
    }
    (total, scale)
}

/// Two free blocks (no walls, no body force) driven into each other and sliding across
/// an inclined joint with cohesion: total momentum stays constant to round-off, while
/// the joint slips (the Coulomb cap acts) and the lists are rebuilt.
#[test]
fn joint_contact_conserves_momentum() {
    let mut b = blocks(&Setup { alpha: 17.0, cohesion: 1.0e3, ..Default::default() });
    let m = &mut b.solver.model;
    let p = &mut m.particles;
    for i in 0..p.len() {
        p.kind[i] = Kind::Solid;
        p.wall[i] = None;
        let up = b.upper.binary_search(&i).is_ok();
        let s = if up { 1.0 } else { -0.6 };
        p.vx[i] = s * (2.0 * b.t[0] - 0.3 * b.n[0]);
        p.vy[i] = s * (2.0 * b.t[1] - 0.3 * b.n[1]);
    }
    m.external.clear();
    let mut s = Solver::new(b.solver.model.clone());
    let (p0, scale) = momentum(&s);
    let builds = s.nl.builds;
    let mut worst = 0.0f64;
    for _ in 0..500 {
        s.advance().expect("advance");
        let (p, _) = momentum(&s);
        worst = worst.max((p[0] - p0[0]).hypot(p[1] - p0[1]) / scale);
    }
    eprintln!("momentum drift {worst:.2e} of Σm|v|, {} list rebuilds", s.nl.builds - builds);
    assert!(s.nl.builds - builds >= 3, "the blocks should slide past several skins");
    assert!(worst < 1e-12, "momentum drift {worst:.3e}");
}

/// A stiff, strong joint (φ_j = 85°, c_j = 10 MPa: it never slips) hit by a sudden
/// shear velocity of 1 m/s, at the default Courant number and at the largest allowed
/// (1, which the joint's normal spring lowers to `joint_contact::MAX_CFL`): no
/// divergence, the time step stays the Courant step, and the motion stays bounded (no
/// energy gain).
#[test]
fn a_stiff_joint_stays_stable() {
    for cfl in [0.25, 1.0] {
        let mut b = blocks(&Setup { friction: 85.0, cohesion: 1.0e7, ..Default::default() });
        b.solver.model.cfl = cfl;
        let p = &mut b.solver.model.particles;
        for &i in &b.upper {
            p.vx[i] = b.t[0];
            p.vy[i] = b.t[1];
        }
        let e0 = b.solver.kinetic_energy();
        let m = &b.solver.model;
        let courant = cfl.min(iksph::physics::joint_contact::MAX_CFL) * m.kernel.h / (m.wave_speed + 1.0);
        let mut dt_min = f64::INFINITY;
        let mut e_max = 0.0f64;
        for _ in 0..3000 {
            b.steps(1);
            dt_min = dt_min.min(b.solver.dt);
            e_max = e_max.max(b.solver.kinetic_energy() + b.solver.strain_energy());
        }
        let slip = b.slip();
        eprintln!(
            "stiff joint, CFL {cfl}: dt_min/courant {:.3}, max energy / initial {:.3}, slip {:.3} dx",
            dt_min / courant,
            e_max / e0,
            slip / DX
        );
        assert!(dt_min > 0.99 * courant, "CFL {cfl}: time step fell to {dt_min:e} (Courant {courant:e})");
        assert!(e_max < 1.05 * e0, "CFL {cfl}: energy grew to {e_max:e} from {e0:e}");
        assert!(slip.abs() < 0.5 * DX, "CFL {cfl}: a joint with c_j = 10 MPa slipped {slip}");
    }
}

/// The shear history is carried over list rebuilds by (i, j): a sliding, rebuilding run
/// is bit-identical on 1 and 2 threads.
#[test]
fn joint_contact_is_bit_identical_for_one_and_two_threads() {
    let run = |threads: usize| {
        with_threads(threads, || {
            let mut b = blocks(&Setup { alpha: 17.0, ..Default::default() });
            b.gravity(40.0, 1.0);
            let p = &mut b.solver.model.particles;
            for &i in &b.upper {
                p.vx[i] = -b.t[0];
                p.vy[i] = -b.t[1];
            }
            let builds = b.solver.nl.builds;
            b.steps(400);
            assert!(b.solver.nl.builds > builds, "no rebuild");
            let p = &b.solver.model.particles;
            (p.x.clone(), p.y.clone(), p.vx.clone())
        })
    };
    assert!(run(1) == run(2), "1 and 2 threads differ");
}

/// A wedge on a cohesionless joint dipping 35° with φ_j = 30° slides at F = 1: the run
/// is `unstable_at_start`, and its message names the fissure and why (steeper than its
/// friction angle, no cohesion), as a user needs to act on it. The joints stick in the
/// geostatic state, so the block starts to slide within the level at F = 1, under the
/// adaptive damping: by 6,000 steps it has slipped less than the 0.1 m that is named
/// (half the 0.2 m collapse threshold), by 10,000 0.15 m.
#[test]
fn unstable_at_start_names_the_sliding_fissure() {
    let r = crate::common::run_study(
        "studies/validation/planar_wedge.yaml",
        &["fissures.cohesion=0", "run.max_steps=10000"],
    );
    let m = r.message();
    assert_eq!(r.status(), "unstable_at_start", "{m}");
    assert!(m.contains("fissure 0 (17.7 m long") && m.contains("steeper than its friction angle 30°"), "{m}");
}
