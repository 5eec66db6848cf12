//! The two ξ couplings (Eq. 6 and its pairwise variant) and fissure cuts, checked on
//! models with no gravity and no walls, where total linear momentum must be constant
//! if and only if every pair force is antisymmetric.

use iksph::scene;
use iksph::solver::Solver;
use iksph::sph::{Kind, State};
use iksph::study::{expand, load_study_str};

/// A 20 × 20 brittle block, weak in tension, with no gravity: the column scene's walls
/// are stripped afterwards so nothing external acts.
const BOX: &str = r#"
name: momentum-box
seed: 3
scene: {kind: column, width: 0.2, height: 0.2, spacing: 0.01}
material:
  model: brittle
  density: 2500.0
  youngs_modulus: 1.0e9
  poisson_ratio: 0.25
  tensile_strength: 2.0e5
  cohesion: 1.0e6
  friction_angle: 30.0
gravity: 0.0
numerics: {damping: none, artificial_stress: 0.3}
run: {until: {end_time: 1.0}}
"#;

const STRETCH: f64 = 40.0;

/// The model of a column study with its walls (and monitors) removed: nothing
/// external acts on the solid.
fn wall_less_model(yaml: &str, sets: &[String]) -> iksph::solver::Model {
    let loaded = load_study_str(yaml, "test.yaml", sets).unwrap_or_else(|e| panic!("{e}"));
    let spec = &expand(&loaded).unwrap()[0];
    let mut m = scene::build(&spec.study, spec.seed).expect("scene").model;
    let solids: Vec<usize> = (0..m.particles.len()).filter(|&i| m.particles.kind[i] == Kind::Solid).collect();
    m.particles.permute(&solids);
    m.monitors.clear();
    m
}

/// The block without its walls, moving as a whole at (U, V) while stretching in y and
/// shearing, so that particles break in tension within a few hundred steps.
fn stretched_box(coupling: &str) -> Solver {
    let sets = [format!("fracture.coupling={coupling}"), "fracture.damaged=contact".to_string()];
    let mut m = wall_less_model(BOX, &sets);
    let p = &mut m.particles;
    for i in 0..p.len() {
        let (x, y) = (p.x[i] - 0.1, p.y[i] - 0.1);
        // Stretching rate ∂vy/∂y = 2A·max(y, 0): the upper rows break first, the lower
        // half not at all. (A pattern symmetric about the middle would cancel Eq. 6's
        // one-sided forces between its two halves and hide them.)
        p.vx[i] = 0.7 + 3.0 * y;
        p.vy[i] = -0.4 + STRETCH * y.max(0.0).powi(2) + 2.0 * x;
        // A deviatoric prestress below both strengths, kept by the intact core: what
        // Eq. 6 taken literally makes one-sided at a broken neighbour.
        p.txx[i] = 1.0e5;
        p.tyy[i] = -1.0e5;
    }
    Solver::new(m)
}

fn momentum(s: &Solver) -> ([f64; 2], f64) {
    let p = &s.model.particles;
    let mut total = [0.0; 2];
    let mut scale = 0.0;
    for i in 0..p.len() {
        total[0] += p.mass[i] * p.vx[i];
        total[1] += p.mass[i] * p.vy[i];
        scale += p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]).sqrt();
    }
    (total, scale)
}

/// Runs 600 steps and returns the largest momentum change relative to Σ m|v| at the
/// start, and the number of broken particles at the end.
fn momentum_drift(coupling: &str) -> (f64, usize) {
    let mut s = stretched_box(coupling);
    let (p0, scale) = momentum(&s);
    let mut worst = 0.0f64;
    for _ in 0..600 {
        s.advance().expect("advance");
        let (p, _) = momentum(&s);
        worst = worst.max(((p[0] - p0[0]).powi(2) + (p[1] - p0[1]).powi(2)).sqrt() / scale);
    }
    let broken = s.model.particles.state.iter().filter(|&&st| matches!(st, State::Tensile | State::Shear)).count();
    eprintln!(
        "{coupling}: momentum drift {worst:.3e} of Σm|v|, {broken} of {} particles broken",
        s.model.particles.len()
    );
    (worst, broken)
}

/// `pairwise` weights each pair by ξ_i·ξ_j (and broken pairs keep only the symmetric
/// compressive contact): linear momentum is conserved to round-off while particles break.
#[test]
fn pairwise_coupling_conserves_momentum_while_particles_break() {
    let (drift, broken) = momentum_drift("pairwise");
    assert!((20..380).contains(&broken), "{broken} of 400 broke: the test would not exercise ξ at an interface");
    assert!(drift < 1e-12, "pairwise momentum drift {drift:.3e}");
}

/// `paper` (Eq. 6 literally, ξ_i in particle i's own sums) breaks Newton's third law as
/// soon as a particle is damaged: the same box gains or loses momentum. This is the
/// README's statement, and it shows the test above can fail.
#[test]
fn paper_coupling_does_not_conserve_momentum() {
    let (drift, broken) = momentum_drift("paper");
    assert!(broken >= 20, "only {broken} particles broke");
    assert!(drift > 1e-6, "paper momentum drift {drift:.3e} (expected visible non-conservation)");
}

/// One fissure longer than the block, horizontal, centred at mid-height: it crosses the
/// whole body, so no intact pair may straddle it and the two halves do not hold together.
const CUT_BLOCK: &str = r#"
name: cut-block
seed: 5
scene: {kind: column, width: 0.2, height: 0.2, spacing: 0.01}
material: {model: elastic, density: 2500.0, youngs_modulus: 1.0e9, poisson_ratio: 0.25}
gravity: 0.0
fissures:
  count: 1
  length: 0.6
  dip: 0.0
  region: [[0.0999, 0.1], [0.1001, 0.1001]]
  friction_angle: 30.0
  cohesion: 0.0
numerics: {damping: none}
run: {until: {end_time: 1.0}}
"#;

fn cut_block(with_fissure: bool) -> Solver {
    let sets = if with_fissure { vec![] } else { vec!["fissures=null".to_string()] };
    Solver::new(wall_less_model(CUT_BLOCK, &sets))
}

#[test]
fn a_fissure_crossing_the_body_cuts_every_intact_pair_across_it() {
    let s = cut_block(true);
    let p = &s.model.particles;
    let fissure_y = s.model.fissures[0].y0;
    assert!((s.model.fissures[0].y1 - fissure_y).abs() < 1e-12 && (fissure_y - 0.1).abs() < 1e-3);
    let across = |&(i, j): &(usize, usize)| (p.y[i] - fissure_y) * (p.y[j] - fissure_y) < 0.0;
    let straddling = s.intact_pairs().iter().filter(|pair| across(pair)).count();
    assert_eq!(straddling, 0, "intact pairs interact across the fissure");
    // The same block without the fissure has many such pairs (the check can fail).
    let whole = cut_block(false);
    let q = &whole.model.particles;
    let across_whole = whole.intact_pairs().iter().filter(|&&(i, j)| (q.y[i] - 0.1) * (q.y[j] - 0.1) < 0.0).count();
    assert!(across_whole > 100, "{across_whole}");
}

/// Pull the two halves apart: across a fissure they separate freely (the contact term
/// only pushes), while the intact block holds together and rebounds.
#[test]
fn a_fissure_transmits_no_tension() {
    let gap_after = |with_fissure: bool| {
        let mut s = cut_block(with_fissure);
        let p = &mut s.model.particles;
        for i in 0..p.len() {
            p.vy[i] = if p.y[i] > 0.1 { 0.5 } else { -0.5 };
        }
        // Intact, the halves form a free–free bar of length 0.2 m: after one crossing
        // time (half its period) their velocities have reversed.
        let crossing = 0.2 / s.model.wave_speed;
        while s.time < crossing {
            s.advance().expect("advance");
        }
        let p = &s.model.particles;
        let mean_vy = |upper: bool| {
            let v: Vec<f64> = (0..p.len()).filter(|&i| (p.y_ref[i] > 0.1) == upper).map(|i| p.vy[i]).collect();
            v.iter().sum::<f64>() / v.len() as f64
        };
        mean_vy(true) - mean_vy(false)
    };
    let (cut, intact) = (gap_after(true), gap_after(false));
    assert!((cut - 1.0).abs() < 0.05, "halves across a fissure should keep separating at 1 m/s: {cut}");
    assert!(intact < 0.5, "the intact block should hold together: {intact}");
}
