//! End-to-end tests of the study module: file text in, messages (with lines) out.

use super::*;

/// A valid elastic column. Line numbers matter: the tests quote them.
pub(super) const BASE: &str = "\
name: test-column
seed: 1
scene:
  kind: column
  width: 1.0
  height: 2.0
  spacing: 0.05
material:
  model: elastic
  density: 2000.0
  youngs_modulus: 1.0e8
  poisson_ratio: 0.3
gravity: 9.81
";

pub(super) const ORIGIN: &str = "studies/t.yaml";

/// BASE with `from` replaced by `to` (which must occur) and `extra` appended.
pub(super) fn text(edits: &[(&str, &str)], extra: &str) -> String {
    let mut t = BASE.to_string();
    for (from, to) in edits {
        assert!(t.contains(from), "{from} not in BASE");
        t = t.replacen(from, to, 1);
    }
    t + extra
}

pub(super) fn load(t: &str, sets: &[&str]) -> Result<LoadedStudy, StudyError> {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    load_study_str(t, ORIGIN, &sets)
}

pub(super) fn error(t: &str, sets: &[&str]) -> String {
    match load(t, sets) {
        Ok(_) => panic!("expected an error for:\n{t}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn base_loads_with_floats_and_defaults() {
    let l = load(BASE, &[]).unwrap();
    assert_eq!(l.study.material.youngs_modulus, 1.0e8);
    assert_eq!(l.study.numerics.cfl, 0.25);
    assert!(l.value["material"]["youngs_modulus"].is_f64());
    assert_eq!(l.lines.get("material.poisson_ratio"), Some(12));
    let runs = expand(&l).unwrap();
    assert_eq!(runs.len(), 1);
    assert_eq!((runs[0].run_index, runs[0].case_id, runs[0].sample), (0, 0, None));
    assert_eq!(runs[0].seed, run_seed(1, 0, 0));
    assert_eq!(runs[0].study, l.study);
}

#[test]
fn unknown_keys_top_level_and_nested() {
    let e = error(&text(&[], "colour: red\n"), &[]);
    assert!(e.starts_with("studies/t.yaml:14: unknown key colour; allowed here: name, seed, scene"), "{e}");
    let e = error(&text(&[("  density:", "  densty:")], ""), &[]);
    assert!(
        e.starts_with(
            "studies/t.yaml:10: unknown key material.densty (did you mean density?); allowed here: model, density,"
        ),
        "{e}"
    );
    let e = error(&text(&[("  spacing: 0.05", "  spacing: 0.05\n  colour: 1")], ""), &[]);
    assert!(e.starts_with("studies/t.yaml:8: unknown key scene.colour;"), "{e}");
    assert!(e.ends_with("(scene kind column)"), "{e}");
}

#[test]
fn negative_density() {
    let e = error(&text(&[("density: 2000.0", "density: -2000")], ""), &[]);
    assert_eq!(e, "studies/t.yaml:10: material.density = -2000 is out of range: allowed 0 < ρ ≤ 1e5 kg/m³");
}

#[test]
fn poisson_ratio_at_or_above_half() {
    for v in ["0.5", "0.7"] {
        let e = error(&text(&[("poisson_ratio: 0.3", &format!("poisson_ratio: {v}"))], ""), &[]);
        assert_eq!(e, format!("studies/t.yaml:12: material.poisson_ratio = {v} is out of range: allowed -1 < ν < 0.5"));
    }
}

#[test]
fn spacing_larger_than_the_body() {
    let e = error(&text(&[("spacing: 0.05", "spacing: 2.0")], ""), &[]);
    assert!(
        e.starts_with(
            "studies/t.yaml:7: scene.spacing = 2 is out of range: allowed 0 < dx ≤ 0.3333 m, at most a third of the smallest body dimension (scene.width = 1)"
        ),
        "{e}"
    );
    let e = error(&text(&[("spacing: 0.05", "spacing: 0")], ""), &[]);
    assert_eq!(e, "studies/t.yaml:7: scene.spacing = 0 is out of range: allowed dx > 0 m");
}

#[test]
fn wrong_type() {
    let e = error(&text(&[("density: 2000.0", "density: \"heavy\"")], ""), &[]);
    assert_eq!(e, "studies/t.yaml:10: material.density: invalid type: string \"heavy\", expected a number");
    let e = error(&text(&[("seed: 1", "seed: 1.5")], ""), &[]);
    assert!(
        e.starts_with("studies/t.yaml:2: seed: invalid type: floating point `1.5`, expected a whole number ≥ 0"),
        "{e}"
    );
}

#[test]
fn missing_keys_point_at_their_parent() {
    let e = error(&text(&[("  youngs_modulus: 1.0e8\n", "")], ""), &[]);
    assert_eq!(e, "studies/t.yaml:8: material.youngs_modulus is required");
    let e = error(&text(&[("gravity: 9.81\n", "")], ""), &[]);
    assert_eq!(e, "studies/t.yaml: gravity is required");
}

#[test]
fn all_range_problems_at_once_in_line_order() {
    let t = text(
        &[("poisson_ratio: 0.3", "poisson_ratio: 0.6"), ("density: 2000.0", "density: 0")],
        "numerics: {cfl: 1.5}\n",
    );
    let e = error(&t, &[]);
    let lines: Vec<&str> = e.lines().collect();
    assert_eq!(lines.len(), 3, "{e}");
    assert!(lines[0].starts_with("studies/t.yaml:10: material.density = 0"), "{e}");
    assert!(lines[1].starts_with("studies/t.yaml:12: material.poisson_ratio = 0.6"), "{e}");
    assert_eq!(lines[2], "studies/t.yaml:14: numerics.cfl = 1.5 is out of range: allowed 0 < C ≤ 1");
}

#[test]
fn yaml_syntax_error_has_line_and_column() {
    let e = error(&text(&[("  width: 1.0", "  width: [1.0")], ""), &[]);
    assert!(e.starts_with("studies/t.yaml:"), "{e}");
    assert!(e.contains("YAML syntax error"), "{e}");
    let e = error(&text(&[("  height: 2.0", "  height: 2.0\n  width: 3")], ""), &[]);
    assert!(e.starts_with("studies/t.yaml:7:3: duplicate key scene.width: a key may appear only once"), "{e}");
}

#[test]
fn set_overrides_values() {
    let l = load(BASE, &["material.density=2500", "numerics.damping=kinetic", "run.until={end_time: 0.5}"]).unwrap();
    assert_eq!(l.study.material.density, 2500.0);
    assert_eq!(l.study.numerics.damping, Damping::Kinetic);
    assert_eq!(l.study.run.until, Until::EndTime(0.5));
    let l = load(
        BASE,
        &[
            "fissures={count: 5, length: 2, dip: 30, friction_angle: 30, cohesion: 0}",
            "fissures.length={normal: {mean: 0.2, sd: 0.02}}",
        ],
    )
    .unwrap();
    let f = l.study.fissures.unwrap();
    assert_eq!(f.length, Some(Dist::Random(RandomDist::Normal { mean: 0.2, sd: 0.02 })));
    // The last override wins.
    let l = load(BASE, &["gravity=1", "gravity=2"]).unwrap();
    assert_eq!(l.study.gravity, 2.0);
}

#[test]
fn set_errors_name_the_override() {
    let e = error(BASE, &["material.density=-1"]);
    assert_eq!(
        e,
        "studies/t.yaml: --set material.density: material.density = -1 is out of range: allowed 0 < ρ ≤ 1e5 kg/m³"
    );
    let e = error(BASE, &["material.densty=1"]);
    assert!(
        e.starts_with("studies/t.yaml: --set material.densty: unknown key material.densty (did you mean density?)"),
        "{e}"
    );
    let e = error(BASE, &["material.density=heavy"]);
    assert_eq!(
        e,
        "studies/t.yaml: --set material.density: material.density: invalid type: string \"heavy\", expected a number"
    );
    // A fissures block made by `--set` alone lacks the joints' strength (no default: a
    // property of the rock) and the random fissures' length and dip.
    let e = error(BASE, &["fissures.count=5"]);
    assert_eq!(
        e,
        "studies/t.yaml: --set fissures.count: fissures.friction_angle is required with fissures: the joints' \
         friction angle φ_j in degrees, 0 ≤ φ_j < 90 (basic friction of smooth rock joints 25–35°, Barton & \
         Choubey 1977)\nstudies/t.yaml: --set fissures.count: fissures.cohesion is required with fissures: the \
         joints' cohesion c_j in Pa, c_j ≥ 0 (0 for an open or clean joint)\nstudies/t.yaml: --set \
         fissures.count: fissures.length is required for random fissures (fissures.count or density)\n\
         studies/t.yaml: --set fissures.count: fissures.dip is required for random fissures (fissures.count or \
         density)"
    );
    let e = error(&text(&[], "fissures:\n  count: 2\n  length: 1\n  dip: 30\n  friction_angle: 30\n"), &[]);
    assert!(e.starts_with("studies/t.yaml:14: fissures.cohesion is required with fissures"), "{e}");
    let e = error(BASE, &["material.density.x=1"]);
    assert_eq!(
        e,
        "studies/t.yaml: --set material.density.x: cannot set material.density.x: material.density is the number 2000.0, not a mapping, so it has no key `x`"
    );
    let e = error(BASE, &["gravity"]);
    assert!(e.starts_with("studies/t.yaml: --set gravity: expected KEY=VALUE"), "{e}");
    // A whole section replaced by --set: problems inside it are the override's.
    let e = error(BASE, &["material={model: elastic, density: 1, youngs_modulus: 1, poisson_ratio: 0.5}"]);
    assert!(e.starts_with("studies/t.yaml: --set material: material.poisson_ratio = 0.5 is out of range"), "{e}");
    // Problems elsewhere in the file keep their lines.
    let e = error(&text(&[("poisson_ratio: 0.3", "poisson_ratio: 0.5")], ""), &["material.density=2500"]);
    assert!(e.starts_with("studies/t.yaml:12: material.poisson_ratio = 0.5"), "{e}");
}

#[test]
fn material_models_require_and_refuse_strength_keys() {
    let e = error(&text(&[("poisson_ratio: 0.3", "poisson_ratio: 0.3\n  cohesion: 1.0e6")], ""), &[]);
    assert_eq!(
        e,
        "studies/t.yaml:13: material.cohesion is not used by material.model elastic; remove it (or choose brittle or mohr_coulomb)"
    );
    let e = error(
        &text(
            &[
                ("model: elastic", "model: brittle"),
                ("poisson_ratio: 0.3", "poisson_ratio: 0.3\n  cohesion: 1.0e6\n  friction_angle: 30"),
            ],
            "",
        ),
        &[],
    );
    assert_eq!(e, "studies/t.yaml:8: material.tensile_strength is required for material.model brittle");
    let mc = "poisson_ratio: 0.3\n  cohesion: 1.0e6\n  friction_angle: 30\n  dilation_angle: 40";
    let e = error(&text(&[("model: elastic", "model: mohr_coulomb"), ("poisson_ratio: 0.3", mc)], ""), &[]);
    assert_eq!(
        e,
        "studies/t.yaml:15: material.dilation_angle = 40 is out of range: allowed 0 ≤ ψ ≤ 30° (the dilation angle may not exceed material.friction_angle)"
    );
    let e = error(
        &text(
            &[
                ("model: elastic", "model: mohr_coulomb"),
                ("poisson_ratio: 0.3", "poisson_ratio: 0.3\n  cohesion: -1\n  friction_angle: 90\n  dilation_angle: 0"),
            ],
            "",
        ),
        &[],
    );
    assert!(e.contains(":13: material.cohesion = -1 is out of range: allowed c ≥ 0 Pa"), "{e}");
    assert!(e.contains(":14: material.friction_angle = 90 is out of range: allowed 0 ≤ φ < 90°"), "{e}");
}

#[test]
fn sections_are_range_checked() {
    let cases: &[(&str, &str)] = &[
        ("run: {output_every: 0}\n", "studies/t.yaml:14: run.output_every = 0 is out of range: allowed ≥ 1"),
        (
            "run: {until: {end_time: -1}}\n",
            "studies/t.yaml:14: run.until.end_time = -1 is out of range: allowed t_end > 0 s",
        ),
        (
            "numerics: {artificial_stress: 1.5}\n",
            "studies/t.yaml:14: numerics.artificial_stress = 1.5 is out of range: allowed 0 ≤ ε ≤ 1",
        ),
        (
            "numerics: {hourglass: -0.5}\n",
            "studies/t.yaml:14: numerics.hourglass = -0.5 is out of range: allowed 0 ≤ α_HG ≤ 1000",
        ),
        (
            "numerics: {hourglass_viscosity: 1.5}\n",
            "studies/t.yaml:14: numerics.hourglass_viscosity = 1.5 is out of range: allowed 0 ≤ β_HG ≤ 1",
        ),
        (
            "numerics: {damping: {local: {fraction: 1.2}}}\n",
            "studies/t.yaml:14: numerics.damping.local.fraction = 1.2 is out of range: allowed 0 < α < 1",
        ),
        (
            "numerics:\n  artificial_viscosity: {alpha: -1, beta: 1}\n",
            "studies/t.yaml:15: numerics.artificial_viscosity.alpha = -1 is out of range: allowed α ≥ 0",
        ),
        (
            "analysis: {method: gravity_increase, start: 2, max_factor: 1}\n",
            "studies/t.yaml:14: analysis.max_factor = 1 is out of range: allowed max_factor > 2 (must exceed analysis.start)",
        ),
        ("monitors: [crest]\n", "studies/t.yaml:14: monitors[0] = crest needs scene kind slope, not column"),
        (
            "fissures: {density: 1, count: 2, length: 1, dip: 0, friction_angle: 30, cohesion: 0}\n",
            "studies/t.yaml:14: fissures.density and fissures.count are exclusive: give exactly one",
        ),
        (
            "fissures: {count: 2, length: {normal: {mean: -1, sd: 1}}, dip: 200, friction_angle: 30, cohesion: 0}\n",
            "studies/t.yaml:14: fissures.length.normal.mean = -1 is out of range: allowed mean > 0",
        ),
        (
            "fissures:\n  count: 2\n  length: 1\n  dip: {uniform: {min: 50, max: 10}}\n  friction_angle: 30\n  cohesion: 0\n",
            "studies/t.yaml:17: fissures.dip.uniform.max = 10 must be greater than fissures.dip.uniform.min = 50",
        ),
        (
            "fissures:\n  traces:\n    - {centre: [1, 2], length: 0.5, dip: 30}\n    - {centre: [1, 2], length: 0, dip: 30}\n  friction_angle: 30\n  cohesion: 0\n",
            "studies/t.yaml:17: fissures.traces[1].length = 0 is out of range: allowed fl > 0 m",
        ),
        (
            "fissures:\n  traces: [{centre: [1, 2], length: 1, dip: 200}]\n  friction_angle: 30\n  cohesion: 0\n",
            "studies/t.yaml:15: fissures.traces[0].dip = 200 is out of range: allowed -90 ≤ θ ≤ 180°",
        ),
        (
            "fissures:\n  traces: [{centre: [1, 2], length: 1, dip: 20}]\n  length: 3\n  friction_angle: 30\n  cohesion: 0\n",
            "studies/t.yaml:16: fissures.length describes random fissures, and there are none: give fissures.count or density, or remove it",
        ),
        (
            "fissures: {friction_angle: 30, cohesion: 0}\n",
            "studies/t.yaml:14: fissures needs random fissures (exactly one of density, in fissures per m², and count) or fissures placed by hand (traces), or both",
        ),
        (
            "fissures:\n  traces: [{centre: [1, 2], length: 1, angle: 20}]\n",
            "studies/t.yaml:15: unknown key fissures.traces[0].angle",
        ),
        (
            "heterogeneity: {weibull_m: 0, properties: [cohesion], mean_is: scale, correlation_length: 0}\n",
            "studies/t.yaml:14: heterogeneity.weibull_m = 0 is out of range: allowed m > 0",
        ),
        (
            "fracture: {coupling: pairwise}\n",
            "studies/t.yaml:14: fracture applies to material.model brittle only, not elastic; remove it",
        ),
        ("material.eos: linear\n", "studies/t.yaml:14: unknown key material.eos;"),
    ];
    for (extra, want) in cases {
        let e = error(&text(&[], extra), &[]);
        assert!(e.starts_with(want), "for {extra:?}\n got: {e}\nwant: {want}");
    }
    let e = error(&text(&[], "fissures: {count: 2, length: 1, dip: 200, friction_angle: 30, cohesion: 0}\n"), &[]);
    assert_eq!(e, "studies/t.yaml:14: fissures.dip = 200 is out of range: allowed -90 ≤ value ≤ 180");
    let e = error(
        &text(
            &[],
            "heterogeneity: {weibull_m: 3, properties: [youngs_modulus, cohesion, youngs_modulus], mean_is: mean, \
             correlation_length: 0}\n",
        ),
        &[],
    );
    assert!(
        e.contains(
            "heterogeneity.properties[1] = cohesion does not apply: material.model elastic has no material.cohesion"
        ),
        "{e}"
    );
    assert!(e.contains("heterogeneity.properties[2] = youngs_modulus is listed twice"), "{e}");
}

/// `heterogeneity.correlation_length` is required (a physical property has no default):
/// its absence is refused at the block's line with both options; 0 and a length are
/// accepted, also through `--set`; a length too short for the body's field grid is
/// refused with the shortest that fits.
#[test]
fn heterogeneity_needs_a_correlation_length() {
    let block = "heterogeneity:\n  weibull_m: 10\n  properties: [youngs_modulus]\n  mean_is: mean\n";
    let e = error(&text(&[], block), &[]);
    assert!(e.starts_with("studies/t.yaml:14: heterogeneity.correlation_length is required with heterogeneity"), "{e}");
    assert!(e.contains("a length in metres > 0") && e.contains("or 0 for one independent draw per particle"), "{e}");
    for ell in ["0", "0.5"] {
        let study = load(&text(&[], &format!("{block}  correlation_length: {ell}\n")), &[]).unwrap().study;
        assert_eq!(study.heterogeneity.unwrap().correlation_length, Some(ell.parse().unwrap()));
        let set = format!("heterogeneity.correlation_length={ell}");
        let study = load(&text(&[], block), &[&set]).unwrap().study;
        assert_eq!(study.heterogeneity.unwrap().correlation_length, Some(ell.parse().unwrap()));
    }
    // The column is 1 × 2 m: ℓ = 1 mm needs a 16 002 × 32 002 grid.
    let e = error(&text(&[], &format!("{block}  correlation_length: 0.001\n")), &[]);
    assert!(e.starts_with("studies/t.yaml:18: heterogeneity.correlation_length = 0.001: correlation length"), "{e}");
    assert!(e.contains("field grid") && e.contains("the shortest correlation length that fits this body is"), "{e}");
}

const SLOPE: &str = "\
name: slope
seed: 3
scene:
  kind: slope
  spacing: 1.0
  height: 20
  angle: 60
  crest: 10
  toe: 10
  base: 5
material: {model: brittle, density: 2500, youngs_modulus: 1.0e9, poisson_ratio: 0.25,
           tensile_strength: 1.0e5, cohesion: 1.0e6, friction_angle: 35}
gravity: 9.81
";

#[test]
fn slopes_and_other_scenes() {
    assert!(load(SLOPE, &[]).is_ok());
    let e = load(&SLOPE.replace("  toe: 10\n", ""), &[]).unwrap_err().to_string();
    assert!(e.starts_with("studies/t.yaml:3: scene.toe is required for a parametric slope"), "{e}");
    let e = load(SLOPE, &["scene.polygon=[[0, 0], [10, 0], [0, 10]]"]).unwrap_err().to_string();
    assert!(e.starts_with("studies/t.yaml:6: scene.height cannot be combined with scene.polygon"), "{e}");
    assert_eq!(e.lines().count(), 5, "{e}");
    let e = load(SLOPE, &["scene.angle=95"]).unwrap_err().to_string();
    assert_eq!(e, "studies/t.yaml: --set scene.angle: scene.angle = 95 is out of range: allowed 0 < β ≤ 90°");
    let e = load(SLOPE, &["scene.base=2"]).unwrap_err().to_string();
    assert!(e.contains("scene.spacing = 1 is out of range: allowed 0 < dx ≤ 0.6666 m, at most a third of the smallest body dimension (scene.base = 2)"), "{e}");
    let plate = "name: p\nseed: 1\nscene: {kind: plate, length: 0.2, thickness: 0.02, spacing: 0.002, clamp_length: 0.04, tip_velocity_ratio: 1.0}\nmaterial: {model: elastic, density: 1000, youngs_modulus: 2.0e6, poisson_ratio: 0.3975}\ngravity: 0\n";
    let e = load(plate, &[]).unwrap_err().to_string();
    assert_eq!(e, "studies/t.yaml:3: scene.tip_velocity_ratio = 1 is out of range: allowed 0 < V_f/c0 < 1");
    let spec = "name: s\nseed: 1\nscene: {kind: specimen, width: 0.05, height: 0.1, spacing: 0.005, strain_rate: 0, max_strain: 0.6}\nmaterial: {model: elastic, density: 1000, youngs_modulus: 2.0e6, poisson_ratio: 0.3}\ngravity: 0\n";
    let e = load(spec, &[]).unwrap_err().to_string();
    assert!(e.contains("scene.strain_rate = 0 is out of range: allowed strain rate > 0 1/s"), "{e}");
    assert!(e.contains("scene.max_strain = 0.6 is out of range: allowed 0 < max strain ≤ 0.5"), "{e}");
}

#[test]
fn load_study_reads_files() {
    let dir = std::env::temp_dir().join(format!("iksph-study-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("x.yaml");
    std::fs::write(&path, text(&[("poisson_ratio: 0.3", "poisson_ratio: 0.5")], "")).unwrap();
    let e = load_study(&path, &[]).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!("{}:12: material.poisson_ratio = 0.5 is out of range: allowed -1 < ν < 0.5", path.display())
    );
    assert_eq!(e.kind(), ErrorKind::Range);
    std::fs::write(&path, BASE).unwrap();
    let l = load_study(&path, &[]).unwrap();
    assert_eq!(l.source, BASE);
    assert_eq!(l.path, path);
    let e = load_study(&dir.join("missing.yaml"), &[]).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Io);
    assert!(e.to_string().contains("missing.yaml: cannot read the study file"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
