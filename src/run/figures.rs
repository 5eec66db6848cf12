//! The figures a case is judged by, computed from the final state and the history and
//! written into summary.json's `figures`.

use crate::scene::{Body, plate, specimen};
use crate::solver::{History, Solver};
use crate::sph::Kind;
use crate::study::schema::{Scene, Study};
use serde_json::{Map, Value, json};

/// Extra history columns recorded every output interval: energies, crack counts, and
/// for a specimen the axial strain and stress (platen force per unit width,
/// compression positive, the mean of both platens; negative in a tensile test).
pub fn row(study: &Study, solver: &Solver) -> Vec<(&'static str, f64)> {
    let se = solver.strain_energy();
    let (t, s, _) = crate::run::crack_counts(&solver.model.particles);
    let mut row = vec![
        ("strain_energy", se),
        ("total_energy", se + solver.kinetic_energy()),
        ("cracks_tensile", t as f64),
        ("cracks_shear", s as f64),
    ];
    if let Scene::Specimen(sp) = &study.scene {
        let wall = &solver.model.particles.wall;
        let top = solver.wall_force(|j| wall[j] == Some(specimen::TOP_PLATEN));
        let bottom = solver.wall_force(|j| wall[j] == Some(specimen::BOTTOM_PLATEN));
        row.push(("axial_strain", specimen::load_sign(sp) * sp.strain_rate * solver.time));
        row.push(("axial_stress", 0.5 * (bottom[1] - top[1]) / sp.width));
    }
    row
}

pub fn compute(study: &Study, solver: &Solver, history: &History, body: &Body) -> Map<String, Value> {
    let mut f = Map::new();
    match &study.scene {
        Scene::Column(_) => column(study, solver, body, &mut f),
        Scene::Plate(s) => {
            let expected = plate::analytic_period(
                s,
                study.material.youngs_modulus,
                study.material.density,
                study.material.poisson_ratio,
            );
            f.insert("period_expected".into(), json!(expected));
            if let (Some(t), Some(dy)) = (history.column("time"), history.column("tip_dy")) {
                let period = oscillation_period(t, dy);
                f.insert("period".into(), json!(period));
                f.insert("periods_observed".into(), json!(period.map(|p| t.last().unwrap_or(&0.0) / p)));
                f.insert("period_relative_error".into(), json!(period.map(|p| (p - expected) / expected)));
                f.insert("tip_amplitude".into(), json!(dy.iter().fold(0.0f64, |a, &v| a.max(v.abs()))));
            }
            if let Some(e) = history.column("total_energy") {
                let e0 = e.first().copied().unwrap_or(0.0);
                let drift = e.iter().map(|&v| (v - e0) / e0).fold(0.0f64, |a, v| if v.abs() > a.abs() { v } else { a });
                f.insert("energy_initial".into(), json!(e0));
                f.insert("energy_final".into(), json!(e.last()));
                f.insert("energy_drift_max".into(), json!(drift));
            }
            let stretch = max_bond_stretch(solver);
            f.insert("max_bond_stretch".into(), json!(stretch));
            f.insert("intact".into(), json!(stretch < INTACT_STRETCH));
        }
        Scene::Specimen(sp) => {
            // Peak and final stress in the loading sense (a tensile peak is positive).
            let sign = specimen::load_sign(sp);
            if let (Some(e), Some(s)) = (history.column("axial_strain"), history.column("axial_stress")) {
                let (k, peak) = s
                    .iter()
                    .enumerate()
                    .fold((0, f64::MIN), |a, (k, &v)| if sign * v > a.1 { (k, sign * v) } else { a });
                f.insert("peak_stress".into(), json!(peak));
                f.insert("strain_at_peak".into(), json!(e.get(k).map(|e| sign * e)));
                f.insert("final_stress".into(), json!(s.last().map(|s| sign * s)));
                if let Some(first) = first_crack_row(history) {
                    // The load the specimen carried without a crack: the brittle failure
                    // load, free of the overshoot that the peak takes while the unloading
                    // wave from the first crack crosses to the platens.
                    f.insert("stress_at_first_crack".into(), json!(first.checked_sub(1).map(|k| sign * s[k])));
                }
            }
            if let (Some(c), Some(phi)) = (study.material.cohesion, study.material.friction_angle) {
                let phi = phi.to_radians();
                f.insert("ucs_mohr_coulomb".into(), json!(2.0 * c * phi.cos() / (1.0 - phi.sin())));
            }
        }
        _ => {}
    }
    f
}

/// The first history row with a tensile or shear crack.
fn first_crack_row(history: &History) -> Option<usize> {
    let (t, s) = (history.column("cracks_tensile")?, history.column("cracks_shear")?);
    (0..t.len()).find(|&k| t[k] + s[k] > 0.0)
}

/// Column figures over solid particles farther than 2h from every wall: RMS error of
/// σyy against −ρg(H − y) relative to ρgH, and the least-squares ratio σxx/σyy
/// (Σσxx·σyy/Σσyy²) against K0 = ν/(1 − ν).
fn column(study: &Study, solver: &Solver, body: &Body, f: &mut Map<String, Value>) {
    let p = &solver.model.particles;
    let m = 2.0 * solver.model.kernel.h;
    let rho_g = study.material.density * study.gravity;
    let h = body.height();
    let (mut n, mut sq, mut sxy, mut syy2, mut szz_ratio_num) = (0usize, 0.0, 0.0, 0.0, 0.0);
    for i in 0..p.len() {
        let (x, y) = (p.x_ref[i], p.y_ref[i]);
        if p.kind[i] != Kind::Solid || x < body.x0 + m || x > body.x1 - m || y < body.y0 + m {
            continue;
        }
        let s = p.stress(i);
        let exact = -rho_g * (h - (y - body.y0));
        sq += (s[1] - exact).powi(2);
        sxy += s[0] * s[1];
        szz_ratio_num += s[3] * s[1];
        syy2 += s[1] * s[1];
        n += 1;
    }
    let nu = study.material.poisson_ratio;
    let k0 = nu / (1.0 - nu);
    let ratio = sxy / syy2;
    f.insert("particles_checked".into(), json!(n));
    f.insert("syy_rms_error".into(), json!((sq / n as f64).sqrt() / (rho_g * h)));
    f.insert("k0_expected".into(), json!(k0));
    f.insert("k0_measured".into(), json!(ratio));
    f.insert("k0_relative_error".into(), json!((ratio - k0) / k0));
    f.insert("szz_over_syy".into(), json!(szz_ratio_num / syy2));
}

/// The largest stretch |x_ij|/|X_ij| of the plate's lattice bonds: every pair of solid
/// particles that started one spacing apart. A bending plate stretches its outer fibres
/// by a few per cent; a crack or a snapped plate opens some bond far wider (the old test,
/// "every particle has a neighbour within 2h", passed a plate broken in two). The plate
/// counts as intact below `INTACT_STRETCH`.
fn max_bond_stretch(solver: &Solver) -> f64 {
    LatticeBonds::of(solver).most_stretched(solver).0
}

/// The lattice bonds of a body: pairs of solid particles that started one spacing apart.
pub struct LatticeBonds(Vec<(usize, usize)>);

impl LatticeBonds {
    pub fn of(solver: &Solver) -> LatticeBonds {
        let p = &solver.model.particles;
        let bonds = crate::sph::NeighbourList::build(&p.x_ref, &p.y_ref, 1.01 * solver.model.dx, 0.0);
        LatticeBonds(
            (0..p.len())
                .filter(|&i| p.kind[i] == Kind::Solid)
                .flat_map(|i| bonds.of(i).iter().map(move |&j| (i, j as usize)))
                .filter(|&(i, j)| j > i && p.kind[j] == Kind::Solid)
                .collect(),
        )
    }

    /// The largest stretch now and the bond (i, j) that has it.
    pub fn most_stretched(&self, solver: &Solver) -> (f64, usize, usize) {
        let p = &solver.model.particles;
        self.0.iter().fold((0.0, 0, 0), |best, &(i, j)| {
            let now = (p.x[i] - p.x[j]).hypot(p.y[i] - p.y[j]);
            let stretch = now / (p.x_ref[i] - p.x_ref[j]).hypot(p.y_ref[i] - p.y_ref[j]);
            if stretch > best.0 { (stretch, i, j) } else { best }
        })
    }
}

/// Bond stretch below which the plate is intact (`max_bond_stretch`).
pub const INTACT_STRETCH: f64 = 1.5;

/// Mean period from the zero crossings of a signal (linear interpolation between
/// samples): 2·(t_last − t_first)/(crossings − 1). None with fewer than 3 crossings.
pub fn oscillation_period(t: &[f64], y: &[f64]) -> Option<f64> {
    let mean = y.iter().sum::<f64>() / y.len().max(1) as f64;
    let mut crossings = Vec::new();
    for k in 1..y.len() {
        let (a, b) = (y[k - 1] - mean, y[k] - mean);
        if (a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0) {
            crossings.push(t[k - 1] + (t[k] - t[k - 1]) * a / (a - b));
        }
    }
    (crossings.len() >= 3).then(|| 2.0 * (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64)
}

/// Stability figures: the factor and, for slopes, the stability number N = F·γH/c and
/// how deep the cracks of the reported state reach ([`crack_depths`]).
pub fn stability(
    r: &crate::stability::StabilityResult,
    study: &Study,
    solver: &Solver,
    body: &Body,
    f: &mut Map<String, Value>,
) {
    f.insert("levels".into(), json!(r.levels.len()));
    if let Scene::Slope(s) = &study.scene
        && let Some((median, p90)) = crack_depths(s, &solver.model.particles)
    {
        f.insert("crack_depth_median".into(), json!(median));
        f.insert("crack_depth_p90".into(), json!(p90));
    }
    f.insert("level_steps_total".into(), json!(r.levels.iter().map(|l| l.steps).sum::<u64>()));
    if let (Some(sf), Scene::Slope(s), Some(c)) = (r.sf, &study.scene, study.material.cohesion) {
        let h = s.height.unwrap_or(body.height());
        if c > 0.0 {
            let gamma = study.material.density * study.gravity;
            f.insert("stability_number".into(), json!(sf * gamma * h / c));
            if let Some(high) = r.sf_high {
                f.insert("stability_number_high".into(), json!(high * gamma * h / c));
            }
        }
    }
}

/// How deep a slope's failure reaches: the median and the 90th percentile of the
/// distance from the free surface (`slope::free_surface`: face, crest, ground in front
/// of the toe) of the particles cracked in tension or shear, at their reference
/// positions, in the state the search reports (the first failed level's end). The
/// paper's appendix figures show this by eye (shallow face failures for short
/// fissures, deeper ones for long); as numbers, the runs of a sweep compare pairwise.
/// `None` without cracks.
pub fn crack_depths(s: &crate::study::schema::SlopeScene, p: &crate::sph::Particles) -> Option<(f64, f64)> {
    use crate::sph::State;
    let surface = crate::scene::slope::free_surface(s);
    let mut depth: Vec<f64> = (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Solid && matches!(p.state[i], State::Tensile | State::Shear))
        .map(|i| crate::scene::slope::distance_to(&surface, p.x_ref[i], p.y_ref[i]))
        .collect();
    depth.sort_by(f64::total_cmp);
    (!depth.is_empty()).then(|| (quantile(&depth, 0.5), quantile(&depth, 0.9)))
}

/// The q-quantile of sorted values, interpolated linearly between order statistics
/// (position q·(n − 1), as numpy's and polars' default).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (k, frac) = (pos.floor() as usize, pos.fract());
    match sorted.get(k + 1) {
        Some(next) => sorted[k] + frac * (next - sorted[k]),
        None => sorted[k],
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let v = [1.0, 2.0, 4.0, 8.0, 16.0];
        assert_eq!(super::quantile(&v, 0.5), 4.0);
        // Position 0.9 · 4 = 3.6: 8 + 0.6 · (16 − 8).
        assert!((super::quantile(&v, 0.9) - 12.8).abs() < 1e-12);
        assert_eq!(super::quantile(&[3.0], 0.9), 3.0);
        assert_eq!(super::quantile(&[1.0, 3.0], 0.5), 2.0);
    }

    /// A 45° slope whose particles 1–2 m in from the face (and no others) are cracked,
    /// half in tension and half in shear: the depths are those of a band 1–2 m deep,
    /// not distances to the base or the walls, and fissure or intact particles and the
    /// walls do not count.
    #[test]
    fn crack_depths_measure_from_the_free_surface() {
        use crate::scene::{material::Elastic, slope};
        use crate::sph::{Kind, State};
        let s = crate::study::schema::SlopeScene {
            spacing: 0.1,
            smoothing_ratio: 1.3,
            height: Some(10.0),
            angle: Some(45.0),
            crest: Some(15.0),
            toe: Some(10.0),
            base: Some(5.0),
            polygon: None,
        };
        let mut p = slope::build(&s, &Elastic::new(2000.0, 1e8, 0.3), 1.3).particles;
        assert!(super::crack_depths(&s, &p).is_none(), "no cracks, no depth");
        let surface = slope::free_surface(&s);
        for i in 0..p.len() {
            let d = slope::distance_to(&surface, p.x_ref[i], p.y_ref[i]);
            // Along the face only (x from 12 to 18), away from the toe and crest corners.
            let on_face = (12.0..18.0).contains(&p.x_ref[i]) && p.y_ref[i] > 5.0;
            p.state[i] = match (p.kind[i], on_face && (1.0..2.0).contains(&d)) {
                (Kind::Solid, true) => [State::Tensile, State::Shear][i % 2],
                (Kind::Solid, false) if i % 7 == 0 => State::Fissure,
                _ => State::Intact,
            };
        }
        let (median, p90) = super::crack_depths(&s, &p).expect("cracks");
        assert!((median - 1.5).abs() < 0.05, "median {median}");
        assert!((p90 - 1.9).abs() < 0.05, "p90 {p90}");
    }

    #[test]
    fn period_of_a_sampled_sine() {
        let t: Vec<f64> = (0..2000).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = t.iter().map(|&t| (2.0 * std::f64::consts::PI * t / 0.254).sin()).collect();
        let p = super::oscillation_period(&t, &y).unwrap();
        assert!((p - 0.254).abs() < 1e-3, "{p}");
    }
}
