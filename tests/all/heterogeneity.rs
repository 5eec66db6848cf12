//! The Weibull fields reach the particles: each solid particle's E (through K and G),
//! c and σt follow the requested Weibull distribution, walls keep the material's
//! values, and a correlation length makes neighbours alike; with one, a slope built at
//! two spacings has the same rock where their particles coincide, and its fissures are
//! the same at any spacing.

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
heterogeneity: {weibull_m: 10, properties: [youngs_modulus, cohesion, tensile_strength], mean_is: mean, correlation_length: 0}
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
/// apart correlated as exp(−0.2) = 0.82 (0.815 for the Weibull values), a little more
/// between the field's nodes ℓ/16 apart (0.87 on average, `random::gaussian_field`):
/// between 0.80 and 0.92, against 0 per particle.
#[test]
fn a_correlation_length_makes_neighbours_alike() {
    let f = fields(&["heterogeneity.correlation_length=1.0".to_string()]);
    for (name, v, value) in [("E", &f.e, 1.0e9), ("c", &f.c, 2.5e5), ("σt", &f.t, 8.0e5)] {
        let (m, cv) = mean_cv(v);
        assert!((m / value - 1.0).abs() < 0.06, "{name}: mean {m}");
        assert!(cv > 0.08 && cv < 0.16, "{name}: CV {cv}");
        let r = neighbour_correlation(&f.x, &f.y, v);
        assert!(r > 0.80 && r < 0.92, "{name}: neighbour correlation {r}");
    }
    assert!(f.wall_e.iter().all(|e| (e / 1.0e9 - 1.0).abs() < 1e-12), "walls keep the material's E");
}

#[test]
fn a_negative_correlation_length_is_refused() {
    let e = load_study_str(STUDY, "het.yaml", &["heterogeneity.correlation_length=-1".to_string()]).unwrap_err();
    let text = e.to_string();
    assert!(text.contains("heterogeneity.correlation_length") && text.contains("≥ 0"), "{text}");
}

#[test]
fn a_study_without_a_correlation_length_is_refused() {
    let without = STUDY.replace(", correlation_length: 0}", "}");
    assert_ne!(without, STUDY);
    let text = load_study_str(&without, "het.yaml", &[]).unwrap_err().to_string();
    assert!(text.contains("het.yaml:13: heterogeneity.correlation_length is required"), "{text}");
}

/// A slope (60°, so its outline is not a whole number of spacings wide: its lattice
/// box moves with the spacing) with fissures and a correlated field.
const SLOPE: &str = "name: het-slope
seed: 5
scene: {kind: slope, height: 8.0, angle: 60.0, crest: 3.0, toe: 2.0, base: 3.0, spacing: 0.75}
material:
  model: brittle
  density: 2000.0
  youngs_modulus: 1.0e9
  poisson_ratio: 0.2
  tensile_strength: 1.244e5
  cohesion: 3.8875e4
  friction_angle: 35.0
gravity: 9.81
heterogeneity: {weibull_m: 10, properties: [youngs_modulus, cohesion], mean_is: mean, correlation_length: 2.0}
fissures: {count: 4, length: {normal: {mean: 2.0, sd: 0.5}}, dip: {uniform: {min: 0.0, max: 90.0}}, friction_angle: 30, cohesion: 0}
";

fn slope_at(spacing: &str, extra: &[&str]) -> iksph::solver::Model {
    let mut sets = vec![format!("scene.spacing={spacing}")];
    sets.extend(extra.iter().map(|s| s.to_string()));
    let loaded = load_study_str(SLOPE, "slope.yaml", &sets).unwrap();
    scene::build(&loaded.study, 21).unwrap().model
}

/// Solid particles' cohesion by their exact position.
fn cohesion_by_position(m: &iksph::solver::Model) -> std::collections::HashMap<(u64, u64), f64> {
    let p = &m.particles;
    (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Solid)
        .map(|i| ((p.x[i].to_bits(), p.y[i].to_bits()), p.cohesion[i]))
        .collect()
}

/// One seed, the slope at 0.75 m and at 0.25 m: the lattices' cell centres coincide at
/// every coarse particle ((i + ½)·0.75 = (3i + 1 + ½)·0.25, exact in binary), and there
/// the cohesion is the same, bit for bit: one rock mass at both spacings. With one
/// draw per particle (ℓ = 0) the same particles differ (the negative control).
#[test]
fn a_slope_at_two_spacings_has_the_same_rock_where_particles_coincide() {
    let shared = |extra: &[&str]| {
        let (coarse, fine) = (slope_at("0.75", extra), slope_at("0.25", extra));
        let (c, f) = (cohesion_by_position(&coarse), cohesion_by_position(&fine));
        c.iter().filter_map(|(k, v)| f.get(k).map(|w| (*v, *w))).collect::<Vec<_>>()
    };
    let pairs = shared(&[]);
    let coarse_count = cohesion_by_position(&slope_at("0.75", &[])).len();
    assert_eq!(pairs.len(), coarse_count, "every coarse particle sits on a fine one");
    assert!(pairs.len() > 100);
    assert!(pairs.iter().all(|(a, b)| a.to_bits() == b.to_bits()), "the same cohesion at shared positions");
    assert!(pairs.iter().any(|(a, _)| (a / 3.8875e4 - 1.0).abs() > 0.1), "a field, not the material value");
    let white = shared(&["heterogeneity.correlation_length=0"]);
    let same = white.iter().filter(|(a, b)| a == b).count();
    assert!(same * 10 < white.len(), "per particle, {same} of {} agree", white.len());
}

/// The fissures are drawn in the body's box as drawn (`Scene::extent`), not in the
/// lattice's snapped box (here 9.75 × 11.25 m at 0.75 m, 9.5 × 11 m at 0.25 m and
/// 9.6 × 11.1 m at 0.3 m, against the outline's 9.62 × 11 m), so the same seed gives the
/// same traces at any spacing.
#[test]
fn fissure_traces_do_not_depend_on_the_spacing() {
    let traces: Vec<_> = ["0.75", "0.25", "0.3"].iter().map(|dx| slope_at(dx, &[]).fissures).collect();
    assert_eq!(traces[0].len(), 4);
    assert_eq!(traces[0], traces[1]);
    assert_eq!(traces[0], traces[2]);
}
