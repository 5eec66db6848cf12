//! A run's state for ParaView (`iksph run --vtk`, `iksph reproduce --vtk`): the
//! particles with the columns of particles.parquet, the fissures as line cells, and a
//! `.pvd` that opens both at once; for a stability search also every level's end
//! state as a time series (`Series`). output::vtk writes the files.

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

/// The end state of every level of a stability search as a ParaView time series:
/// `dir/levels/level_K.vtp` for K = 0 (the geostatic state), 1, 2, … in the order the
/// search ran them, and `dir/levels.pvd`, whose time step K is level K (the factors
/// are not monotonic under bisection, so they cannot be the time axis; each file's
/// point data carry `factor` and `stable`), with the fissures as a second part.
#[derive(Debug)]
pub struct Series {
    dir: std::path::PathBuf,
    written: Mutex<Vec<String>>,
    /// The first error (later levels are not written after one).
    error: Mutex<Option<anyhow::Error>>,
}

impl Series {
    pub fn new(dir: &Path) -> Series {
        Series { dir: dir.to_path_buf(), written: Default::default(), error: Default::default() }
    }

    /// Writes level K's file (the observer of `execute_observed`).
    pub fn level(&self, solver: &Solver, level: &Level) {
        let (mut written, mut error) = (lock(&self.written), lock(&self.error));
        if error.is_some() {
            return;
        }
        let k = written.len();
        let file = format!("levels/level_{k}.vtp");
        let write = || -> anyhow::Result<()> {
            std::fs::create_dir_all(self.dir.join("levels"))?;
            let mut table = super::tables::particles(solver)?;
            let n = table.n_rows();
            table.add("factor", ColumnData::F64(vec![level.factor; n]))?;
            table.add("stable", ColumnData::F64(vec![if level.stable { 1.0 } else { 0.0 }; n]))?;
            vtk::write_points(&self.dir.join(&file), &table, ("x", "y"), CODES)
        };
        match write() {
            Ok(()) => written.push(file),
            Err(e) => *error = Some(e),
        }
    }

    /// Writes `levels.pvd` (and the fissures) after the run; the files written, or the
    /// first error.
    pub fn finish(self, solver: &Solver) -> anyhow::Result<Vec<String>> {
        if let Some(e) = self.error.into_inner().unwrap_or_else(|p| p.into_inner()) {
            return Err(e);
        }
        let mut files = self.written.into_inner().unwrap_or_else(|p| p.into_inner());
        if files.is_empty() {
            return Ok(files);
        }
        let fissures = write_fissures(&self.dir, solver)?;
        let mut sets = Vec::new();
        for (k, file) in files.iter().enumerate() {
            sets.push(DataSet { time: k as f64, part: 0, file });
            if fissures {
                sets.push(DataSet { time: k as f64, part: 1, file: "fissures.vtp" });
            }
        }
        vtk::write_collection(&self.dir.join("levels.pvd"), &sets)?;
        files.push("levels.pvd".into());
        Ok(files)
    }
}
