//! What `iksph run` tells a user about a study before it runs: the analysis method and
//! why, and the settings whose cost in accuracy the README measures (a coarse slope,
//! hourglass control on yielding rock, level ground that yields under the load, the
//! plain divergence on frictional rock, a heterogeneity field drawn per particle).

use crate::study::RunSpec;

/// Every note for these runs, in the order they are printed.
pub fn all(specs: &[RunSpec]) -> Vec<String> {
    method_notes(specs)
        .into_iter()
        .chain(resolution_notes(specs))
        .chain(hourglass_notes(specs))
        .chain(level_ground_notes(specs))
        .chain(divergence_notes(specs))
        .chain(per_particle_notes(specs))
        .collect()
}

/// One line per analysis method (and kind of strength) among the runs: what the factor
/// scales and what the safety factor then is, so a user knows which question the SF
/// answers (README, "Gravity increase on frictional material": the simple slope's
/// plastic gravity factor is 22.1 against Bishop's 2.855).
pub fn method_notes(specs: &[RunSpec]) -> Vec<String> {
    use crate::stability::settings::AnalysisMethod;
    let mut seen = Vec::new();
    let mut notes = Vec::new();
    for spec in specs {
        let s = &spec.study;
        let Some(analysis) = &s.analysis else { continue };
        // Friction in the rock or on joints: where the two methods part.
        let frictional = s.material.friction_angle.is_some_and(|phi| phi > 0.0) || s.fissures.is_some();
        let key = (analysis.method, frictional);
        if seen.contains(&key) {
            continue;
        }
        seen.push(key);
        let why = match key {
            (AnalysisMethod::GravityIncrease, true) => {
                "gravity increase: each level multiplies gravity by F with the strengths fixed, the paper's \
                 method; with friction a heavier slope is also stronger, so its SF is a load factor, not the \
                 limit-equilibrium factor of safety (analysis.method: strength_reduction divides c and tan φ, \
                 and the joints' c_j and tan φ_j, by F instead)"
            }
            (AnalysisMethod::GravityIncrease, false) => {
                "gravity increase: each level multiplies gravity by F with the strengths fixed, the paper's \
                 method; without friction its SF equals strength reduction's factor of safety"
            }
            (AnalysisMethod::StrengthReduction, _) => {
                "strength reduction: each level divides c and tan φ (and the joints' c_j and tan φ_j) by F \
                 under the study's gravity; its SF is the factor of safety that limit equilibrium computes"
            }
            (AnalysisMethod::None, _) => continue,
        };
        notes.push(format!("analysis: {why}"));
    }
    notes
}

/// Fewer particles per slope height than this earn a note.
pub const RECOMMENDED_PER_HEIGHT: f64 = 20.0;

/// A note for every distinct slope resolution of the runs coarser than
/// [`RECOMMENDED_PER_HEIGHT`] particles per height, with what that costs in accuracy
/// (README, "What accuracy costs": the SF still moves with the spacing there).
pub fn resolution_notes(specs: &[RunSpec]) -> Vec<String> {
    let mut seen: Vec<(f64, f64)> = Vec::new();
    let mut notes = Vec::new();
    for spec in specs {
        let crate::study::schema::Scene::Slope(slope) = &spec.study.scene else { continue };
        let Some(height) = slope.height else { continue };
        let per_height = height / slope.spacing;
        if per_height >= RECOMMENDED_PER_HEIGHT || seen.contains(&(height, slope.spacing)) {
            continue;
        }
        seen.push((height, slope.spacing));
        notes.push(format!(
            "note: scene.spacing = {} m gives {per_height:.0} particles per slope height (H = {height} m); \
             the safety factor still moves with the spacing there: the vertical cut's is +22% / +15% / \
             +9% off its reference at 5 / 10 / 20 per height (ν = 0.3; at ν = 0.45 +17% / +8% / +4.6% at 10 / \
             20 / 40, and below the lower bound at 80), the flat c–φ slope's +25% / +3% / \
             −5 to −8% at 10 / 20 / 40 with the corrected divergence; README, \"What accuracy costs\"); scene.spacing ≤ \
             {:.3} m gives {RECOMMENDED_PER_HEIGHT:.0} per height",
            slope.spacing,
            height / RECOMMENDED_PER_HEIGHT
        ));
    }
    notes
}

/// A note for every distinct hourglass coefficient > 0 of the runs whose material
/// yields (`mohr_coulomb`, `brittle`): the hourglass springs (`physics::hourglass`) are
/// elastic at E and never yield, so they carry load past the yield surface and raise the
/// collapse load (README, "What accuracy costs").
pub fn hourglass_notes(specs: &[RunSpec]) -> Vec<String> {
    use crate::study::schema::MaterialModel;
    let mut seen: Vec<f64> = Vec::new();
    let mut notes = Vec::new();
    for spec in specs {
        let alpha = spec.study.numerics.hourglass;
        if alpha <= 0.0 || spec.study.material.model == MaterialModel::Elastic || seen.contains(&alpha) {
            continue;
        }
        seen.push(alpha);
        notes.push(format!(
            "note: numerics.hourglass = {alpha} with a material that yields: the hourglass springs stay \
             elastic past the yield surface and strengthen the body; they raised the vertical cut's \
             safety factor at 20 per height by 5% / 10% / 19% at hourglass = 0.05 / 0.2 / 1.25 (README, \
             \"What accuracy costs\"); 0 switches them off"
        ));
    }
    notes
}

/// A note for every distinct Mohr–Coulomb slope whose level ground (the far field behind
/// the crest, at the scene's deepest point) yields under its own weight below the
/// analysis's `max_factor` (`physics::plasticity::level_ground_yield_factor`): above that
/// factor the far field is plastic, and such slopes' safety factors fall with refinement
/// (README, "What accuracy costs").
pub fn level_ground_notes(specs: &[RunSpec]) -> Vec<String> {
    use crate::physics::plasticity::level_ground_yield_factor;
    use crate::study::schema::{AnalysisMethod, MaterialModel, Scene};
    let mut seen: Vec<(f64, f64, f64, f64, f64, bool)> = Vec::new();
    let mut notes = Vec::new();
    for spec in specs {
        let s = &spec.study;
        let (Scene::Slope(slope), Some(analysis)) = (&s.scene, &s.analysis) else { continue };
        let m = &s.material;
        let (MaterialModel::MohrCoulomb, Some(c)) = (m.model, m.cohesion) else { continue };
        // From the crest down to the fixed base, whichever form the section has.
        let (outline, crest) = crate::scene::slope::outline(slope);
        let depth = crest[1] - outline.iter().fold(f64::MAX, |a, v| a.min(v[1]));
        let reduce = analysis.method == AnalysisMethod::StrengthReduction;
        let phi = m.friction_angle.unwrap_or(0.0).to_radians();
        let weight = m.density * s.gravity * depth;
        let psi = m.dilation_angle.unwrap_or(0.0).to_radians();
        let Some(f) = level_ground_yield_factor(c, phi, psi, m.poisson_ratio, weight, reduce) else { continue };
        let key = (c, phi, psi, m.poisson_ratio, weight, reduce);
        if f >= analysis.max_factor || seen.contains(&key) {
            continue;
        }
        seen.push(key);
        let k0 = m.poisson_ratio / (1.0 - m.poisson_ratio);
        let method = if reduce { "strength reduction" } else { "gravity increase" };
        // Gravity increase loads the far field with F; strength reduction weakens it
        // instead, and judges the slope where gravity increase cannot when its own
        // factor is the higher one and above 1.
        let other = if reduce {
            String::new()
        } else {
            match level_ground_yield_factor(c, phi, psi, m.poisson_ratio, weight, true) {
                None => "; by strength reduction (analysis.method: strength_reduction) it never yields".into(),
                Some(fs) if fs > f.max(1.0) => format!(
                    "; by strength reduction (analysis.method: strength_reduction) it yields only from F = {fs:.3}"
                ),
                Some(fs) => format!("; by strength reduction it yields from F = {fs:.3}"),
            }
        };
        notes.push(format!(
            "note: the level ground behind this slope yields under its own weight from F = {f:.3} ({method}; \
             the confined state K0 = ν/(1 − ν) = {k0:.2} at {depth} m depth on the Drucker–Prager surface): \
             a safety factor above that is reached with the whole far field plastic, and those fall with \
             refinement (the vertical cut at ν = 0.3, whose ground yields from F = 1.545: −9% from 20 to 40 \
             particles per height; at ν = 0.45, from F = 4.856: −3.0%; README, \"What accuracy costs\"); \
             an undrained (φ = 0) analysis would take ν near 0.5{other}"
        ));
    }
    notes
}

/// A note for every distinct friction angle of the Mohr–Coulomb slopes with φ > 0 that
/// run the plain SPH divergence (`numerics.kernel_correction: false`): once a slip band
/// shears the particle lattice the plain divergence of its isochoric shear is a
/// compression (`physics::kernel_correction`'s test), which raises the band's pressure
/// and with it the frictional strength, so such a safety factor comes out high (README,
/// "What accuracy costs").
pub fn divergence_notes(specs: &[RunSpec]) -> Vec<String> {
    use crate::study::schema::{MaterialModel, Scene};
    let mut seen: Vec<f64> = Vec::new();
    let mut notes = Vec::new();
    for spec in specs {
        let s = &spec.study;
        let (Scene::Slope(_), Some(_)) = (&s.scene, &s.analysis) else { continue };
        let phi = s.material.friction_angle.unwrap_or(0.0);
        let plain = s.material.model == MaterialModel::MohrCoulomb && !s.numerics.kernel_correction;
        if !plain || phi <= 0.0 || seen.contains(&phi) {
            continue;
        }
        seen.push(phi);
        notes.push(format!(
            "note: a frictional slope (φ = {phi}°) with the plain SPH divergence: a slip band that shears the \
             particle lattice compresses and gains strength, so the safety factor comes out high (the flat \
             c–φ slope: +47% / +16% / +10% over Bishop at 10 / 20 / 40 particles per height, against +25% / \
             +3% / −5 to −8% with the corrected divergence; README, \"What accuracy costs\"); \
             numerics.kernel_correction: true corrects it"
        ));
    }
    notes
}

/// One note when any run draws its heterogeneity per particle
/// (`heterogeneity.correlation_length: 0`, the paper's model): such a field's
/// correlation length is the spacing, so its effect on the result depends on it (README,
/// "Heterogeneity with a correlation length").
pub fn per_particle_notes(specs: &[RunSpec]) -> Vec<String> {
    let per_particle = |s: &RunSpec| s.study.heterogeneity.as_ref().is_some_and(|h| h.correlation_length == Some(0.0));
    if !specs.iter().any(per_particle) {
        return Vec::new();
    }
    vec![
        "note: heterogeneity.correlation_length = 0 draws the Weibull values once per particle (the paper's \
         model): that field's correlation length is the spacing, so its effect depends on scene.spacing (finer, \
         more and smaller weak spots); a length in metres gives the same rock mass at every spacing"
            .into(),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study;

    fn specs(sets: &[&str]) -> Vec<RunSpec> {
        specs_of("vertical_cut", sets)
    }

    fn specs_of(validation_study: &str, sets: &[&str]) -> Vec<RunSpec> {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("studies/validation/{validation_study}.yaml"));
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        study::expand(&study::load_study(&path, &sets).unwrap()).unwrap()
    }

    /// Each method says what its factor scales, once per kind of strength: the vertical
    /// cut (φ = 0) by gravity increase, which equals strength reduction there; the c–φ
    /// slope by gravity increase, a load factor; by strength reduction, limit equilibrium's.
    #[test]
    fn the_method_is_named_with_what_its_factor_means() {
        let cut = method_notes(&specs(&[]));
        assert!(cut.len() == 1 && cut[0].contains("equals strength reduction's factor of safety"), "{cut:?}");
        let cphi = method_notes(&specs_of("slope_cphi", &[]));
        assert!(cphi.len() == 1 && cphi[0].contains("a load factor, not the limit-equilibrium"), "{cphi:?}");
        let sr = method_notes(&specs_of("slope_cphi", &["analysis.method=strength_reduction"]));
        assert!(sr.len() == 1 && sr[0].starts_with("analysis: strength reduction:"), "{sr:?}");
        assert!(method_notes(&specs_of("slope_cphi", &["analysis=null"])).is_empty());
    }

    /// A slope coarser than 20 particles per height gets one note saying what that costs
    /// and which spacing reaches 20; the shipped 20 per height gets none.
    #[test]
    fn coarse_slopes_get_a_resolution_note() {
        let notes = resolution_notes(&specs(&["scene.spacing=1.0"]));
        assert_eq!(notes.len(), 1, "{notes:?}");
        assert!(notes[0].contains("10 particles per slope height") && notes[0].contains("≤ 0.500 m"), "{}", notes[0]);
        assert!(resolution_notes(&specs(&[])).is_empty());
    }

    /// A Mohr–Coulomb slope whose level ground yields below `max_factor` gets one note
    /// with the factor; the vertical cut at ν = 0.3 (1.545, worked by hand in
    /// `physics::plasticity`) does, below a max_factor of 1.5 or with ν = 0.499 it does not.
    #[test]
    fn a_slope_whose_level_ground_yields_gets_a_note() {
        let notes = level_ground_notes(&specs(&[]));
        assert_eq!(notes.len(), 1, "{notes:?}");
        assert!(notes[0].contains("from F = 1.545") && notes[0].contains("K0 = ν/(1 − ν) = 0.43"), "{}", notes[0]);
        assert!(level_ground_notes(&specs(&["analysis.max_factor=1.5"])).is_empty());
        assert!(level_ground_notes(&specs(&["material.poisson_ratio=0.499"])).is_empty());
        // Gravity increase names what strength reduction would give: at φ = 0 the same
        // factor (GI = SR there).
        assert!(notes[0].ends_with("; by strength reduction it yields from F = 1.545"), "{}", notes[0]);
        // The flat c–φ slope's ground yields before the first level.
        let cphi = level_ground_notes(&specs_of("slope_cphi", &[]));
        assert!(cphi.len() == 1 && cphi[0].contains("from F = 0.398"), "{cphi:?}");
        // Its K0 state lies outside the unreduced rock's surface: strength reduction
        // cannot serve either, and the note does not offer it.
        assert!(cphi[0].ends_with("; by strength reduction it yields from F = 0.751"), "{cphi:?}");
    }

    /// A frictional Mohr–Coulomb slope with the plain divergence earns one note; with the
    /// corrected one (the shipped c–φ study), or at φ = 0, none.
    #[test]
    fn a_frictional_slope_with_the_plain_divergence_gets_a_note() {
        let notes = divergence_notes(&specs_of("slope_cphi", &["numerics.kernel_correction=false"]));
        assert_eq!(notes.len(), 1, "{notes:?}");
        assert!(notes[0].contains("φ = 20°") && notes[0].contains("kernel_correction: true"), "{}", notes[0]);
        assert!(divergence_notes(&specs_of("slope_cphi", &[])).is_empty());
        assert!(divergence_notes(&specs(&[])).is_empty(), "the vertical cut has φ = 0");
    }

    /// Hourglass control on a yielding material earns a note; off, or on an elastic
    /// material (the plate it was tuned for), none.
    #[test]
    fn hourglass_on_a_yielding_material_gets_a_note() {
        let notes = hourglass_notes(&specs(&["numerics.hourglass=0.2"]));
        assert_eq!(notes.len(), 1, "{notes:?}");
        assert!(notes[0].contains("numerics.hourglass = 0.2") && notes[0].contains("19%"), "{}", notes[0]);
        assert!(hourglass_notes(&specs(&[])).is_empty());
        // The plate: elastic, shipped with hourglass = 1.25.
        let plate = specs_of("oscillating_plate", &[]);
        assert!(plate[0].study.numerics.hourglass > 0.0);
        assert!(hourglass_notes(&plate).is_empty());
    }
}
