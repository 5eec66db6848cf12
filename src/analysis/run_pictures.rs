//! The pictures of one run, chosen by what the run is:
//!
//! | file | when | what |
//! | --- | --- | --- |
//! | `curve.png` | specimen | axial stress (MPa) against axial strain (%) |
//! | `stress.png` | specimen | the largest principal stress σ1 of the final state (MPa, tension positive; the paper's Fig. 4 shows this field) |
//! | `damage.png` | anything that can break or yield | final particles by state (intact, tensile, shear, fissure band; plastic for Mohr–Coulomb), the fissures drawn as black traces carried with the body (`fissure_traces`) |
//! | `levels.png` | stability analysis | monitor displacement at the end of each level against the factor, stable and failed levels apart |
//! | `failure_sequence.png` | stability analysis with fracture that found a failure | the first failed level's cracks in the order they formed: at its start, after a quarter, half and all of its new cracks (where the failure starts, which way the slip surface runs, what breaks up after); fissures as traces |
//! | `failed_level.png` | the same | the last of those stages alone: the damage field at the end of the first failed level (the paper's appendix figures) |
//! | `cracks.png` | brittle or fissured runs with a history | tensile and shear crack counts over the run |
//! | `monitors.png` | dynamic runs (plate) | monitor displacement over time |

use super::fissure_traces;
use super::plots::{self, Labels, PALETTE, ParticleMap, Series};
use crate::physics::plasticity::DruckerPrager;
use crate::run::RunResult;
use crate::solver::constitutive::Constitutive;
use crate::sph::{Kind, State};
use crate::study::schema::{Scene, Study};
use plotters::style::RGBColor;
use std::path::Path;

const INTACT: RGBColor = RGBColor(200, 200, 200);
const TENSILE: RGBColor = RGBColor(31, 119, 180);
const SHEAR: RGBColor = RGBColor(214, 39, 40);
/// The fissure band's particles (their pairs across the fissure are cut); the fissure
/// itself is drawn over them as a black trace.
const FISSURE: RGBColor = RGBColor(222, 190, 130);

/// Writes the run's pictures into `out`; returns the file names written.
pub fn write(out: &Path, study: &Study, r: &RunResult) -> anyhow::Result<Vec<String>> {
    let mut wrote = Vec::new();
    if let (Scene::Specimen(_), Some(e), Some(s)) =
        (&study.scene, r.history.column("axial_strain"), r.history.column("axial_stress"))
    {
        let points = e.iter().zip(s).map(|(&e, &s)| (100.0 * e, 1e-6 * s)).collect();
        let series = Series { label: String::new(), points, color: PALETTE[0], markers: false, line: true };
        let title = format!("{}: axial stress against strain", study.name);
        plots::line_chart(
            &out.join("curve.png"),
            Labels { title: &title, x: "axial strain (%)", y: "axial stress (MPa)" },
            &[series],
        )?;
        wrote.push("curve.png".to_string());
        principal_stress(&out.join("stress.png"), study, r)?;
        wrote.push("stress.png".to_string());
    }
    let model = &r.solver.model;
    if model.fracture.is_some() || model.constitutive != Constitutive::Elastic {
        damage(&out.join("damage.png"), study, r)?;
        wrote.push("damage.png".to_string());
    }
    if let Some(st) = &r.stability {
        let name = model.monitors.first().map(|m| m.name.as_str()).unwrap_or("monitor");
        let disp = |k: usize| (st.levels[k].monitor_dx.first(), st.levels[k].monitor_dy.first());
        let point = |k: usize| match disp(k) {
            (Some(dx), Some(dy)) => Some((st.levels[k].factor, (dx * dx + dy * dy).sqrt())),
            _ => None,
        };
        let pick = |stable: bool| -> Vec<(f64, f64)> {
            let mut v: Vec<_> =
                (0..st.levels.len()).filter(|&k| st.levels[k].stable == stable).filter_map(point).collect();
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
            v
        };
        let series = [
            Series { label: "stable".into(), points: pick(true), color: PALETTE[2], markers: true, line: true },
            Series { label: "failed".into(), points: pick(false), color: PALETTE[1], markers: true, line: true },
        ];
        let title = match st.sf {
            Some(sf) => format!("{}: SF = {sf:.3} ({})", study.name, st.status),
            None => format!("{}: {}", study.name, st.status),
        };
        let y = format!("{name} displacement at the level's end (m)");
        plots::line_chart(&out.join("levels.png"), Labels { title: &title, x: "factor", y: &y }, &series)?;
        wrote.push("levels.png".to_string());
        if model.fracture.is_some() && failure_sequence(out, study, r)? {
            wrote.push("failure_sequence.png".to_string());
            wrote.push("failed_level.png".to_string());
        }
    }
    if model.fracture.is_some()
        && r.stability.is_none()
        && let (Some(t), Some(ct), Some(cs)) =
            (r.history.column("time"), r.history.column("cracks_tensile"), r.history.column("cracks_shear"))
    {
        let line = |c: &[f64], label: &str, color| Series {
            label: label.into(),
            points: t.iter().zip(c).map(|(&t, &c)| (t, c)).collect(),
            color,
            markers: false,
            line: true,
        };
        let series = [line(ct, "tensile", TENSILE), line(cs, "shear", SHEAR)];
        let title = format!("{}: crack counts", study.name);
        plots::line_chart(&out.join("cracks.png"), Labels { title: &title, x: "time (s)", y: "cracks" }, &series)?;
        wrote.push("cracks.png".to_string());
    }
    if let (Scene::Plate(_), Some(t)) = (&study.scene, r.history.column("time")) {
        let mut series = Vec::new();
        for (k, m) in model.monitors.iter().enumerate() {
            if let Some(dy) = r.history.column(&format!("{}_dy", m.name)) {
                let points = t.iter().zip(dy).map(|(&t, &d)| (t, d)).collect();
                series.push(Series {
                    label: format!("{} dy", m.name),
                    points,
                    color: PALETTE[k % 6],
                    markers: false,
                    line: true,
                });
            }
        }
        let title = format!("{}: monitor displacement", study.name);
        plots::line_chart(&out.join("monitors.png"), Labels { title: &title, x: "time (s)", y: "dy (m)" }, &series)?;
        wrote.push("monitors.png".to_string());
    }
    Ok(wrote)
}

/// The damage field: solid particles by state; wall particles are left out.
fn damage(path: &Path, study: &Study, r: &RunResult) -> anyhow::Result<()> {
    let p = &r.solver.model.particles;
    let plastic_label = r.solver.model.constitutive == Constitutive::MohrCoulomb;
    let solids: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Solid).collect();
    let x: Vec<f64> = solids.iter().map(|&i| p.x[i]).collect();
    let y: Vec<f64> = solids.iter().map(|&i| p.y[i]).collect();
    let model = &r.solver.model;
    // A Mohr–Coulomb particle on its (reduced) yield surface is shown as "plastic".
    let at_yield = |i: usize| {
        let (c, phi, psi, st) = crate::solver::constitutive::reduced(p, i, model.strength_factor);
        let dp = DruckerPrager::matched(c, phi, psi, st);
        dp.yield_value([p.p[i], p.txx[i], p.tyy[i], p.txy[i]]) > -1e-3 * dp.k_c.max(1e-12)
    };
    let class: Vec<usize> = solids
        .iter()
        .map(|&i| match p.state[i] {
            State::Intact if plastic_label && at_yield(i) => 2,
            State::Intact => 0,
            State::Tensile => 1,
            State::Shear => 2,
            State::Fissure => 3,
        })
        .collect();
    let legend = [
        ("intact", INTACT),
        ("tensile crack", TENSILE),
        (if plastic_label { "plastic" } else { "shear crack" }, SHEAR),
        ("fissure band", FISSURE),
    ];
    let ux: Vec<f64> = solids.iter().map(|&i| p.x[i] - p.x_ref[i]).collect();
    let uy: Vec<f64> = solids.iter().map(|&i| p.y[i] - p.y_ref[i]).collect();
    let (x_ref, y_ref): (Vec<f64>, Vec<f64>) = solids.iter().map(|&i| (p.x_ref[i], p.y_ref[i])).unzip();
    let lines = fissure_traces::traces(&model.fissures, &x_ref, &y_ref, &ux, &uy, model.dx);
    let title = format!("{}: final state", study.name);
    let map = ParticleMap { x: &x, y: &y, class: &class, legend: &legend, spacing: model.dx, lines: &lines };
    plots::particle_map(path, &title, &map)
}

/// The first failed level's cracks (the lowest factor that failed, the SF bracket's
/// upper end) in the order they formed (`failed_at`), drawn on the particles' reference
/// positions with the fissures' traces through the body: the level's start state (the
/// stable state it began from) and the states after a quarter, half and all of its new cracks. `false`
/// (nothing drawn) without a failed level or with fewer than four new cracks.
///
/// The final state alone shows everything that broke while the crest moved 0.02·H,
/// including the break-up of the sliding mass; the order shows the mechanism (for the
/// paper's simple slope: a shear band from the toe to the band below the crest, then
/// the wedge above it).
///
/// Writes `failure_sequence.png` (the four stages) and `failed_level.png` (the last
/// stage alone, larger: the paper's appendix figures, the damage field at the end of
/// the first failed level) into `out`.
fn failure_sequence(out: &Path, study: &Study, r: &RunResult) -> anyhow::Result<bool> {
    let Some(st) = &r.stability else { return Ok(false) };
    let Some(high) = st.sf_high else { return Ok(false) };
    let Some(failing) = st.levels.iter().rev().find(|l| !l.stable && l.factor == high) else { return Ok(false) };
    let before = st
        .levels
        .iter()
        .find(|l| l.stable && l.factor == failing.start_factor)
        .map_or(0, |l| (l.cracks_tensile + l.cracks_shear) as usize);
    let p = &r.solver.model.particles;
    let solids: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Solid).collect();
    let mut cracked: Vec<usize> = solids
        .iter()
        .copied()
        .filter(|&i| matches!(p.state[i], State::Tensile | State::Shear) && p.failed_at[i].is_finite())
        .collect();
    cracked.sort_by(|&a, &b| p.failed_at[a].total_cmp(&p.failed_at[b]).then(a.cmp(&b)));
    let before = before.min(cracked.len());
    let new = cracked.len() - before;
    if new < 4 {
        return Ok(false);
    }
    let mut order = vec![usize::MAX; p.len()];
    for (k, &i) in cracked.iter().enumerate() {
        order[i] = k;
    }
    let x: Vec<f64> = solids.iter().map(|&i| p.x_ref[i]).collect();
    let y: Vec<f64> = solids.iter().map(|&i| p.y_ref[i]).collect();
    let legend = [
        ("intact", INTACT),
        ("cracked before the level", RGBColor(110, 110, 110)),
        ("new tensile crack", TENSILE),
        ("new shear crack", SHEAR),
        ("fissure band", FISSURE),
    ];
    let zero = vec![0.0; solids.len()];
    let lines = fissure_traces::traces(&r.solver.model.fissures, &x, &y, &zero, &zero, r.solver.model.dx);
    let class_at = |shown: usize| -> Vec<usize> {
        solids
            .iter()
            .map(|&i| stage_class(p.state[i], order[i], p.joint_normal[i] != [0.0, 0.0], before, shown))
            .collect()
    };
    let steps = [(0, "at its start"), (new / 4, "a quarter of its new cracks"), (new / 2, "half"), (new, "all")];
    let classes: Vec<Vec<usize>> = steps.iter().map(|&(k, _)| class_at(before + k)).collect();
    let panels: Vec<(String, plots::ParticleMap)> = steps
        .iter()
        .zip(&classes)
        .map(|(&(k, what), class)| {
            let caption = format!("{what}: {} cracks", before + k);
            let map =
                plots::ParticleMap { x: &x, y: &y, class, legend: &legend, spacing: r.solver.model.dx, lines: &lines };
            (caption, map)
        })
        .collect();
    let title = format!(
        "{}: the failed level F = {high} (from {}), its cracks in the order they formed",
        study.name, failing.start_factor
    );
    plots::particle_maps(&out.join("failure_sequence.png"), &title, &panels, 2)?;
    let title = format!(
        "{}: the first failed level F = {high} (from {}), {} cracks at its end",
        study.name,
        failing.start_factor,
        before + new
    );
    let (_, map) = panels.into_iter().last().expect("four panels");
    let count = |c: usize| map.class.iter().filter(|&&k| k == c).count();
    let caption =
        format!("new in the level: {} tensile, {} shear cracks; {} cracked before it", count(2), count(3), count(1));
    plots::particle_maps(&out.join("failed_level.png"), &title, &[(caption, map)], 1)?;
    Ok(true)
}

/// A particle's class in a stage of the failure sequence that shows the first `shown`
/// cracks (in the order they formed; `order` is the particle's place in it, `usize::MAX`
/// if it never cracked), of which the first `before` formed before the level: 0 intact,
/// 1 cracked before the level, 2 new tensile, 3 new shear, 4 fissure band (`band`: the
/// particle began in one; it stays band until its crack is shown).
fn stage_class(state: State, order: usize, band: bool, before: usize, shown: usize) -> usize {
    match (state, order) {
        (State::Fissure, _) => 4,
        (_, k) if k < before => 1,
        (State::Tensile, k) if k < shown => 2,
        (State::Shear, k) if k < shown => 3,
        _ if band => 4,
        _ => 0,
    }
}

/// The largest principal stress of the final state, σ1 = (σxx + σyy)/2 +
/// √(((σxx − σyy)/2)² + σxy²) (tension positive), of the solid particles, in MPa.
fn principal_stress(path: &Path, study: &Study, r: &RunResult) -> anyhow::Result<()> {
    let p = &r.solver.model.particles;
    let solids: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Solid).collect();
    let x: Vec<f64> = solids.iter().map(|&i| p.x[i]).collect();
    let y: Vec<f64> = solids.iter().map(|&i| p.y[i]).collect();
    let value: Vec<f64> = solids.iter().map(|&i| 1e-6 * largest_principal(p.stress(i))).collect();
    let title = format!("{}: largest principal stress σ1, final state", study.name);
    let map = plots::FieldMap { x: &x, y: &y, value: &value, spacing: r.solver.model.dx, unit: "σ1 (MPa), + tension" };
    plots::field_map(path, &title, &map)
}

/// The largest in-plane principal stress of a total stress (σxx, σyy, σxy, σzz), as
/// `Particles::stress` gives it (Pa, tension positive; σzz is left out).
pub fn largest_principal(stress: [f64; 4]) -> f64 {
    let [sxx, syy, sxy, _] = stress;
    0.5 * (sxx + syy) + (0.25 * (sxx - syy).powi(2) + sxy * sxy).sqrt()
}

#[cfg(test)]
mod tests {
    use super::{largest_principal, stage_class};
    use crate::sph::State;

    #[test]
    fn a_crack_shows_from_its_stage_on_and_a_band_particle_stays_band_until_then() {
        // 10 cracks, 2 before the level; the stage shows the first 6.
        let at = |state, order, band| stage_class(state, order, band, 2, 6);
        assert_eq!(at(State::Tensile, 1, false), 1);
        assert_eq!(at(State::Tensile, 4, false), 2);
        assert_eq!(at(State::Shear, 5, false), 3);
        assert_eq!(at(State::Shear, 7, false), 0);
        assert_eq!(at(State::Tensile, 8, true), 4);
        assert_eq!(at(State::Tensile, 3, true), 2);
        assert_eq!(at(State::Fissure, usize::MAX, true), 4);
        assert_eq!(at(State::Intact, usize::MAX, false), 0);
    }

    #[test]
    fn the_largest_principal_stress_by_hand() {
        // Uniaxial compression 10 MPa along y, no lateral stress: σ1 = 0, whatever σzz.
        assert!((largest_principal([0.0, -10.0e6, 0.0, -2.0e6]) - 0.0).abs() < 1e-6);
        // Pure shear σxy = 3 MPa: σ1 = +3 MPa (tension at 45°).
        assert!((largest_principal([0.0, 0.0, 3.0e6, 0.0]) - 3.0e6).abs() < 1e-6);
        // Biaxial compression −1 and −4 MPa: σ1 = −1 MPa.
        assert!((largest_principal([-1.0e6, -4.0e6, 0.0, -1.0e6]) + 1.0e6).abs() < 1e-6);
    }
}
