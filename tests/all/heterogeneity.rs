//! The Weibull fields reach the particles: each solid particle's E (through K and G),
//! c and σt follow the requested Weibull distribution, walls keep the material's
//! values, and a correlation length makes neighbours alike (issue 14 §4, issue 13).

use iksph::scene;
use iksph::sph::Kind;
use iksph::study::load_study_str;

const STUDY: &str = "name: het
seed: 7
scene: {kind: column, width: 10.0, height: 10.0, spacing: 0.1}
material:
  model: brittle
  density: 2500.0
  youngs_modulus: 1.0e9
  poisson_ratio: 0.25
  tensile_strength: 8.0e5
  cohesion: 2.5e5
  friction_angle: 35.0
gravity: 9.81
heterogeneity: {weibull_m: 10, properties: [youngs_modulus, cohesion, tensile_strength], mean_is: mean}
";

/// Mean and coefficient of variation.
fn mean_cv(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    (m, (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt() / m)
}

/// Correlation of each solid particle's value with that of its right-hand neighbour
/// (0.1 m away on the 100 × 100 lattice).
fn neighbour_correlation(x: &[f64], y: &[f64], v: &[f64]) -> f64 {
    let (m, cv) = mean_cv(v);
    let sd = cv * m;
    let key = |i: usize| ((x[i] * 10.0).round() as i64, (y[i] * 10.0).round() as i64);
    let at: std::collections::HashMap<(i64, i64), usize> = (0..v.len()).map(|i| (key(i), i)).collect();
    let (mut s, mut n) = (0.0, 0);
    for i in 0..v.len() {
        let (a, b) = key(i);
        if let Some(&j) = at.get(&(a + 1, b)) {
            s += (v[i] - m) * (v[j] - m);
            n += 1;
        }
    }
    s / n as f64 / (sd * sd)
}

struct Fields {
    x: Vec<f64>,
    y: Vec<f64>,
    e: Vec<f64>,
    c: Vec<f64>,
    t: Vec<f64>,
    wall_e: Vec<f64>,
}

fn fields(extra: &[String]) -> Fields {
    let loaded = load_study_str(STUDY, "het.yaml", extra).unwrap();
    let model = scene::build(&loaded.study, 11).unwrap().model;
    let p = &model.particles;
    let young = |i: usize| 9.0 * p.bulk[i] * p.shear[i] / (3.0 * p.bulk[i] + p.shear[i]);
    let solid: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Solid).collect();
    let wall: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Wall).collect();
    Fields {
        x: solid.iter().map(|&i| p.x[i]).collect(),
        y: solid.iter().map(|&i| p.y[i]).collect(),
        e: solid.iter().map(|&i| young(i)).collect(),
        c: solid.iter().map(|&i| p.cohesion[i]).collect(),
        t: solid.iter().map(|&i| p.tensile[i]).collect(),
        wall_e: wall.iter().map(|&i| young(i)).collect(),
    }
}

/// Weibull m = 10: CV = √(Γ(1.2)/Γ(1.1)² − 1) = 0.1203. With 10 000 independent
/// particles the mean's standard error is 0.12%, the CV's about 1%: bounds of 1% and
/// 5% are several standard errors, and far from a field left homogeneous (CV 0) or
/// drawn with the scale as the mean (+5%).
#[test]
fn per_particle_weibull_fields_reach_e_c_and_sigma_t() {
    let f = fields(&[]);
    assert_eq!(f.e.len(), 10_000);
    for (name, v, value) in [("E", &f.e, 1.0e9), ("c", &f.c, 2.5e5), ("σt", &f.t, 8.0e5)] {
        let (m, cv) = mean_cv(v);
        assert!((m / value - 1.0).abs() < 0.01, "{name}: mean {m}");
        assert!((cv / 0.1203 - 1.0).abs() < 0.05, "{name}: CV {cv}");
        let r = neighbour_correlation(&f.x, &f.y, v);
        assert!(r.abs() < 0.04, "{name}: neighbours independent, r = {r}");
    }
    // Independent properties: E and c uncorrelated.
    let (me, mc) = (mean_cv(&f.e).0, mean_cv(&f.c).0);
    let cross: f64 = f.e.iter().zip(&f.c).map(|(e, c)| (e / me - 1.0) * (c / mc - 1.0)).sum::<f64>()
        / f.e.len() as f64
        / 0.1203f64.powi(2);
    assert!(cross.abs() < 0.05, "E–c correlation {cross}");
    assert!(f.wall_e.iter().all(|e| (e / 1.0e9 - 1.0).abs() < 1e-12), "walls keep the material's E");
}

/// With ℓ = 1 m the same marginal (Weibull m = 10 about the mean; ≈ 64 independent
/// patches in 100 m², so the mean's standard error is ≈ 1.5%) and neighbours 0.1 m
/// apart correlated as exp(−0.2) = 0.82 (0.815 for the Weibull values).
#[test]
fn a_correlation_length_makes_neighbours_alike() {
    let f = fields(&["heterogeneity.correlation_length=1.0".to_string()]);
    for (name, v, value) in [("E", &f.e, 1.0e9), ("c", &f.c, 2.5e5), ("σt", &f.t, 8.0e5)] {
        let (m, cv) = mean_cv(v);
        assert!((m / value - 1.0).abs() < 0.06, "{name}: mean {m}");
        assert!(cv > 0.08 && cv < 0.16, "{name}: CV {cv}");
        let r = neighbour_correlation(&f.x, &f.y, v);
        assert!((r - 0.815).abs() < 0.05, "{name}: neighbour correlation {r}");
    }
    assert!(f.wall_e.iter().all(|e| (e / 1.0e9 - 1.0).abs() < 1e-12), "walls keep the material's E");
}

#[test]
fn a_negative_correlation_length_is_refused() {
    let e = load_study_str(STUDY, "het.yaml", &["heterogeneity.correlation_length=-1".to_string()]).unwrap_err();
    let text = e.to_string();
    assert!(text.contains("heterogeneity.correlation_length") && text.contains("≥ 0"), "{text}");
}
