//! Result → tables. Column names are a public interface (README "Output files").

use crate::output::table::{ColumnData, Table};
use crate::solver::{History, Solver};
use crate::sph::Kind;

/// particles.parquet: the final state, a row per particle.
pub fn particles(solver: &Solver) -> anyhow::Result<Table> {
    let p = &solver.model.particles;
    let n = p.len();
    let stress: Vec<[f64; 4]> = (0..n).map(|i| p.stress(i)).collect();
    let comp = |k: usize| ColumnData::F64(stress.iter().map(|s| s[k]).collect());
    Table::new()
        .push("x", ColumnData::F64(p.x.clone()))?
        .push("y", ColumnData::F64(p.y.clone()))?
        .push("vx", ColumnData::F64(p.vx.clone()))?
        .push("vy", ColumnData::F64(p.vy.clone()))?
        .push("rho", ColumnData::F64(p.rho.clone()))?
        .push("p", ColumnData::F64(p.p.clone()))?
        .push("sxx", comp(0))?
        .push("syy", comp(1))?
        .push("sxy", comp(2))?
        .push("szz", comp(3))?
        .push(
            "kind",
            ColumnData::Str(
                p.kind
                    .iter()
                    .map(|k| match k {
                        Kind::Solid => "solid".to_string(),
                        Kind::Wall => "wall".to_string(),
                    })
                    .collect(),
            ),
        )?
        .push("x0", ColumnData::F64(p.x_ref.clone()))?
        .push("y0", ColumnData::F64(p.y_ref.clone()))?
        .push("state", ColumnData::Str(p.state.iter().map(|s| s.name().to_string()).collect()))?
        .push("failed_at", ColumnData::OptF64(p.failed_at.iter().map(|&t| (!t.is_nan()).then_some(t)).collect()))
}

/// history.parquet: a row per output interval.
pub fn history(h: &History) -> anyhow::Result<Table> {
    let mut t = Table::new().push("step", ColumnData::U64(h.step.clone()))?;
    for (name, col) in &h.columns {
        t.add(name.clone(), ColumnData::F64(col.clone()))?;
    }
    Ok(t)
}

/// history.parquet of a stability run: a row per level.
pub fn levels(
    r: &crate::stability::StabilityResult,
    monitors: &[crate::solver::model::MonitorPoint],
) -> anyhow::Result<Table> {
    let l = &r.levels;
    let mut t = Table::new()
        .push("level", ColumnData::U64((0..l.len() as u64).collect()))?
        .push("factor", ColumnData::F64(l.iter().map(|x| x.factor).collect()))?
        .push("start_factor", ColumnData::F64(l.iter().map(|x| x.start_factor).collect()))?
        .push("steps", ColumnData::U64(l.iter().map(|x| x.steps).collect()))?
        .push("stop_reason", ColumnData::Str(l.iter().map(|x| x.stop_reason.name().to_string()).collect()))?
        .push("converged", ColumnData::Bool(l.iter().map(|x| x.converged).collect()))?
        .push("stable", ColumnData::Bool(l.iter().map(|x| x.stable).collect()))?
        .push(
            "start_unbalanced_force_ratio",
            ColumnData::F64(l.iter().map(|x| x.start_unbalanced_force_ratio).collect()),
        )?
        .push("unbalanced_force_ratio", ColumnData::F64(l.iter().map(|x| x.unbalanced_force_ratio).collect()))?
        .push(
            "unbalanced_force_ratio_at_rest",
            ColumnData::F64(l.iter().map(|x| x.unbalanced_force_ratio_at_rest).collect()),
        )?
        .push(
            "unbalanced_force_ratio_at_rest_particles",
            ColumnData::F64(l.iter().map(|x| x.unbalanced_force_ratio_at_rest_particles).collect()),
        )?
        .push("crest_inelastic", ColumnData::F64(l.iter().map(|x| x.crest_inelastic).collect()))?
        .push("mechanism_inelastic", ColumnData::F64(l.iter().map(|x| x.mechanism_inelastic).collect()))?;
    for (k, m) in monitors.iter().enumerate() {
        t.add(format!("{}_dx", m.name), ColumnData::F64(l.iter().map(|x| x.monitor_dx[k]).collect()))?;
        t.add(format!("{}_dy", m.name), ColumnData::F64(l.iter().map(|x| x.monitor_dy[k]).collect()))?;
    }
    t.add("kinetic_energy", ColumnData::F64(l.iter().map(|x| x.kinetic_energy).collect()))?;
    t.add("damping_coefficient", ColumnData::F64(l.iter().map(|x| x.damping_coefficient).collect()))?;
    t.add("cracks_tensile", ColumnData::U64(l.iter().map(|x| x.cracks_tensile).collect()))?;
    t.add("cracks_shear", ColumnData::U64(l.iter().map(|x| x.cracks_shear).collect()))?;
    t.add("wall_seconds", ColumnData::F64(l.iter().map(|x| x.wall_seconds).collect()))?;
    Ok(t)
}

/// The history table of a run: levels for a stability run, output intervals otherwise.
pub fn run_history(r: &super::RunResult) -> anyhow::Result<Table> {
    match &r.stability {
        Some(s) => levels(s, &r.solver.model.monitors),
        None => history(&r.history),
    }
}
