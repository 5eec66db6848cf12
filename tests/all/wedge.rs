//! Planar sliding on one daylighting joint against limit equilibrium (Hoek & Bray, *Rock
//! Slope Engineering*, ch. 6): `studies/validation/planar_wedge.yaml`, a 10 m high 60°
//! slope cut by one joint dipping θ = 35° from 1 m up the face to the crest surface.
//!
//! For a wedge of weight W on a joint of length L (per metre of slope):
//! * strength reduction gives FS = (c_j L + W cos θ tan φ_j) / (W sin θ);
//! * gravity increase scales W and leaves c_j: the critical factor is
//!   k = c_j L / (W (sin θ − cos θ tan φ_j)), infinite when θ ≤ φ_j or c_j = 0 with
//!   θ > φ_j the wedge slides at every factor (`unstable_at_start`).
//!
//! W and L are worked out here from the study's geometry, not copied from it. The rock
//! is elastic in every test (only the joint can fail), at a spacing of 0.66 m (a third
//! of the 2 m foundation) to keep the tests short; the README's "Joints" section gives
//! the figures at the shipped 0.5 m.

use crate::common::run_study;
use iksph::run::RunResult;
use iksph::solver::RunStatus;

const WEDGE: &str = "studies/validation/planar_wedge.yaml";
/// Elastic rock: the joint alone carries the factor.
const ELASTIC_ROCK: [&str; 5] = [
    "material.model=elastic",
    "material.cohesion=null",
    "material.friction_angle=null",
    "material.dilation_angle=null",
    "scene.spacing=0.66",
];

/// The wedge of the study: its weight W (N/m) and joint length L (m) under the face and
/// crest, for the slope (toe at x = 4 on a 2 m base, 10 m high, 60°) and a joint
/// through (11.004, 7.5) dipping 35°.
fn wedge() -> (f64, f64) {
    let (toe, base, height, angle, density, g) = (4.0, 2.0, 10.0, 60f64.to_radians(), 2500.0, 9.81);
    let (cx, cy, dip) = (11.004_015, 7.5, 35f64.to_radians());
    let crest_y = base + height;
    // Joint: (cx, cy) + s (cos θ, sin θ); face: x = toe + (y − base)/tan β.
    let on_joint = |y: f64| cx + (y - cy) / dip.tan();
    let face = |y: f64| toe + (y - base) / angle.tan();
    // Where the joint meets the face: on_joint(y) = face(y).
    let y_face = (cx - cy / dip.tan() - toe + base / angle.tan()) / (1.0 / angle.tan() - 1.0 / dip.tan());
    let a = [face(y_face), y_face];
    let b = [face(crest_y), crest_y];
    let c = [on_joint(crest_y), crest_y];
    let area = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])).abs();
    let length = (c[0] - a[0]).hypot(c[1] - a[1]);
    (density * g * area, length)
}

fn sf(r: &RunResult) -> (f64, f64) {
    let s = r.stability.as_ref().expect("a stability analysis");
    (s.sf_low.expect("sf_low"), s.sf_high.expect("sf_high"))
}

fn overrides<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    ELASTIC_ROCK.iter().copied().chain(extra.iter().copied()).collect()
}

/// The wedge's own numbers, so that a wrong geometry here cannot hide behind the runs:
/// the study's header gives W = 844.9 kN/m and L = 15.69 m.
#[test]
fn the_wedge_geometry_is_the_studys() {
    let (w, l) = wedge();
    assert!((w / 844.9e3 - 1.0).abs() < 2e-3, "W = {w}");
    assert!((l / 15.69 - 1.0).abs() < 2e-3, "L = {l}");
}

/// Elastic rock on a cohesionless joint steeper than φ_j: the wedge slides at F = 1.
/// (While the geostatic state formed, the joint used to slip already, and every level
/// took the 2.6 m slide for elastic displacement: `no_failure`.) With φ_j above the dip
/// the same wedge stands at every factor.
#[test]
fn a_cohesionless_joint_slides_when_steeper_than_its_friction_and_holds_when_flatter() {
    // 9000 steps: the slide, damped, passes the 0.1 m that names the fissure.
    let r = run_study(WEDGE, &overrides(&["fissures.cohesion=0", "run.max_steps=9000"]));
    assert_eq!(r.status(), RunStatus::UnstableAtStart, "φ_j = 30° under a 35° joint: {}", r.message());
    assert!(r.message().contains("steeper than its friction angle 30°"), "{}", r.message());
    let r = run_study(
        WEDGE,
        &overrides(&[
            "fissures.cohesion=0",
            "fissures.friction_angle=40",
            "analysis.max_factor=4",
            "run.max_steps=6000",
        ]),
    );
    assert_eq!(r.status(), RunStatus::NoFailure, "φ_j = 40° under a 35° joint: {}", r.message());
}

/// Strength reduction divides c_j and tan φ_j; in elastic rock (accepted: the joint is
/// what has strength) it finds the limit-equilibrium FS within 3% (measured −2.3%).
#[test]
fn strength_reduction_of_the_wedge_in_elastic_rock_is_hoek_brays_fs() {
    let (w, l) = wedge();
    let (theta, phi, c) = (35f64.to_radians(), 30f64.to_radians(), 2.0e4);
    let fs = (c * l + w * theta.cos() * phi.tan()) / (w * theta.sin());
    let r = run_study(
        WEDGE,
        &overrides(&[
            "analysis.method=strength_reduction",
            "analysis.start=1.3",
            "analysis.step=0.1",
            "analysis.tolerance=0.03",
        ]),
    );
    assert_eq!(r.status(), RunStatus::Ok, "{}", r.message());
    let (low, high) = sf(&r);
    eprintln!("wedge by strength reduction: [{low}, {high}] against FS = {fs:.4}");
    assert!(low <= fs * 1.01 && high >= fs * 0.97, "bracket [{low}, {high}] against FS = {fs:.4}");
}

/// Gravity increase sees only the cohesion: k = c_j L / (W (sin θ − cos θ tan φ_j)).
/// It magnifies any deficit of the joint's strength about fourfold (the denominator is
/// the small difference of two terms), so at 0.66 m it lies 6–7% low (−4.9% at 0.5 m);
/// 8% still catches a wrong factor or sign.
#[test]
fn gravity_increase_on_the_cohesive_wedge_is_hoek_brays_critical_factor() {
    let (w, l) = wedge();
    let (theta, phi, c) = (35f64.to_radians(), 30f64.to_radians(), 2.0e4);
    let k = c * l / (w * (theta.sin() - theta.cos() * phi.tan()));
    let r = run_study(WEDGE, &overrides(&["analysis.start=3.0", "analysis.step=0.25", "analysis.tolerance=0.05"]));
    assert_eq!(r.status(), RunStatus::Ok, "{}", r.message());
    let (low, high) = sf(&r);
    eprintln!("wedge by gravity increase: [{low}, {high}] against k = {k:.4}");
    assert!(low <= k * 1.02 && high >= k * 0.92, "bracket [{low}, {high}] against k = {k:.4}");
}
