//! The speed benchmark behind `iksph bench`: the oscillating plate at a chosen particle
//! count, timed over a fixed number of steps after the set-up and one warm-up step.

use crate::solver::Solver;
use crate::study::schema::*;
use serde_json::{Value, json};
use std::time::Instant;

/// A Gray et al. plate study with about `particles` plate particles.
pub fn plate_study(particles: usize) -> Study {
    let (length, thickness) = (0.2, 0.02);
    let spacing = (length * thickness / particles as f64).sqrt();
    Study {
        name: "bench-plate".into(),
        seed: 1,
        scene: Scene::Plate(PlateScene {
            length,
            thickness,
            spacing,
            smoothing_ratio: 1.3,
            clamp_length: 0.25 * length,
            tip_velocity_ratio: 0.05,
        }),
        material: Material {
            model: MaterialModel::Elastic,
            density: 1000.0,
            youngs_modulus: 2.0e6,
            poisson_ratio: 0.3975,
            eos: Eos::Linear,
            tensile_strength: None,
            cohesion: None,
            friction_angle: None,
            dilation_angle: None,
        },
        gravity: 0.0,
        numerics: Numerics { damping: Damping::None, ..Numerics::default() },
        run: RunControl { until: Until::EndTime(1.0), output_every: 1000, max_steps: u64::MAX },
        fracture: None,
        heterogeneity: None,
        fissures: None,
        analysis: None,
        monitors: None,
        design: None,
    }
}

pub fn plate(particles: usize, steps: u64) -> anyhow::Result<Value> {
    let study = plate_study(particles);
    let scene = crate::scene::build(&study, study.seed)?;
    let mut solver = Solver::new(scene.model);
    let Timing { secs, cpu, pair_visits, builds } = time_steps(&mut solver, steps)?;
    let n = solver.model.particles.len();
    let n_solid = solver.model.particles.count(crate::sph::Kind::Solid);
    Ok(json!({
        "case": "oscillating_plate",
        "particles": n,
        "plate_particles": n_solid,
        "spacing": match &study.scene { Scene::Plate(s) => s.spacing, _ => 0.0 },
        "steps": steps,
        "dt": solver.dt,
        "threads": rayon::current_num_threads(),
        "wall_seconds": secs,
        "seconds_per_step": secs / steps as f64,
        "cpu_seconds": cpu,
        "cpu_seconds_per_step": cpu.map(|c| c / steps as f64),
        "ns_per_particle_step": secs * 1e9 / (steps as f64 * n as f64),
        "neighbour_pairs": solver.nl.pairs(),
        "neighbour_builds": builds,
        "pair_interactions_per_second": pair_visits as f64 / secs,
    }))
}

/// The compression specimen of `studies/validation/ucs_homogeneous.yaml` at about
/// `particles` solid particles, timed per step in three forms: elastic, brittle (the
/// fracture checks and ξ coupling), and brittle with Weibull heterogeneity and random
/// fissures. The steps are timed from the start, so the brittle forms pay for their
/// checks but break few particles; the cost of each form is what the scene asks for.
pub fn specimen(particles: usize, steps: u64) -> anyhow::Result<Value> {
    const STUDY: &str = include_str!("../../studies/validation/ucs_homogeneous.yaml");
    let spacing = (0.05 * 0.1 / particles as f64).sqrt();
    let base = vec![format!("scene.spacing={spacing}")];
    let variants: [(&str, &[&str]); 3] = [
        (
            "elastic",
            &[
                "material.model=elastic",
                "fracture=null",
                "material.tensile_strength=null",
                "material.cohesion=null",
                "material.friction_angle=null",
            ],
        ),
        ("brittle", &[]),
        (
            "brittle_weibull_fissures",
            &[
                "heterogeneity={weibull_m: 10, properties: [youngs_modulus, cohesion, tensile_strength], mean_is: mean, correlation_length: 0}",
                "fissures={count: 8, length: 0.02, dip: {uniform: {min: 20, max: 70}}, friction_angle: 30, cohesion: 0}",
            ],
        ),
    ];
    let mut out = serde_json::Map::new();
    for (name, sets) in variants {
        out.insert(name.into(), time_specimen(STUDY, &base, sets, steps)?);
    }
    // CPU time where the platform gives it (fairer on a shared machine), else wall time.
    let per =
        |k: &str| out[k]["cpu_seconds_per_step"].as_f64().or(out[k]["seconds_per_step"].as_f64()).unwrap_or(f64::NAN);
    let (elastic, brittle, full) = (per("elastic"), per("brittle"), per("brittle_weibull_fissures"));
    out.insert("brittle_over_elastic".into(), json!(brittle / elastic));
    out.insert("full_over_elastic".into(), json!(full / elastic));
    out.insert("effects".into(), effect_ladder(STUDY, &base, steps)?);
    Ok(Value::Object(out))
}

/// The cost of each effect on the specimen: an elastic specimen without the optional
/// terms, then one term more per row (cumulative), each with its `active_effects`.
fn effect_ladder(study: &str, base: &[String], steps: u64) -> anyhow::Result<Value> {
    const ELASTIC: &[&str] = &[
        "material.model=elastic",
        "fracture=null",
        "material.tensile_strength=null",
        "material.cohesion=null",
        "material.friction_angle=null",
    ];
    let ladder: [(&str, &[&str]); 6] = [
        ("elastic", &["numerics.kernel_correction=false"]),
        ("artificial_stress", &["numerics.artificial_stress=0.3"]),
        ("hourglass", &["numerics.hourglass=1.25"]),
        ("kernel_correction", &["numerics.kernel_correction=true"]),
        ("fracture", &[]),
        (
            "fissures",
            &["fissures={count: 8, length: 0.02, dip: {uniform: {min: 20, max: 70}}, friction_angle: 30, cohesion: 0}"],
        ),
    ];
    let mut sets: Vec<&str> = ELASTIC.to_vec();
    let mut rows = Vec::new();
    for (name, more) in ladder {
        if name == "fracture" {
            sets.retain(|s| !ELASTIC.contains(s));
        }
        sets.extend_from_slice(more);
        let mut row = time_specimen(study, base, &sets, steps)?;
        row["added"] = json!(name);
        rows.push(row);
    }
    Ok(Value::Array(rows))
}

/// One specimen form (`sets` on top of `base`), timed over `steps` steps.
fn time_specimen(study: &str, base: &[String], sets: &[&str], steps: u64) -> anyhow::Result<Value> {
    let mut all = base.to_vec();
    all.extend(sets.iter().map(|s| s.to_string()));
    let loaded = crate::study::load_study_str(study, "bench-specimen.yaml", &all)?;
    let spec = crate::study::expand(&loaded)?.remove(0);
    let scene = crate::scene::build(&spec.study, spec.seed)?;
    let mut solver = Solver::new(scene.model);
    let Timing { secs, cpu, .. } = time_steps(&mut solver, steps)?;
    let n = solver.model.particles.len();
    Ok(json!({
        "particles": n,
        "steps": steps,
        "seconds_per_step": secs / steps as f64,
        "cpu_seconds_per_step": cpu.map(|c| c / steps as f64),
        "ns_per_particle_step": secs * 1e9 / (steps as f64 * n as f64),
        "cpu_ns_per_particle_step": cpu.map(|c| c * 1e9 / (steps as f64 * n as f64)),
        "active_effects": solver.effects.names(&solver.model),
    }))
}

/// The paper's rock slope (`studies/paper/condition_a.yaml`, case A2: fl = 20 m,
/// replicate 0) at `spacing`: the set-up (scene, neighbour lists, the nonlocal
/// averaging list) and `steps` steps of its first gravity level (material limits on,
/// the level's damping), with the study's nonlocal strength (ℓ = 20 m) averaged
/// exactly and over blocks (`fracture.nonlocal_block`, automatic), and with the local
/// criterion in its place, whose difference is the cost of the averaging.
pub fn slope(spacing: f64, steps: u64) -> anyhow::Result<Value> {
    const STUDY: &str = include_str!("../../studies/paper/condition_a.yaml");
    let base =
        [format!("scene.spacing={spacing}"), "design=null".to_string(), "fissures.length.normal.mean=20.0".to_string()];
    let mut out = serde_json::Map::new();
    let forms: [(&str, &[&str]); 3] = [
        ("nonlocal_exact", &["fracture.nonlocal_block=1"]),
        ("nonlocal_blocks", &[]),
        ("local", &["fracture.nonlocal_length=null"]),
    ];
    for (name, sets) in forms {
        let mut all = base.to_vec();
        all.extend(sets.iter().map(|s| s.to_string()));
        let loaded = crate::study::load_study_str(STUDY, "condition_a.yaml", &all)?;
        let spec = crate::study::expand(&loaded)?.remove(0);
        let started = Instant::now();
        let scene = crate::scene::build(&spec.study, spec.seed)?;
        let mut solver = Solver::new(scene.model);
        let setup = started.elapsed().as_secs_f64();
        solver.begin_relaxation();
        let Timing { secs, cpu, pair_visits, builds } = timed(&mut solver, steps)?;
        let n = solver.model.particles.len();
        let averaging_pairs = solver.averaging_pairs();
        out.insert(
            name.into(),
            json!({
                "particles": n,
                "solid_particles": solver.model.particles.count(crate::sph::Kind::Solid),
                "spacing": spacing,
                "threads": rayon::current_num_threads(),
                "setup_seconds": setup,
                "steps": steps,
                "dt": solver.dt,
                "seconds_per_step": secs / steps as f64,
                "cpu_seconds_per_step": cpu.map(|c| c / steps as f64),
                "ns_per_particle_step": secs * 1e9 / (steps as f64 * n as f64),
                "neighbour_pairs": solver.nl.pairs(),
                "averaging_pairs": averaging_pairs,
                "averaging_block": solver.effects.nonlocal_block(),
                "neighbour_builds": builds,
                "pair_interactions_per_second": pair_visits as f64 / secs,
                "active_effects": solver.effects.names(&solver.model),
            }),
        );
    }
    let per = |k: &str| out[k]["seconds_per_step"].as_f64().unwrap_or(f64::NAN);
    let shares = (1.0 - per("local") / per("nonlocal_exact"), 1.0 - per("local") / per("nonlocal_blocks"));
    out.insert("averaging_share_exact".into(), json!(shares.0));
    out.insert("averaging_share_blocks".into(), json!(shares.1));
    Ok(Value::Object(out))
}

/// Case A2 at `spacing` (as [`slope`], blocks form) relaxed first to its elastic
/// geostatic state, as a search's level 0 (on `many` threads; its steps and time
/// reported), then `steps` steps of the first judged level timed from copies of that
/// state (scaled to each gravity factor of `factors` first) on `one` thread and on `many`: the
/// nonlocal average with the failure bound (`physics::failure_bound`, as runs use it)
/// and without, in the same run. From rest (as [`slope`] starts) nothing is stressed,
/// so the bound would skip everyone.
pub fn slope_relaxed(
    spacing: f64,
    steps: u64,
    factors: &[f64],
    one: &rayon::ThreadPool,
    many: &rayon::ThreadPool,
) -> anyhow::Result<Value> {
    const STUDY: &str = include_str!("../../studies/paper/condition_a.yaml");
    let sets =
        [format!("scene.spacing={spacing}"), "design=null".to_string(), "fissures.length.normal.mean=20.0".to_string()];
    let loaded = crate::study::load_study_str(STUDY, "condition_a.yaml", &sets)?;
    let spec = crate::study::expand(&loaded)?.remove(0);
    let analysis = spec.study.analysis.clone().ok_or_else(|| anyhow::anyhow!("condition_a.yaml has no analysis"))?;
    let started = Instant::now();
    let mut relaxed = many.install(|| -> anyhow::Result<Solver> {
        Ok(Solver::new(crate::scene::build(&spec.study, spec.seed)?.model))
    })?;
    let setup = started.elapsed().as_secs_f64();
    let relaxing = Instant::now();
    many.install(|| crate::stability::relax_geostatic(&mut relaxed, &analysis, spec.study.run.max_steps))
        .map_err(|m| anyhow::anyhow!("the geostatic relaxation diverged: {m}"))?;
    let geostatic = json!({
        "steps": relaxed.step,
        "seconds": relaxing.elapsed().as_secs_f64(),
        "threads": many.current_num_threads(),
    });
    let n = relaxed.model.particles.len();
    let solid = relaxed.model.particles.count(crate::sph::Kind::Solid);
    let mut out = serde_json::Map::new();
    out.insert("particles".into(), json!(n));
    out.insert("solid_particles".into(), json!(solid));
    out.insert("spacing".into(), json!(spacing));
    out.insert("setup_seconds".into(), json!(setup));
    out.insert("geostatic".into(), geostatic);
    out.insert("active_effects".into(), json!(relaxed.effects.names(&relaxed.model)));
    let start_factor = relaxed.model.gravity_factor;
    // One pool of one thread each way is timed once.
    let pools = if many.current_num_threads() == 1 { vec![one] } else { vec![one, many] };
    let mut at = Vec::new();
    for &factor in factors {
        // Scaled to `factor` as a level's scaled start would (exact for the elastic state).
        let mut scaled = relaxed.clone();
        if factor != start_factor {
            crate::stability::start::scale_state(&mut scaled, factor / start_factor);
            scaled.model.gravity_factor = factor;
        }
        scaled.state_changed();
        scaled.begin_relaxation();
        let mut timings = serde_json::Map::new();
        timings.insert("gravity_factor".into(), json!(factor));
        for &pool in &pools {
            let threads = pool.current_num_threads();
            for bounded in [true, false] {
                let mut solver = scaled.clone();
                if !bounded {
                    solver.average_without_bound();
                }
                let formed = solver.averages_formed;
                let Timing { secs, cpu, .. } = pool.install(|| timed(&mut solver, steps))?;
                let name = format!(
                    "{}_{threads}_thread{}",
                    if bounded { "bounded" } else { "unbounded" },
                    if threads == 1 { "" } else { "s" }
                );
                timings.insert(
                    name,
                    json!({
                        "seconds_per_step": secs / steps as f64,
                        "cpu_seconds_per_step": cpu.map(|c| c / steps as f64),
                        "averages_per_step": (solver.averages_formed - formed) as f64 / steps as f64,
                    }),
                );
            }
        }
        at.push(Value::Object(timings));
    }
    out.insert("levels".into(), json!(at));
    Ok(Value::Object(out))
}

/// What the timed steps cost: wall and CPU seconds, pair visits, neighbour rebuilds.
struct Timing {
    secs: f64,
    cpu: Option<f64>,
    pair_visits: u64,
    builds: u64,
}

/// One undamped warm-up step, then `steps` timed ones.
fn time_steps(solver: &mut Solver, steps: u64) -> anyhow::Result<Timing> {
    solver.end_relaxation();
    solver.advance().map_err(|d| anyhow::anyhow!(d.message))?;
    timed(solver, steps)
}

/// `steps` steps from the solver's state as it is, timed.
fn timed(solver: &mut Solver, steps: u64) -> anyhow::Result<Timing> {
    let (pairs, builds) = (solver.pair_visits, solver.nl.builds);
    let (started, cpu_before) = (Instant::now(), process_cpu_seconds());
    for _ in 0..steps {
        solver.advance().map_err(|d| anyhow::anyhow!(d.message))?;
    }
    let secs = started.elapsed().as_secs_f64();
    let cpu = process_cpu_seconds().zip(cpu_before).map(|(b, a)| b - a);
    Ok(Timing { secs, cpu, pair_visits: solver.pair_visits - pairs, builds: solver.nl.builds - builds })
}

/// CPU time (user + system) of this process so far, from /proc/self/stat (Linux; None
/// elsewhere): on a shared machine the wall time per step also counts the time other
/// processes held the core, the CPU time does not (PySPH's script reports both too).
fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; utime and stime are fields 14 and 15.
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    // USER_HZ, 100 on Linux.
    Some(ticks / 100.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The relaxed slope bench at a coarse spacing: the geostatic state is reached, and
    /// from it the bound forms fewer averages than there are solid particles while the
    /// unbounded form averages every one (the same state, the same steps).
    #[test]
    fn the_relaxed_slope_bench_times_the_bound_against_none() {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let r = slope_relaxed(8.0, 20, &[1.0, 2.5], &pool, &pool).expect("bench");
        assert!(r["geostatic"]["steps"].as_u64().unwrap() > 100, "{}", r["geostatic"]);
        let solid = r["solid_particles"].as_f64().unwrap();
        let per_step = |level: usize, k: &str| r["levels"][level][k]["averages_per_step"].as_f64().unwrap();
        assert_eq!(per_step(0, "unbounded_1_thread"), solid);
        assert!(per_step(0, "bounded_1_thread") < 0.5 * solid, "{}", r["levels"][0]);
        assert!(r["levels"][0].get("bounded_2_threads").is_none());
        // Scaled to 2.5 g the stresses are 2.5 times larger: more averages to form.
        assert_eq!(r["levels"][1]["gravity_factor"], 2.5);
        assert!(per_step(1, "bounded_1_thread") > per_step(0, "bounded_1_thread"), "{}", r["levels"][1]);
    }
}
