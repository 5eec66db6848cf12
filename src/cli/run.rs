//! `iksph run STUDY.yaml`: one run (a study without `design`), or a sweep of every run
//! of its design through [`crate::runner`].

use crate::output::{atomic, parquet_io, provenance};
use crate::runner::progress::RunWatch;
use crate::runner::{self, ProgressMode, Shard, SweepOptions};
use crate::solver::RunStatus;
use crate::study::{self, LoadedStudy, RunSpec};
use anyhow::Context;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(Debug, Args)]
pub struct RunArgs {
    /// The study file (YAML).
    pub study: PathBuf,
    /// Output folder (default: outputs/<study name>/).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores). Results are bit-identical for any number.
    /// A sweep runs one run per thread while it has more runs than threads.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Override a key of the study, validated like the file: --set material.density=2500
    #[arg(long = "set", value_name = "DOTTED.KEY=VALUE")]
    pub set: Vec<String>,
    /// Sweeps: run only the runs with run_index % N == I. Default: from
    /// SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT when set, else the whole design.
    /// Shards write into one folder; the last to finish merges it.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Sweeps: stop at the first run that errors, diverges or does not converge
    /// (runs in progress finish and are kept). Default: record it and go on.
    #[arg(long)]
    pub fail_fast: bool,
    /// Print nothing but errors.
    #[arg(long)]
    pub quiet: bool,
    /// Single runs: also write the final state for ParaView into OUT/vtk/ (particles.vtp
    /// with the columns of particles.parquet, fissures.vtp, run.pvd) and, for a
    /// stability search, every level's end state as a series (levels/, levels.pvd).
    /// For a run of a sweep: `iksph reproduce DIR RUN --vtk`.
    #[arg(long)]
    pub vtk: bool,
    /// Single runs without a stability search (a plate, a specimen, a slope run on
    /// dynamically): also the state every STEPS steps, taken at the history rows
    /// (run.output_every), as a time series on the simulated time (vtk/steps/,
    /// vtk/steps.pvd); implies --vtk.
    #[arg(long, value_name = "STEPS", value_parser = clap::value_parser!(u64).range(1..))]
    pub vtk_every: Option<u64>,
}

pub fn run(args: RunArgs) -> anyhow::Result<ExitCode> {
    // Every run is validated before anything runs.
    let Some((loaded, specs)) = super::load_and_expand(&args.study, &args.set) else {
        return Ok(ExitCode::from(2));
    };
    if !args.quiet {
        for note in resolution_notes(&specs)
            .into_iter()
            .chain(hourglass_notes(&specs))
            .chain(level_ground_notes(&specs))
            .chain(divergence_notes(&specs))
            .chain(per_particle_notes(&specs))
        {
            eprintln!("{note}");
        }
    }
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("outputs").join(&loaded.study.name));
    std::fs::create_dir_all(&out).with_context(|| format!("creating the output folder {}", out.display()))?;
    if loaded.study.design.is_some() {
        if args.vtk || args.vtk_every.is_some() {
            eprintln!(
                "note: --vtk applies to single runs; for a run of this sweep: iksph reproduce DIR RUN_INDEX --vtk"
            );
        }
        sweep(&args, &loaded, &specs, out)
    } else {
        single(&args, &loaded, &specs[0], out)
    }
}

/// A study without design: summary.json, particles.parquet, history.parquet.
fn single(args: &RunArgs, loaded: &LoadedStudy, spec: &RunSpec, out: PathBuf) -> anyhow::Result<ExitCode> {
    if args.shard.is_some() || args.fail_fast {
        eprintln!("note: --shard and --fail-fast apply to designs; this study is a single run");
    }
    let pool = super::thread_pool(args.threads)?;
    let watch = RunWatch::start(ProgressMode::auto(args.quiet));
    let series = super::vtk_series(&out, args.vtk, args.vtk_every);
    let result =
        pool.install(|| super::execute_with_series(&spec.study, spec.seed, &|p| watch.update(p), series.as_ref()));
    watch.finish();
    let result = result?;
    let meta = provenance::study_provenance(&loaded.source, &study::design_hash(loaded), &loaded.overrides);
    let summary = result.summary(&spec.study);
    parquet_io::write_parquet(&out.join("particles.parquet"), &crate::run::tables::particles(&result.solver)?, &meta)?;
    parquet_io::write_parquet(&out.join("history.parquet"), &crate::run::tables::run_history(&result)?, &meta)?;
    atomic::write_json_atomic(&out.join("summary.json"), &summary)?;
    let mut pictures = super::write_pictures(&out, &spec.study, &result);
    if series.is_some() {
        pictures.extend(super::write_vtk(&out, &result, series));
    }
    if !args.quiet {
        println!("{}", serde_json::to_string_pretty(&summary)?);
        let mut wrote = vec!["summary.json".to_string(), "particles.parquet".into(), "history.parquet".into()];
        wrote.extend(pictures);
        println!("wrote {}/{{{}}}", out.display(), wrote.join(", "));
    }
    Ok(if matches!(result.status(), RunStatus::Ok | RunStatus::NoFailure) {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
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

/// The shard from `--shard`, else from the SLURM array variables, else everything.
pub fn shard_of(arg: Option<&str>) -> anyhow::Result<Shard> {
    match arg {
        Some(s) => Shard::parse(s),
        None => Ok(Shard::from_slurm(|k| std::env::var(k).ok())?.unwrap_or(Shard::ALL)),
    }
}

/// Ctrl-C: the first press stops starting runs, the second quits at once (files are
/// written atomically, so nothing half-written is left either way).
fn stop_flag() -> anyhow::Result<&'static AtomicBool> {
    static STOP: AtomicBool = AtomicBool::new(false);
    ctrlc::set_handler(|| {
        if STOP.swap(true, Ordering::SeqCst) {
            eprintln!("\nquit; finished runs are kept: rerun the same command to resume");
            std::process::exit(130);
        }
    })
    .context("cannot install the Ctrl-C handler")?;
    Ok(&STOP)
}

/// Exit codes: 0 every run of the shard has its row (whatever its status), 1 stopped
/// by `--fail-fast`, 130 interrupted; study errors are 2.
fn sweep(args: &RunArgs, loaded: &LoadedStudy, specs: &[RunSpec], out: PathBuf) -> anyhow::Result<ExitCode> {
    let opts = SweepOptions {
        out: out.clone(),
        threads: args.threads,
        shard: shard_of(args.shard.as_deref())?,
        fail_fast: args.fail_fast,
        progress: ProgressMode::auto(args.quiet),
    };
    let mut report = runner::run_sweep(loaded, specs, &opts, stop_flag()?)?;
    report.failed.sort_by_key(|f| f.0);
    let say = |s: String| {
        if !args.quiet {
            println!("{s}");
        }
    };
    say(format!("ran {} run(s), {} failed; {} already done", report.ran, report.failed.len(), report.skipped));
    for (i, status, msg) in report.failed.iter().take(10) {
        say(format!("  run {i}: {status}: {}", msg.as_deref().unwrap_or("")));
    }
    if report.failed.len() > 10 {
        say(format!("  … and {} more: iksph status {}", report.failed.len() - 10, out.display()));
    }
    if let Some(m) = &report.merged {
        say(format!(
            "wrote {} ({} runs){}; next: iksph summarize {}",
            m.runs_path.display(),
            m.runs.len(),
            m.histories_path.as_ref().map(|p| format!(" and {}", p.display())).unwrap_or_default(),
            out.display()
        ));
    } else if !report.interrupted && report.fail_fast_stop.is_none() {
        let dir = out.display();
        say(format!(
            "shard {} done; the other shards' runs are not all in {dir} yet (iksph status \
             {dir}); the last shard to finish merges, or run: iksph merge {dir}",
            opts.shard
        ));
    }
    if report.interrupted {
        eprintln!("interrupted: finished runs are kept; rerun the same command to resume");
        return Ok(ExitCode::from(130));
    }
    if let Some(i) = report.fail_fast_stop {
        eprintln!("--fail-fast: stopped after run {i} failed; rerun without --fail-fast to go on");
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn specs(sets: &[&str]) -> Vec<RunSpec> {
        specs_of("vertical_cut", sets)
    }

    fn specs_of(validation_study: &str, sets: &[&str]) -> Vec<RunSpec> {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("studies/validation/{validation_study}.yaml"));
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        study::expand(&study::load_study(&path, &sets).unwrap()).unwrap()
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
