//! A run's state for ParaView (`iksph run --vtk`, `iksph reproduce --vtk`): the
//! particles with the columns of particles.parquet, the fissures as line cells, and a
//! `.pvd` that opens both at once; also time series (`Series`) of a search's levels
//! and of a dynamic run's steps (`--vtk-every`). output::vtk writes the files.

use crate::output::table::ColumnData;
use crate::output::vtk::{self, DataSet};
use crate::solver::Solver;
use crate::stability::Level;
use std::path::Path;
use std::sync::{Mutex, MutexGuard};

/// A lock that a panic elsewhere did not spoil (the data are a list of names).
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// The codes of particles.parquet's string columns in the `.vtp` (README "ParaView").
pub const CODES: vtk::Codes = &[("kind", &["solid", "wall"]), ("state", &["intact", "tensile", "shear", "fissure"])];

/// Writes `dir/particles.vtp`, `dir/fissures.vtp` (when the model has fissures) and
/// `dir/run.pvd`; returns the file names written.
pub fn write(dir: &Path, solver: &Solver) -> anyhow::Result<Vec<String>> {
    std::fs::create_dir_all(dir)?;
    let table = super::tables::particles(solver)?;
    vtk::write_points(&dir.join("particles.vtp"), &table, ("x", "y"), CODES)?;
    let mut files = vec!["particles.vtp"];
    if write_fissures(dir, solver)? {
        files.push("fissures.vtp");
    }
    let sets: Vec<DataSet> = files.iter().enumerate().map(|(part, file)| DataSet { time: 0.0, part, file }).collect();
    vtk::write_collection(&dir.join("run.pvd"), &sets)?;
    files.push("run.pvd");
    Ok(files.into_iter().map(String::from).collect())
}

/// `dir/fissures.vtp` when the model has fissures (true), else nothing.
fn write_fissures(dir: &Path, solver: &Solver) -> anyhow::Result<bool> {
    let fissures = &solver.model.fissures;
    if !fissures.is_empty() {
        let segments: Vec<[f64; 4]> = fissures.iter().map(|f| [f.x0, f.y0, f.x1, f.y1]).collect();
        let data = [
            ("length", fissures.iter().map(|f| f.length).collect()),
            ("dip", fissures.iter().map(|f| f.dip).collect()),
            ("index", (0..fissures.len()).map(|k| k as f64).collect()),
        ];
        vtk::write_segments(&dir.join("fissures.vtp"), &segments, &data)?;
    }
    Ok(!fissures.is_empty())
}

/// A run's states as ParaView time series, written while it runs:
/// - a stability search: the end state of every level, `dir/levels/level_K.vtp` for
///   K = 0 (the geostatic state), 1, 2, … in the order the search ran them, and
///   `dir/levels.pvd`, whose time step K is level K (the factors are not monotonic
///   under bisection, so they cannot be the time axis; each file's point data carry
///   `factor` and `stable`);
/// - a dynamic run (`Series::every`): the state every N steps, taken at the history
///   rows (so N is rounded up to a multiple of `run.output_every`), and the final
///   state, `dir/steps/step_S.vtp` for step S, and `dir/steps.pvd`, whose time axis is
///   the simulated time.
///
/// Both `.pvd` files carry the fissures as a second part.
#[derive(Debug)]
pub struct Series {
    dir: std::path::PathBuf,
    /// Steps between the states of a dynamic run; `None`: levels only.
    every: Option<u64>,
    written: Mutex<Written>,
    /// The first error (later states are not written after one).
    error: Mutex<Option<anyhow::Error>>,
}

#[derive(Debug, Default)]
struct Written {
    levels: Vec<String>,
    /// (simulated time, step, file) of the dynamic run's states.
    steps: Vec<(f64, u64, String)>,
}

impl Series {
    /// The levels of a stability search.
    pub fn new(dir: &Path) -> Series {
        Series { dir: dir.to_path_buf(), every: None, written: Default::default(), error: Default::default() }
    }

    /// The levels of a stability search, and a dynamic run's state every `steps` steps
    /// (at least 1).
    pub fn every(dir: &Path, steps: u64) -> Series {
        Series { every: Some(steps.max(1)), ..Series::new(dir) }
    }

    /// Writes `file` (under `dir`) from the particles table plus `extra` constant
    /// columns; remembers the first error.
    fn write_state(&self, solver: &Solver, file: &str, extra: &[(&str, f64)]) -> bool {
        let mut error = lock(&self.error);
        if error.is_some() {
            return false;
        }
        let write = || -> anyhow::Result<()> {
            let path = self.dir.join(file);
            std::fs::create_dir_all(path.parent().unwrap_or(&self.dir))?;
            let mut table = super::tables::particles(solver)?;
            let n = table.n_rows();
            for (name, value) in extra {
                table.add(*name, ColumnData::F64(vec![*value; n]))?;
            }
            vtk::write_points(&path, &table, ("x", "y"), CODES)
        };
        match write() {
            Ok(()) => true,
            Err(e) => {
                *error = Some(e);
                false
            }
        }
    }

    /// Writes level K's file (the level observer of `execute_observed`).
    pub fn level(&self, solver: &Solver, level: &Level) {
        let k = lock(&self.written).levels.len();
        let file = format!("levels/level_{k}.vtp");
        let stable = if level.stable { 1.0 } else { 0.0 };
        if self.write_state(solver, &file, &[("factor", level.factor), ("stable", stable)]) {
            lock(&self.written).levels.push(file);
        }
    }

    /// Writes the state of a dynamic run when `every` steps have passed since the last
    /// one written (the row observer of `execute_observed`); the first row is written.
    pub fn row(&self, solver: &Solver) {
        let Some(every) = self.every else { return };
        let due = lock(&self.written).steps.last().is_none_or(|&(_, step, _)| solver.step >= step + every);
        if due {
            self.step_state(solver);
        }
    }

    fn step_state(&self, solver: &Solver) {
        let file = format!("steps/step_{}.vtp", solver.step);
        if self.write_state(solver, &file, &[("time", solver.time)]) {
            lock(&self.written).steps.push((solver.time, solver.step, file));
        }
    }

    /// Writes the `.pvd` files (and the fissures) after the run, with the final state
    /// added to a dynamic run's states; the files written, or the first error.
    pub fn finish(self, solver: &Solver) -> anyhow::Result<Vec<String>> {
        let ran_steps = !lock(&self.written).steps.is_empty();
        if ran_steps && lock(&self.written).steps.last().is_some_and(|&(_, step, _)| step != solver.step) {
            self.step_state(solver);
        }
        if let Some(e) = self.error.into_inner().unwrap_or_else(|p| p.into_inner()) {
            return Err(e);
        }
        let written = self.written.into_inner().unwrap_or_else(|p| p.into_inner());
        if written.levels.is_empty() && written.steps.is_empty() {
            return Ok(Vec::new());
        }
        let fissures = write_fissures(&self.dir, solver)?;
        let mut files = Vec::new();
        let timed_levels = written.levels.iter().enumerate().map(|(k, f)| (k as f64, f.as_str())).collect::<Vec<_>>();
        let timed_steps = written.steps.iter().map(|(t, _, f)| (*t, f.as_str())).collect::<Vec<_>>();
        for (name, timed) in [("levels.pvd", timed_levels), ("steps.pvd", timed_steps)] {
            if timed.is_empty() {
                continue;
            }
            let mut sets = Vec::new();
            for (time, file) in &timed {
                sets.push(DataSet { time: *time, part: 0, file });
                if fissures {
                    sets.push(DataSet { time: *time, part: 1, file: "fissures.vtp" });
                }
            }
            vtk::write_collection(&self.dir.join(name), &sets)?;
            files.extend(timed.iter().map(|(_, f)| f.to_string()));
            files.push(name.to_string());
        }
        Ok(files)
    }
}
