//! Range checks of the rock: `material`, `heterogeneity` and `fissures`, and of the
//! distributions they (and `design.sample`) use.
//!
//! A strength key that the chosen model ignores is an error naming the key, not a
//! silent no-op: a user who writes `cohesion` for an elastic material believes it acts.

use std::collections::BTreeSet;

use crate::study::checker::{B, Checker, model_name, num};
use crate::study::schema::{
    Dist, Fissures, Fracture, Heterogeneity, HeterogeneousProperty, Material, MaterialModel, RandomDist, Scene,
};

pub(crate) fn check_material(c: &mut Checker, m: &Material) {
    c.range("material.density", m.density, B::Open(0.0), B::Closed(1e5), "ρ", "kg/m³");
    c.range("material.youngs_modulus", m.youngs_modulus, B::Open(0.0), B::Closed(1e13), "E", "Pa");
    c.range("material.poisson_ratio", m.poisson_ratio, B::Open(-1.0), B::Open(0.5), "ν", "");
    if let crate::study::schema::Eos::MieGruneisen(g) = &m.eos {
        let p = "material.eos.mie_gruneisen";
        c.range(&format!("{p}.gamma"), g.gamma, B::Closed(0.0), B::Free, "Γ", "");
        c.range(&format!("{p}.b0"), g.b0, B::Closed(0.0), B::Free, "b0", "Pa");
        c.range(&format!("{p}.c0"), g.c0, B::Closed(0.0), B::Free, "c0", "Pa");
    }
    let model = model_name(m.model);
    // (key, value, required by this model, allowed by this model)
    let keys = [
        ("tensile_strength", m.tensile_strength),
        ("cohesion", m.cohesion),
        ("friction_angle", m.friction_angle),
        ("dilation_angle", m.dilation_angle),
    ];
    for (key, value) in keys {
        let (required, allowed) = match (m.model, key) {
            (MaterialModel::Elastic, _) => (false, false),
            (MaterialModel::Brittle, "dilation_angle") => (false, false),
            (MaterialModel::Brittle, _) => (true, true),
            (MaterialModel::MohrCoulomb, "tensile_strength") => (false, true),
            (MaterialModel::MohrCoulomb, _) => (true, true),
        };
        let path = format!("material.{key}");
        match value {
            None if required => c.fail(&path, format!("{path} is required for material.model {model}")),
            Some(_) if !allowed => c.fail(
                &path,
                format!(
                    "{path} is not used by material.model {model}; remove it{}",
                    if m.model == MaterialModel::Elastic { " (or choose brittle or mohr_coulomb)" } else { "" }
                ),
            ),
            _ => {}
        }
    }
    if let Some(t) = m.tensile_strength {
        c.range("material.tensile_strength", t, B::Closed(0.0), B::Free, "σt", "Pa");
    }
    if let Some(coh) = m.cohesion {
        c.range("material.cohesion", coh, B::Closed(0.0), B::Free, "c", "Pa");
    }
    let phi =
        m.friction_angle.filter(|&f| c.range("material.friction_angle", f, B::Closed(0.0), B::Open(90.0), "φ", "°"));
    if let Some(psi) = m.dilation_angle {
        let ok = c.range("material.dilation_angle", psi, B::Closed(0.0), B::Open(90.0), "ψ", "°");
        if let (true, Some(phi)) = (ok, phi) {
            c.range_note(
                "material.dilation_angle",
                psi,
                B::Closed(0.0),
                B::Closed(phi),
                "ψ",
                "°",
                "the dilation angle may not exceed material.friction_angle",
            );
        }
    }
    // A tension cut-off above the apex of the Mohr–Coulomb cone, c·cot φ, never acts.
    if let (MaterialModel::MohrCoulomb, Some(t), Some(coh), Some(phi)) = (m.model, m.tensile_strength, m.cohesion, phi)
        && phi > 0.0
        && t >= 0.0
        && coh >= 0.0
    {
        let apex = coh / phi.to_radians().tan();
        c.range_note(
            "material.tensile_strength",
            t,
            B::Closed(0.0),
            B::Closed(apex),
            "σt",
            "Pa",
            "a mohr_coulomb tension cut-off must not exceed the apex c·cot φ of the yield surface",
        );
    }
}

/// `heterogeneity.correlation_length` has no default (a physical property of the rock
/// mass, not a numerical choice): a length > 0 that fits the body's field grid
/// (`random::gaussian_field::check_fits`), or 0 for the paper's one draw per particle.
pub(crate) fn check_heterogeneity(c: &mut Checker, h: &Heterogeneity, m: &Material, scene: &Scene) {
    c.range("heterogeneity.weibull_m", h.weibull_m, B::Open(0.0), B::Free, "m", "");
    const KEY: &str = "heterogeneity.correlation_length";
    match h.correlation_length {
        None => c.fail(
            KEY,
            format!(
                "{KEY} is required with heterogeneity: a length in metres > 0 for a random field in \
                 space (the same rock mass at every spacing), or 0 for one independent draw per particle \
                 (the paper's model, whose effect depends on scene.spacing); it has no default because \
                 it is a property of the rock, not of the model"
            ),
        ),
        Some(ell) => {
            let bbox = scene.extent();
            let sized =
                bbox.iter().flatten().all(|v| v.is_finite()) && bbox[1][0] > bbox[0][0] && bbox[1][1] > bbox[0][1];
            if c.range(KEY, ell, B::Closed(0.0), B::Free, "ℓ", "m")
                && ell > 0.0
                && sized
                && let Err(e) = crate::random::gaussian_field::check_fits(bbox, ell)
            {
                c.fail(KEY, format!("{KEY} = {}: {e}; allowed ℓ = 0 or ℓ at least that", num(ell)));
            }
        }
    }
    if h.properties.is_empty() {
        c.fail(
            "heterogeneity.properties",
            "heterogeneity.properties is empty: list at least one of youngs_modulus, cohesion, \
             tensile_strength, friction_angle"
                .into(),
        );
    }
    let mut seen = BTreeSet::new();
    for (i, p) in h.properties.iter().enumerate() {
        let path = format!("heterogeneity.properties[{i}]");
        let (name, has) = match p {
            HeterogeneousProperty::YoungsModulus => ("youngs_modulus", true),
            HeterogeneousProperty::Cohesion => ("cohesion", m.cohesion.is_some()),
            HeterogeneousProperty::TensileStrength => ("tensile_strength", m.tensile_strength.is_some()),
            HeterogeneousProperty::FrictionAngle => ("friction_angle", m.friction_angle.is_some()),
        };
        if !seen.insert(*p) {
            c.fail(&path, format!("{path} = {name} is listed twice"));
        } else if !has {
            c.fail(
                &path,
                format!(
                    "{path} = {name} does not apply: material.model {} has no material.{name}",
                    model_name(m.model)
                ),
            );
        }
    }
}

/// Checks a value-or-distribution. `positive`: every drawn value must be > 0 (lengths);
/// `bounds`: the constant, mean, or uniform limits must lie in this closed range.
pub(crate) fn check_dist(c: &mut Checker, path: &str, d: &Dist, positive: bool, bounds: Option<(f64, f64)>) {
    let (lo, hi) = match bounds {
        Some((a, b)) => (B::Closed(a), B::Closed(b)),
        None => (B::Free, B::Free),
    };
    match d {
        Dist::Constant(v) => {
            if positive {
                c.range(path, *v, B::Open(0.0), hi, "value", "");
            } else {
                c.range(path, *v, lo, hi, "value", "");
            }
        }
        Dist::Random(r) => check_random(c, path, r, positive, lo, hi),
    }
}

/// Checks a distribution's own parameters (also used for `design.sample.params`).
pub(crate) fn check_random(c: &mut Checker, path: &str, r: &RandomDist, positive: bool, lo: B, hi: B) {
    let mean_lo = if positive { B::Open(0.0) } else { lo };
    match *r {
        RandomDist::Normal { mean, sd } => {
            c.range(&format!("{path}.normal.mean"), mean, mean_lo, hi, "mean", "");
            c.range(&format!("{path}.normal.sd"), sd, B::Closed(0.0), B::Free, "sd", "");
        }
        RandomDist::Lognormal { mean, sd } => {
            let lo = match lo {
                B::Closed(a) if a > 0.0 => B::Closed(a),
                _ => B::Open(0.0),
            };
            c.range_note(&format!("{path}.lognormal.mean"), mean, lo, hi, "mean", "", "a lognormal value is positive");
            c.range(&format!("{path}.lognormal.sd"), sd, B::Closed(0.0), B::Free, "sd", "");
        }
        RandomDist::Uniform { min, max } => {
            let ok = c.range(&format!("{path}.uniform.min"), min, mean_lo, hi, "min", "");
            c.range(&format!("{path}.uniform.max"), max, lo, hi, "max", "");
            if ok && min >= max {
                let p = format!("{path}.uniform.max");
                c.fail(&p, format!("{p} = {} must be greater than {path}.uniform.min = {}", num(max), num(min)));
            }
        }
    }
}

pub(crate) fn check_fissures(c: &mut Checker, f: &Fissures) {
    let random = match (f.density, f.count) {
        (Some(_), Some(_)) => {
            c.fail("fissures.count", "fissures.density and fissures.count are exclusive: give exactly one".into());
            true
        }
        (None, None) if f.traces.is_empty() => {
            c.fail(
                "fissures",
                "fissures needs random fissures (exactly one of density, in fissures per m², and count) \
                 or fissures placed by hand (traces), or both"
                    .into(),
            );
            false
        }
        (None, None) => false,
        (Some(q), None) => {
            c.range("fissures.density", q, B::Open(0.0), B::Free, "Q", "1/m²");
            true
        }
        (None, Some(n)) => {
            c.at_least("fissures.count", n, 1);
            true
        }
    };
    // The joints' strength is the rock's, not the model's: no default (smooth rock
    // joints have a basic friction angle of 25–35°, Barton & Choubey 1977).
    match f.friction_angle {
        Some(phi) => {
            c.range("fissures.friction_angle", phi, B::Closed(0.0), B::Open(90.0), "φ_j", "°");
        }
        None => c.fail(
            "fissures.friction_angle",
            "fissures.friction_angle is required with fissures: the joints' friction angle φ_j in degrees, \
             0 ≤ φ_j < 90 (basic friction of smooth rock joints 25–35°, Barton & Choubey 1977)"
                .into(),
        ),
    }
    match f.cohesion {
        Some(c_j) => {
            c.range("fissures.cohesion", c_j, B::Closed(0.0), B::Free, "c_j", "Pa");
        }
        None => c.fail(
            "fissures.cohesion",
            "fissures.cohesion is required with fissures: the joints' cohesion c_j in Pa, c_j ≥ 0 \
             (0 for an open or clean joint)"
                .into(),
        ),
    }
    for (key, dist, positive, bounds) in
        [("fissures.length", &f.length, true, None), ("fissures.dip", &f.dip, false, Some((-90.0, 180.0)))]
    {
        match (dist, random) {
            (Some(d), true) => check_dist(c, key, d, positive, bounds),
            (None, true) => c.fail(key, format!("{key} is required for random fissures (fissures.count or density)")),
            (Some(_), false) => c.fail(
                key,
                format!(
                    "{key} describes random fissures, and there are none: give fissures.count or density, or remove it"
                ),
            ),
            (None, false) => {}
        }
    }
    for (k, t) in f.traces.iter().enumerate() {
        // A centre anywhere is allowed (`generate` refuses a non-finite one).
        let at = |key: &str| format!("fissures.traces[{k}].{key}");
        c.range(&at("length"), t.length, B::Open(0.0), B::Free, "fl", "m");
        c.range(&at("dip"), t.dip, B::Closed(-90.0), B::Closed(180.0), "θ", "°");
    }
    if let Some([[x0, y0], [x1, y1]]) = f.region
        && (x0 >= x1 || y0 >= y1)
    {
        c.fail(
            "fissures.region",
            format!(
                "fissures.region = [[{}, {}], [{}, {}]] is not a box: write [[x0, y0], [x1, y1]] \
                 with x0 < x1 and y0 < y1",
                num(x0),
                num(y0),
                num(x1),
                num(y1)
            ),
        );
    }
}

/// `fracture.nonlocal_length` (ℓ, `physics::nonlocal_strength`): a length the average
/// can resolve, at least two particle spacings (physics-notes: ℓ ≥ 2–3 dx), and at most
/// 10 km.
pub(crate) fn check_fracture(c: &mut Checker, f: &Fracture, spacing: f64) {
    if let Some(l) = f.nonlocal_length {
        let note = format!(
            "at least 2 × scene.spacing = {}, so that the average spans more than the kernel; \
             ℓ = (1/π)(K_Ic/σt)²",
            num(spacing)
        );
        let lo = if spacing > 0.0 { B::Closed(2.0 * spacing) } else { B::Open(0.0) };
        c.range_note("fracture.nonlocal_length", l, lo, B::Closed(1.0e4), "ℓ", "m", &note);
    }
    if let Some(s) = f.nonlocal_block {
        let note = "particle spacings per block side; 1 is the exact average";
        if c.range_note("fracture.nonlocal_block", s as f64, B::Closed(1.0), B::Closed(16.0), "s", "", note)
            && f.nonlocal_length.is_none()
        {
            c.fail(
                "fracture.nonlocal_block",
                "fracture.nonlocal_block is given without fracture.nonlocal_length: there is no average to coarsen"
                    .into(),
            );
        }
    }
}
