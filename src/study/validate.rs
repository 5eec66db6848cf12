//! Range and consistency checks of a typed study.
//!
//! Every check reports the key path, the value and the allowed range, e.g.
//! `material.poisson_ratio = 0.5 is out of range: allowed -1 < ν < 0.5`. All problems
//! are collected, so one run of `iksph` lists everything that is wrong with a file.
//! Geometry (`scene`) lives in `validate_scene.rs`, the rock (material, heterogeneity,
//! fissures) in `validate_material.rs`, the framework in `checker.rs`; this file has
//! the rest.
//!
//! The ranges are physical (ν < 0.5 keeps the bulk modulus finite), numerical (a CFL
//! number above 1 is unstable) or about meaning (a key that the chosen model ignores is
//! an error, not a silent no-op).

use std::collections::BTreeSet;

use crate::study::checker::{B, Checker, model_name};
use crate::study::error::Problem;
use crate::study::schema::{
    Analysis, AnalysisMethod, Damping, MaterialModel, Monitor, NamedMonitor, Numerics, RunControl, Scene, Study, Until,
};
use crate::study::validate_material::{check_fissures, check_fracture, check_heterogeneity, check_material};

/// All problems of a study (template or resolved run); empty when it is valid.
pub(crate) fn validate(study: &Study) -> Vec<Problem> {
    let mut c = Checker::default();
    check_name(&mut c, &study.name);
    c.range("gravity", study.gravity, B::Closed(0.0), B::Closed(1000.0), "g", "m/s²");
    crate::study::validate_scene::check_scene(&mut c, &study.scene);
    check_material(&mut c, &study.material);
    check_numerics(&mut c, &study.numerics);
    check_run(&mut c, &study.run);
    if study.fracture.is_some() && study.material.model != MaterialModel::Brittle {
        c.fail(
            "fracture",
            format!(
                "fracture applies to material.model brittle only, not {}; remove it",
                model_name(study.material.model)
            ),
        );
    }
    if let Some(f) = &study.fracture {
        check_fracture(&mut c, f, study.scene.resolution().spacing);
    }
    if let Some(phi) = study.fracture.and_then(|f| f.residual_friction_angle) {
        c.range("fracture.residual_friction_angle", phi, B::Closed(0.0), B::Open(90.0), "φ_r", "°");
    }
    if let Some(h) = &study.heterogeneity {
        check_heterogeneity(&mut c, h, &study.material, &study.scene);
    }
    if let Some(f) = &study.fissures {
        check_fissures(&mut c, f);
    }
    if let Some(a) = &study.analysis {
        check_analysis(&mut c, a, study);
    }
    if let Some(m) = &study.monitors {
        check_monitors(&mut c, m, &study.scene);
    }
    c.problems
}

/// The name becomes the output folder `outputs/<name>/`, so it must be a plain file name.
fn check_name(c: &mut Checker, name: &str) {
    let ok = !name.is_empty()
        && !name.starts_with('.')
        && name.chars().all(|ch| ch.is_ascii_alphanumeric() || "-_.".contains(ch));
    if !ok {
        c.fail(
            "name",
            format!(
                "name = {name:?} is not allowed: it names the output folder, so use letters, \
                 digits, '-', '_' and '.' (not first)"
            ),
        );
    }
}

/// The parameters of a damping policy given at `key` (`numerics.damping`,
/// `analysis.geostatic_damping`).
fn check_damping(c: &mut Checker, key: &str, d: Damping) {
    match d {
        Damping::Viscous { coefficient } => {
            c.range(&format!("{key}.viscous.coefficient"), coefficient, B::Closed(0.0), B::Free, "c", "1/s");
        }
        Damping::Local { fraction } => {
            c.range(&format!("{key}.local.fraction"), fraction, B::Open(0.0), B::Open(1.0), "α", "");
        }
        Damping::None | Damping::Adaptive | Damping::Kinetic => {}
    }
}

fn check_numerics(c: &mut Checker, n: &Numerics) {
    c.range("numerics.cfl", n.cfl, B::Open(0.0), B::Closed(1.0), "C", "");
    let av = &n.artificial_viscosity;
    c.range("numerics.artificial_viscosity.alpha", av.alpha, B::Closed(0.0), B::Free, "α", "");
    c.range("numerics.artificial_viscosity.beta", av.beta, B::Closed(0.0), B::Free, "β", "");
    c.range("numerics.artificial_stress", n.artificial_stress, B::Closed(0.0), B::Closed(1.0), "ε", "");
    c.range("numerics.xsph", n.xsph, B::Closed(0.0), B::Closed(1.0), "ε_XSPH", "");
    c.range("numerics.hourglass", n.hourglass, B::Closed(0.0), B::Closed(1000.0), "α_HG", "");
    c.range("numerics.hourglass_viscosity", n.hourglass_viscosity, B::Closed(0.0), B::Closed(1.0), "β_HG", "");
    c.range("numerics.artificial_stress_exponent", n.artificial_stress_exponent, B::Open(0.0), B::Free, "n", "");
    check_damping(c, "numerics.damping", n.damping);
    c.range("numerics.equilibrium_tolerance", n.equilibrium_tolerance, B::Open(0.0), B::Open(1.0), "tol", "");
}

fn check_run(c: &mut Checker, r: &RunControl) {
    c.at_least("run.output_every", r.output_every, 1);
    c.at_least("run.max_steps", r.max_steps, 1);
    if let Until::EndTime(t) = r.until {
        c.range("run.until.end_time", t, B::Open(0.0), B::Free, "t_end", "s");
    }
}

fn check_analysis(c: &mut Checker, a: &Analysis, s: &Study) {
    let start_ok = c.range("analysis.start", a.start, B::Open(0.0), B::Free, "start", "");
    c.range("analysis.step", a.step, B::Open(0.0), B::Free, "step", "");
    c.range("analysis.tolerance", a.tolerance, B::Open(0.0), B::Free, "tolerance", "");
    if start_ok {
        c.range_note(
            "analysis.max_factor",
            a.max_factor,
            B::Open(a.start),
            B::Free,
            "max_factor",
            "",
            "must exceed analysis.start",
        );
    }
    c.range(
        "analysis.collapse_displacement",
        a.collapse_displacement,
        B::Open(0.0),
        B::Closed(1.0),
        "d",
        "slope heights",
    );
    c.range(
        "analysis.creep_displacement",
        a.creep_displacement,
        B::Open(0.0),
        B::Closed(1.0),
        "creep",
        "slope heights",
    );
    if let Some(w) = a.creep_window {
        c.range("analysis.creep_window", w, B::Open(0.0), B::Free, "window", "s of simulated time");
    }
    if let Some(tol) = a.geostatic_tolerance {
        c.range("analysis.geostatic_tolerance", tol, B::Open(0.0), B::Open(1.0), "tol", "");
    }
    check_damping(c, "analysis.geostatic_damping", a.geostatic_damping);
    if a.failure_displacement.is_some() {
        c.fail(
            "analysis.failure_displacement",
            "analysis.failure_displacement (spacings) was replaced by analysis.collapse_displacement, \
             a fraction of the slope height (default 0.02): remove it or use the new key"
                .into(),
        );
    }
    if a.failure_creep.is_some() {
        c.fail(
            "analysis.failure_creep",
            "analysis.failure_creep (spacings) was replaced by analysis.creep_displacement, \
             a fraction of the slope height (default 0.002): remove it or use the new key"
                .into(),
        );
    }
    match a.method {
        AnalysisMethod::GravityIncrease if s.gravity <= 0.0 => {
            c.fail("analysis.method", "analysis.method gravity_increase needs gravity > 0".into())
        }
        // Elastic rock with joints: the joints alone carry the factor (their c_j and
        // tan φ_j are divided by it).
        AnalysisMethod::StrengthReduction
            if s.material.model == MaterialModel::Elastic && !s.fissures.as_ref().is_some_and(has_fissures) =>
        {
            c.fail(
                "analysis.method",
                "analysis.method strength_reduction needs something with strength to reduce: \
                 material.model brittle or mohr_coulomb, or fissures (joints) in elastic rock"
                    .into(),
            )
        }
        _ => {}
    }
}

/// Whether a `fissures` block places any fissure (random or by hand).
fn has_fissures(f: &crate::study::schema::Fissures) -> bool {
    f.count.is_some_and(|n| n > 0) || f.density.is_some_and(|q| q > 0.0) || !f.traces.is_empty()
}

fn check_monitors(c: &mut Checker, monitors: &[Monitor], scene: &Scene) {
    let mut names = BTreeSet::new();
    for (i, m) in monitors.iter().enumerate() {
        let path = format!("monitors[{i}]");
        let name = match m {
            Monitor::Named(n) => {
                let (name, kinds): (&str, &[&str]) = match n {
                    NamedMonitor::Crest => ("crest", &["slope"]),
                    NamedMonitor::Tip => ("tip", &["plate"]),
                    NamedMonitor::Top => ("top", &["column", "specimen"]),
                };
                if !kinds.contains(&scene.kind_name()) {
                    c.fail(
                        &path,
                        format!("{path} = {name} needs scene kind {}, not {}", kinds.join(" or "), scene.kind_name()),
                    );
                }
                name.to_string()
            }
            Monitor::Point(p) => {
                if p.name.trim().is_empty() {
                    c.fail(&format!("{path}.name"), format!("{path}.name is empty"));
                }
                p.name.clone()
            }
        };
        if !names.insert(name.clone()) {
            c.fail(&path, format!("{path}: monitor name {name:?} is used twice"));
        }
    }
}
