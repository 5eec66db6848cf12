//! A run's state for ParaView (`iksph run --vtk`, `iksph reproduce --vtk`): the
//! particles with the columns of particles.parquet, the fissures as line cells, and a
//! `.pvd` that opens both at once (output::vtk writes the files).

use crate::output::vtk::{self, DataSet};
use crate::solver::Solver;
use std::path::Path;

/// The codes of particles.parquet's string columns in the `.vtp` (README "ParaView").
pub const CODES: vtk::Codes = &[("kind", &["solid", "wall"]), ("state", &["intact", "tensile", "shear", "fissure"])];

/// Writes `dir/particles.vtp`, `dir/fissures.vtp` (when the model has fissures) and
/// `dir/run.pvd`; returns the file names written.
pub fn write(dir: &Path, solver: &Solver) -> anyhow::Result<Vec<String>> {
    std::fs::create_dir_all(dir)?;
    let table = super::tables::particles(solver)?;
    vtk::write_points(&dir.join("particles.vtp"), &table, ("x", "y"), CODES)?;
    let mut files = vec!["particles.vtp"];
    let fissures = &solver.model.fissures;
    if !fissures.is_empty() {
        let segments: Vec<[f64; 4]> = fissures.iter().map(|f| [f.x0, f.y0, f.x1, f.y1]).collect();
        let data = [
            ("length", fissures.iter().map(|f| f.length).collect()),
            ("dip", fissures.iter().map(|f| f.dip).collect()),
            ("index", (0..fissures.len()).map(|k| k as f64).collect()),
        ];
        vtk::write_segments(&dir.join("fissures.vtp"), &segments, &data)?;
        files.push("fissures.vtp");
    }
    let sets: Vec<DataSet> = files.iter().enumerate().map(|(part, file)| DataSet { time: 0.0, part, file }).collect();
    vtk::write_collection(&dir.join("run.pvd"), &sets)?;
    files.push("run.pvd");
    Ok(files.into_iter().map(String::from).collect())
}
