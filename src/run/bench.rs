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
    solver.end_relaxation();
    solver.advance().map_err(|d| anyhow::anyhow!(d.message))?;
    let pairs_before = solver.pair_visits;
    let builds_before = solver.nl.builds;
    let cpu_before = process_cpu_seconds();
    let started = Instant::now();
    for _ in 0..steps {
        solver.advance().map_err(|d| anyhow::anyhow!(d.message))?;
    }
    let secs = started.elapsed().as_secs_f64();
    let cpu = match (cpu_before, process_cpu_seconds()) {
        (Some(a), Some(b)) => Some(b - a),
        _ => None,
    };
    let n = solver.model.particles.len();
    let n_solid = solver.model.particles.count(crate::sph::Kind::Solid);
    let pair_visits = solver.pair_visits - pairs_before;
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
        "neighbour_builds": solver.nl.builds - builds_before,
        "pair_interactions_per_second": pair_visits as f64 / secs,
    }))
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
