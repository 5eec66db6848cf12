//! Crack-tip strength that converges with spacing (issue 11 §2,
//! `physics::nonlocal_strength`): a centre-cracked plate in uniaxial tension,
//! `studies/validation/crack_plate.yaml` (36 mm square, 2a = 12 mm, σt = 8 MPa,
//! ℓ = 2 mm, so K_Ic = σt√(πℓ) = 0.634 MPa√m).

use crate::common::{figure, run_study, with_threads};

const PLATE: &str = "studies/validation/crack_plate.yaml";
const TENSILE_STRENGTH: f64 = 8.0e6;

/// The remote stress the plate carried without a crack (the brittle failure load),
/// after checking that it broke in tension and the load dropped.
fn failure_stress(overrides: &[&str]) -> f64 {
    let r = run_study(PLATE, overrides);
    assert_eq!(r.status(), "ok", "{}", r.outcome.message());
    let (tensile, shear, _) = iksph::run::crack_counts(&r.solver.model.particles);
    assert!(tensile > 0 && shear == 0, "{tensile} tensile, {shear} shear cracks: {overrides:?}");
    assert!(figure(&r, "final_stress") < 0.6 * figure(&r, "peak_stress"), "no drop after the peak: {overrides:?}");
    figure(&r, "stress_at_first_crack")
}

/// At spacings 1, 0.8 and 0.667 mm (ℓ = 2, 2.5 and 3 dx) the failure stress changes
/// by less than 10% between the two finest, where the local criterion's falls like
/// dx^0.4 (README "Crack-tip strength"). Orientation: LEFM with the secant width
/// correction gives 4.30 MPa, the criterion's own continuum answer for a periodic row
/// of such cracks 4.0 MPa. The SPH crack, a band of removed particles 2.2 dx high and
/// 1.1 dx longer at each end, is longer and blunter than the line crack and fails
/// lower (3.41, 3.53, 3.58 MPa at these spacings; the local criterion 2.38, 1.74,
/// 1.86 MPa): the finest must lie between 75% and 105% of 4.0 MPa, which ℓ read as
/// 2L or L/2 (a factor √2 either way) would leave. (Before the joint contact's normal
/// spring the crack faces pushed each other open and it failed at 2.76–2.91 MPa.)
#[test]
fn centre_cracked_plate_strength_converges_with_spacing() {
    let s: Vec<f64> =
        ["0.001", "0.0008", "0.000666667"].iter().map(|dx| failure_stress(&[&format!("scene.spacing={dx}")])).collect();
    let change = (s[2] - s[1]).abs() / s[2];
    assert!(change < 0.10, "failure stress {s:?} Pa: {:.1}% between the two finest", 100.0 * change);
    let continuum = 4.0e6;
    assert!(s[2] > 0.75 * continuum && s[2] < 1.05 * continuum, "finest {:.3e} Pa vs {continuum:.3e} Pa", s[2]);
}

/// Without the crack the averaged stress is the uniform stress: the plate fails at σt
/// within 5%.
#[test]
fn uncracked_plate_fails_at_the_tensile_strength() {
    let s = failure_stress(&["fissures=null"]);
    let error = (s - TENSILE_STRENGTH) / TENSILE_STRENGTH;
    assert!(error.abs() < 0.05, "uncracked plate failed at {s:.4e} Pa ({:+.1}% of σt)", 100.0 * error);
}

/// The averaging is a gather over a sorted list: one and two threads give the same
/// bits, and the effect is listed only when asked for.
#[test]
fn nonlocal_strength_is_deterministic_and_listed() {
    let run = |threads| with_threads(threads, || run_study(PLATE, &[]));
    let (a, b) = (run(1), run(2));
    let (pa, pb) = (&a.solver.model.particles, &b.solver.model.particles);
    assert_eq!(a.solver.step, b.solver.step);
    assert!(pa.x == pb.x && pa.y == pb.y && pa.state == pb.state && pa.txx == pb.txx, "1 and 2 threads differ");
    assert_eq!(figure(&a, "peak_stress").to_bits(), figure(&b, "peak_stress").to_bits());
    let listed =
        |r: &iksph::run::RunResult| r.solver.effects.names(&r.solver.model).contains(&"nonlocal_strength".into());
    assert!(listed(&a));
    let local = run_study(PLATE, &["fracture.nonlocal_length=null", "scene.max_strain=0.00005"]);
    assert!(!listed(&local));
}

/// ℓ below two spacings cannot be resolved: a clear error naming the key and the range.
#[test]
fn a_nonlocal_length_below_two_spacings_is_refused() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sets = vec!["fracture.nonlocal_length=0.0015".to_string()];
    let e = iksph::study::load_study(&root.join(PLATE), &sets).expect_err("refused").to_string();
    assert!(e.contains("fracture.nonlocal_length = 0.0015 is out of range: allowed 0.002 ≤ ℓ"), "{e}");
}

/// The coarse-grained average (`fracture.nonlocal_block`, `solver::nonlocal_blocks`)
/// judges the cracked plate like the exact one: with ℓ = 6 mm (R = 7 dx) and 2 × 2
/// blocks the first crack and the peak come within 3% of the exact average's (measured:
/// the same first-crack row, peak +0.3%), the effect is listed under its own name,
/// and a block size without a nonlocal length is refused.
#[test]
fn blocks_break_the_cracked_plate_like_the_exact_average() {
    let run = |block: &str| run_study(PLATE, &["fracture.nonlocal_length=0.006", block]);
    let (exact, blocks) = (run("fracture.nonlocal_block=1"), run("fracture.nonlocal_block=2"));
    for name in ["stress_at_first_crack", "peak_stress"] {
        let (e, b) = (figure(&exact, name), figure(&blocks, name));
        assert!((b - e).abs() < 0.03 * e, "{name}: blocks {b:.4e} Pa, exact {e:.4e} Pa");
    }
    let names = |r: &iksph::run::RunResult| r.solver.effects.names(&r.solver.model);
    assert!(names(&exact).contains(&"nonlocal_strength".into()));
    assert!(names(&blocks).contains(&"nonlocal_strength_blocks".into()));
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sets = vec!["fracture.nonlocal_length=null".to_string(), "fracture.nonlocal_block=2".to_string()];
    let e = iksph::study::load_study(&root.join(PLATE), &sets).expect_err("refused").to_string();
    assert!(e.contains("fracture.nonlocal_block is given without fracture.nonlocal_length"), "{e}");
    let sets = vec!["fracture.nonlocal_block=0".to_string()];
    let e = iksph::study::load_study(&root.join(PLATE), &sets).expect_err("refused").to_string();
    assert!(e.contains("fracture.nonlocal_block = 0 is out of range"), "{e}");
}

/// The failure bound of the nonlocal average (`physics::failure_bound`,
/// `solver::failure_screen`) changes nothing but the cost: the cracked plate pulled past
/// its first cracks with the bound and without it has the same bits at every step, in
/// the exact form (the shipped ℓ = 2 mm) and over blocks (ℓ = 6 mm, 2 × 2 blocks),
/// while the bound forms fewer than half the averages (most of the plate is far from σt).
#[test]
fn the_failure_bound_changes_nothing_but_the_cost() {
    let exact: &[&str] = &[];
    for sets in [exact, &["fracture.nonlocal_length=0.006", "fracture.nonlocal_block=2"]] {
        let (with, without) = bounded_and_unbounded(sets);
        assert!(with > 0 && 2 * with < without, "{sets:?}: {with} averages formed with the bound, {without} without");
    }
}

/// The averages formed with and without the bound over the same steps, after checking
/// that both runs agree bit for bit.
fn bounded_and_unbounded(sets: &[&str]) -> (u64, u64) {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let loaded = iksph::study::load_study(&root.join(PLATE), &sets).expect("plate study");
    let spec = iksph::study::expand(&loaded).expect("expands").remove(0);
    let solver = |bounded: bool| {
        let mut s = iksph::solver::Solver::new(iksph::scene::build(&spec.study, spec.seed).expect("scene").model);
        if !bounded {
            s.average_without_bound();
        }
        s
    };
    let (mut bounded, mut unbounded) = (solver(true), solver(false));
    let mut cracked_at = None;
    for step in 0..40_000u64 {
        bounded.advance().expect("bounded run");
        unbounded.advance().expect("unbounded run");
        let (a, b) = (&bounded.model.particles, &unbounded.model.particles);
        assert!(
            a.state == b.state && a.x == b.x && a.txx == b.txx && a.p == b.p,
            "{sets:?}, step {step}: the runs differ"
        );
        let (tensile, shear, _) = iksph::run::crack_counts(a);
        if cracked_at.is_none() && tensile + shear > 0 {
            cracked_at = Some(step);
        }
        if cracked_at.is_some_and(|c| step > c + 300) {
            break;
        }
    }
    assert!(cracked_at.is_some(), "{sets:?}: the plate never cracked");
    (bounded.averages_formed, unbounded.averages_formed)
}
