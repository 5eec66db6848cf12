//! Tests of `fissures.rs` (kept apart to keep that file short).

use super::*;
use crate::random::dist::{Dist, RandomDist};
use crate::random::lcg::MINSTD_M;

fn spec(count: u64, length: Dist, dip: Dist, generator: FissureGenerator) -> Fissures {
    Fissures {
        density: None,
        count: Some(count),
        length: Some(length),
        dip: Some(dip),
        traces: Vec::new(),
        region: None,
        generator,
        friction_angle: Some(30.0),
        cohesion: Some(0.0),
        band: FissureBand::Joint,
    }
}

const BBOX: [[f64; 2]; 2] = [[0.0, 0.0], [509.0, 486.0]];
const GENERATORS: [FissureGenerator; 2] = [FissureGenerator::Lcg, FissureGenerator::Chacha];

fn normal(mean: f64, sd: f64) -> Dist {
    Dist::Random(RandomDist::Normal { mean, sd })
}

fn mean_sd(v: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let n = v.clone().count() as f64;
    let m = v.clone().sum::<f64>() / n;
    let var = v.map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, var.sqrt())
}

#[test]
fn count_is_q_times_s() {
    let mut s = spec(0, Dist::Constant(20.0), Dist::Constant(45.0), FissureGenerator::Chacha);
    s.count = None;
    // Table 1: Q = 10..40 fissures per 509 × 486 m².
    for q in [10.0, 20.0, 30.0, 40.0] {
        s.density = Some(q / (509.0 * 486.0));
        assert_eq!(generate(&s, BBOX, 1).unwrap().len(), q as usize);
    }
    // An explicit region overrides the bounding box; N = round(Q·S).
    s.density = Some(0.013);
    s.region = Some([[100.0, 50.0], [0.0, 0.0]]);
    assert_eq!(generate(&s, BBOX, 1).unwrap().len(), 65);
    s.density = None;
    s.count = Some(7);
    assert_eq!(generate(&s, BBOX, 1).unwrap().len(), 7);
    s.density = Some(1.0);
    assert!(generate(&s, BBOX, 1).is_err());
    s.density = None;
    s.count = None;
    assert!(generate(&s, BBOX, 1).is_err());
}

/// n = 100 000 fissures; the sample mean's standard error is sd/√n = 0.32% of sd and
/// the sample sd's ≈ sd/√(2n) = 0.22% of sd (normal). Tolerances 2% and 3% of sd are
/// > 6 standard errors. Truncation at 0 of N(20, 5) removes P = 3·10⁻⁵: negligible.
#[test]
fn lengths_and_dips_have_requested_statistics() {
    for g in GENERATORS {
        let s = spec(100_000, normal(20.0, 5.0), normal(37.5, 10.0), g);
        let f = generate(&s, BBOX, 5).unwrap();
        let (ml, sl) = mean_sd(f.iter().map(|f| f.length));
        let (md, sd) = mean_sd(f.iter().map(|f| f.dip));
        assert!((ml - 20.0).abs() < 0.02 * 5.0 && (sl - 5.0).abs() < 0.03 * 5.0, "{g:?} {ml} {sl}");
        assert!((md - 37.5).abs() < 0.02 * 10.0 && (sd - 10.0).abs() < 0.03 * 10.0, "{g:?} {md} {sd}");
        assert!(f.iter().all(|f| f.length > 0.0));
        // Centres uniform over the region: mean at the centre (SE = 509/√(12n) = 0.46 m).
        let (mx, _) = mean_sd(f.iter().map(|f| 0.5 * (f.x0 + f.x1)));
        let (my, _) = mean_sd(f.iter().map(|f| 0.5 * (f.y0 + f.y1)));
        assert!((mx - 254.5).abs() < 3.0 && (my - 243.0).abs() < 3.0, "{g:?} {mx} {my}");
    }
    // Heavy truncation still yields positive lengths.
    let s = spec(10_000, normal(1.0, 2.0), Dist::Constant(0.0), FissureGenerator::Chacha);
    assert!(generate(&s, BBOX, 1).unwrap().iter().all(|f| f.length > 0.0));
}

#[test]
fn end_points_follow_corrected_eq_12() {
    let uniform = Dist::Random(RandomDist::Uniform { min: 15.0, max: 60.0 });
    for g in GENERATORS {
        for f in generate(&spec(1000, normal(20.0, 5.0), uniform, g), BBOX, 3).unwrap() {
            let t = f.dip.to_radians();
            assert!((f.x1 - f.x0 - f.length * t.cos()).abs() < 1e-9);
            assert!((f.y1 - f.y0 - f.length * t.sin()).abs() < 1e-9);
            let (cx, cy) = (0.5 * (f.x0 + f.x1), 0.5 * (f.y0 + f.y1));
            assert!((0.0..=509.0).contains(&cx) && (0.0..=486.0).contains(&cy));
        }
    }
    let f = Fissure::from_centre(10.0, 20.0, 4.0, 30.0);
    assert!((f.y1 - 21.0).abs() < 1e-12 && (f.y0 - 19.0).abs() < 1e-12, "sin θ for y");
    assert!((f.x1 - 10.0 - 3f64.sqrt()).abs() < 1e-12);
    let v = Fissure::from_centre(0.0, 0.0, 2.0, 90.0);
    assert!(v.x0.abs() < 1e-12 && (v.y1 - 1.0).abs() < 1e-12);
}

/// The LCG path draws cx, cy from MINSTD's documented sequence (16807, 282475249, ...)
/// from x0 = run seed = 1, in the documented order.
#[test]
fn lcg_path_uses_documented_sequence_and_order() {
    let s = spec(1, Dist::Constant(10.0), Dist::Constant(0.0), FissureGenerator::Lcg);
    let f = generate(&s, [[0.0, 0.0], [100.0, 200.0]], 1).unwrap()[0];
    let cx = 100.0 * 16_807.0 / MINSTD_M as f64;
    let cy = 200.0 * 282_475_249.0 / MINSTD_M as f64;
    assert!((f.x0 - (cx - 5.0)).abs() < 1e-9 && (f.y0 - cy).abs() < 1e-9);
}

#[test]
fn same_seed_same_fissures() {
    for g in GENERATORS {
        let s = spec(50, normal(20.0, 5.0), normal(40.0, 10.0), g);
        assert_eq!(generate(&s, BBOX, 9).unwrap(), generate(&s, BBOX, 9).unwrap());
        assert_ne!(generate(&s, BBOX, 9).unwrap(), generate(&s, BBOX, 10).unwrap());
    }
    let a = spec(50, normal(20.0, 5.0), normal(40.0, 10.0), FissureGenerator::Lcg);
    let b = Fissures { generator: FissureGenerator::Chacha, ..a.clone() };
    assert_ne!(generate(&a, BBOX, 9).unwrap(), generate(&b, BBOX, 9).unwrap());
}

/// A regular grid of spacing `dx` covering [−w, w]².
fn lattice(w: f64, dx: f64) -> (Vec<f64>, Vec<f64>) {
    let n = (2.0 * w / dx) as usize + 1;
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for j in 0..n {
        for i in 0..n {
            x.push(-w + i as f64 * dx);
            y.push(-w + j as f64 * dx);
        }
    }
    (x, y)
}

/// One fissure of length L marks ≈ (2dL + πd²)/dx² particles: the stadium of radius d
/// around the segment, one particle per dx². Over uniformly random placements the mean
/// count of lattice points in a shape is exactly its area/dx², so the mean over 64
/// placements must be within 5% (the union of search discs is ≤ 3% narrower than the
/// stadium; placement noise ±2%). Each single placement at a generic dip must be
/// within 15% (measured: −12%…+8% at L = 5 dx, −4%…+3% at L = 40 dx). Lattice-
/// resonant dips are the exception: at L = 10 dx a horizontal fissure on a row marks 3
/// full rows (≈ 35 vs 25.8 particles, +36%; 45° reaches +28%), so dips that are
/// multiples of 45° are checked on the mean only (measured within −3.5%…+0.6%).
#[test]
fn one_fissure_marks_the_expected_band() {
    let dx = 0.5;
    let d = 1.1 * dx;
    let (x, y) = lattice(20.0, dx);
    let mut rng = rng_for(17, Stream::Sampling);
    for l_over_dx in [5.0, 10.0, 20.0, 40.0] {
        let l = l_over_dx * dx;
        let expected = (2.0 * d * l + std::f64::consts::PI * d * d) / (dx * dx);
        for dip in [0.0, 15.0, 33.0, 45.0, 60.0, 90.0, 128.0] {
            let mut sum = 0.0;
            let placements = 64;
            for _ in 0..placements {
                let cx = dx * rng.next_uniform();
                let cy = dx * rng.next_uniform();
                let f = Fissure::from_centre(cx, cy, l, dip);
                let count = mark(&[f], &x, &y, dx).iter().filter(|&&m| m).count() as f64;
                sum += count;
                if dip % 45.0 != 0.0 {
                    let err = count / expected - 1.0;
                    assert!(err.abs() < 0.15, "L {l} dip {dip}: {count} vs {expected:.1}");
                }
            }
            let err = sum / placements as f64 / expected - 1.0;
            assert!(err.abs() < 0.05, "L {l} dip {dip}: mean error {err:.3}");
        }
    }
}

#[test]
fn marking_radius_is_1_1_dx() {
    let f = Fissure::from_centre(0.0, 0.0, 2.0, 0.0);
    let x = [1.0 + 1.09, 1.0 + 1.11, 0.0, 0.0, -1.0 - 1.09, 0.3];
    let y = [0.0, 0.0, 1.09, 1.11, 0.0, -1.0];
    let m = mark(&[f], &x, &y, 1.0);
    assert_eq!(m, [true, false, true, false, true, true]);
    assert!(mark(&[], &x, &y, 1.0).iter().all(|&m| !m));
    // Far-away outliers do not blow up the grid, and nothing near them is marked.
    let (xs, ys) = ([0.0, 1e9], [0.0, -1e9]);
    assert_eq!(mark(&[f], &xs, &ys, 1.0), [true, false]);
}

/// 140 000 particles × 300 fissures of the paper's sizes: a paper-size marking marks
/// some particles and not all, the same way twice.
#[test]
fn marking_at_the_paper_size_is_deterministic() {
    let dx = 509.0 / 400.0;
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for j in 0..350 {
        for i in 0..400 {
            x.push(i as f64 * dx);
            y.push(j as f64 * dx);
        }
    }
    let bbox = [[0.0, 0.0], [509.0, 350.0 * dx]];
    let uniform = |min, max| Dist::Random(RandomDist::Uniform { min, max });
    let s = spec(300, uniform(10.0, 40.0), uniform(15.0, 60.0), FissureGenerator::Chacha);
    let f = generate(&s, bbox, 4).unwrap();
    // (Its speed is for `iksph bench`, not a timed test: a busy machine is no bug.)
    let m = mark(&f, &x, &y, dx);
    assert!(m.iter().any(|&v| v) && m.iter().any(|&v| !v));
    assert_eq!(m, mark(&f, &x, &y, dx), "deterministic");
}

#[test]
fn segment_crossing_cases() {
    let f = Fissure::from_centre(0.0, 0.0, 2.0, 0.0); // (−1, 0)–(1, 0)
    assert!(segment_crosses(&f, (0.0, -1.0), (0.0, 1.0)));
    assert!(segment_crosses(&f, (0.5, 1.0), (-0.5, -1.0)));
    assert!(!segment_crosses(&f, (0.0, 0.5), (0.0, 1.0)), "same side");
    assert!(!segment_crosses(&f, (2.0, -1.0), (2.0, 1.0)), "beyond the tip");
    assert!(segment_crosses(&f, (1.0, -1.0), (1.0, 1.0)), "through the tip");
    assert!(segment_crosses(&f, (0.0, 0.0), (0.0, 1.0)), "touching");
    assert!(segment_crosses(&f, (-2.0, 0.0), (0.0, 0.0)), "collinear overlap");
    assert!(!segment_crosses(&f, (-3.0, 0.0), (-2.0, 0.0)), "collinear apart");
}

/// A fissure across a body: every pair of unmarked particles within the kernel support
/// 2h (h = 1.3 dx) on opposite sides of its line is detected by `segment_crosses`, and
/// no pair on one side is.
#[test]
fn a_fissure_across_the_body_separates_intact_pairs() {
    let dx = 1.0;
    let (x, y) = lattice(15.0, dx);
    let f = Fissure::from_centre(0.3, 0.2, 60.0, 33.0);
    let marked = mark(&[f], &x, &y, dx);
    let side = |i: usize| orient((f.x0, f.y0), (f.x1, f.y1), (x[i], y[i])) > 0.0;
    let (mut across, r2) = (0, (2.0 * 1.3 * dx).powi(2));
    for i in (0..x.len()).filter(|&i| !marked[i]) {
        for j in (i + 1..x.len()).filter(|&j| !marked[j]) {
            if (x[i] - x[j]).powi(2) + (y[i] - y[j]).powi(2) > r2 {
                continue;
            }
            let crosses = segment_crosses(&f, (x[i], y[i]), (x[j], y[j]));
            assert_eq!(crosses, side(i) != side(j), "pair {i} {j}");
            across += usize::from(crosses);
        }
    }
    assert!(across > 0, "intact pairs within 2h across the band exist");
}

/// Traces placed by hand come after the random fissures, with end points by Eq. 12, and
/// do not change the random draws (a study that adds one keeps its other fissures).
#[test]
fn traces_follow_the_random_fissures_unchanged() {
    let mut s = spec(3, Dist::Constant(10.0), normal(45.0, 5.0), FissureGenerator::Chacha);
    let random = generate(&s, BBOX, 7).unwrap();
    s.traces = vec![Trace { centre: [100.0, 50.0], length: 4.0, dip: 30.0 }];
    let all = generate(&s, BBOX, 7).unwrap();
    assert_eq!(all.len(), 4);
    assert_eq!(&all[..3], &random[..]);
    let t = all[3];
    assert!((t.x0 - (100.0 - 2.0 * 30f64.to_radians().cos())).abs() < 1e-12);
    assert!((t.y1 - (50.0 + 2.0 * 30f64.to_radians().sin())).abs() < 1e-12);
    assert_eq!((t.length, t.dip), (4.0, 30.0));
    // Traces alone: no random fissure, and no length or dip needed.
    let only = Fissures { count: None, length: None, dip: None, ..s };
    assert_eq!(generate(&only, BBOX, 7).unwrap(), vec![t]);
}
