//! ParaView files (run::vtk, output::vtk) read back by an independent reader, the
//! `vtkio` crate: every particle at its position, every column of particles.parquet
//! with its values bit for bit, the state codes, and the fissures as line cells.

use crate::common::scratch;
use iksph::scene;
use iksph::solver::Solver;
use iksph::study::{expand, load_study_str};
use vtkio::model::{Attribute, DataSet, Piece, PolyDataPiece, VertexNumbers};

const STUDY: &str = r#"
name: vtk-block
seed: 3
scene: {kind: column, width: 0.4, height: 0.4, spacing: 0.05}
material: {model: elastic, density: 2000.0, youngs_modulus: 1.0e8, poisson_ratio: 0.25}
gravity: 9.81
fissures: {count: 3, length: 0.2, dip: {uniform: {min: 0.0, max: 90.0}}}
numerics: {damping: none}
run: {until: {end_time: 0.001}}
"#;

fn piece(path: &std::path::Path) -> PolyDataPiece {
    let vtk = vtkio::Vtk::import(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let DataSet::PolyData { pieces, .. } = vtk.data else { panic!("{}: not PolyData", path.display()) };
    assert_eq!(pieces.len(), 1);
    match pieces.into_iter().next().unwrap() {
        Piece::Inline(p) => *p,
        _ => panic!("{}: piece not inline", path.display()),
    }
}

fn array(p: &PolyDataPiece, name: &str) -> Vec<f64> {
    let found = p.data.point.iter().chain(&p.data.cell).find_map(|a| match a {
        Attribute::DataArray(d) if d.name == name => Some(d.data.clone()),
        _ => None,
    });
    found.unwrap_or_else(|| panic!("no array {name}")).cast_into::<f64>().unwrap()
}

fn cells(v: &Option<VertexNumbers>) -> (Vec<u64>, Vec<u64>) {
    match v {
        Some(VertexNumbers::XML { connectivity, offsets }) => (connectivity.clone(), offsets.clone()),
        other => panic!("cells: {other:?}"),
    }
}

#[test]
fn particles_and_fissures_read_back_in_an_independent_reader() {
    let loaded = load_study_str(STUDY, "vtk.yaml", &[]).unwrap_or_else(|e| panic!("{e}"));
    let spec = &expand(&loaded).unwrap()[0];
    let mut solver = Solver::new(scene::build(&spec.study, spec.seed).expect("scene").model);
    for _ in 0..20 {
        solver.advance().expect("step");
    }
    let dir = scratch("vtk");
    let files = iksph::run::vtk::write(&dir, &solver).unwrap();
    assert_eq!(files, ["particles.vtp", "fissures.vtp", "run.pvd"]);

    let p = &solver.model.particles;
    let parts = piece(&dir.join("particles.vtp"));
    let xyz = parts.points.clone().cast_into::<f64>().unwrap();
    assert_eq!(xyz.len(), 3 * p.len());
    for i in 0..p.len() {
        assert_eq!([xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]], [p.x[i], p.y[i], 0.0], "particle {i}");
    }
    let (conn, off) = cells(&parts.verts);
    assert_eq!((conn.len(), off.len(), off.last().copied()), (p.len(), p.len(), Some(p.len() as u64)));
    assert_eq!(array(&parts, "rho"), p.rho);
    assert_eq!(array(&parts, "vy"), p.vy);
    let sxy: Vec<f64> = (0..p.len()).map(|i| p.stress(i)[2]).collect();
    assert_eq!(array(&parts, "sxy"), sxy);
    // Codes: kind 0 solid / 1 wall, state 0 intact ... 3 fissure; never failed = NaN.
    let kind = array(&parts, "kind");
    let state = array(&parts, "state");
    for i in 0..p.len() {
        assert_eq!(kind[i], if p.kind[i] == iksph::sph::Kind::Solid { 0.0 } else { 1.0 }, "kind of {i}");
        let code = ["intact", "tensile", "shear", "fissure"].iter().position(|&s| s == p.state[i].name()).unwrap();
        assert_eq!(state[i], code as f64, "state of {i}");
    }
    assert!(state.contains(&3.0), "the fissures mark band particles");
    assert!(array(&parts, "failed_at").iter().all(|t| t.is_nan()));

    let f = &solver.model.fissures;
    let lines = piece(&dir.join("fissures.vtp"));
    let ends = lines.points.clone().cast_into::<f64>().unwrap();
    let (conn, off) = cells(&lines.lines);
    assert_eq!((conn, off), ((0..2 * f.len() as u64).collect(), (1..=f.len() as u64).map(|k| 2 * k).collect()));
    for (k, fis) in f.iter().enumerate() {
        assert_eq!(ends[6 * k..6 * k + 6], [fis.x0, fis.y0, 0.0, fis.x1, fis.y1, 0.0], "fissure {k}");
    }
    assert_eq!(array(&lines, "length"), f.iter().map(|x| x.length).collect::<Vec<_>>());

    let pvd = std::fs::read_to_string(dir.join("run.pvd")).unwrap();
    assert!(
        pvd.contains(r#"part="0" file="particles.vtp""#) && pvd.contains(r#"part="1" file="fissures.vtp""#),
        "{pvd}"
    );
}

/// A stability search with a ParaView series: one file per level (the geostatic state
/// first), in the order the search ran them, each carrying its factor and verdict as
/// the run's level history records them, and levels.pvd listing them with the
/// fissures as a second part. The run itself is the one without the series.
#[test]
fn a_search_writes_every_level_as_a_series() {
    let study = r#"
name: vtk-series
seed: 5
scene: {kind: slope, height: 4.0, angle: 90.0, crest: 4.0, toe: 0.0, base: 0.0, spacing: 0.5}
material: {model: mohr_coulomb, density: 2000.0, youngs_modulus: 1.0e8, poisson_ratio: 0.3,
           cohesion: 4.0e4, friction_angle: 0.0, dilation_angle: 0.0}
gravity: 9.81
fissures: {count: 1, length: 1.0, dip: 30.0}
analysis: {method: gravity_increase, start: 1.0, step: 0.5, tolerance: 0.25, max_factor: 4.0}
numerics: {artificial_stress: 0.0, damping: adaptive, equilibrium_tolerance: 1.0e-3}
run: {max_steps: 4000}
"#;
    let loaded = load_study_str(study, "series.yaml", &[]).unwrap_or_else(|e| panic!("{e}"));
    let spec = &expand(&loaded).unwrap()[0];
    let dir = scratch("vtk-series");
    let series = iksph::run::vtk::Series::new(&dir);
    let observe = |s: &Solver, l: &iksph::stability::Level| series.level(s, l);
    let r = iksph::run::execute_observed(&spec.study, spec.seed, &|_| {}, Some(&observe)).unwrap();
    let plain = iksph::run::execute(&spec.study, spec.seed).unwrap();
    let files = series.finish(&r.solver).unwrap();
    let levels = &r.stability.as_ref().expect("a search").levels;
    assert!(levels.len() >= 2, "{levels:?}");
    assert_eq!(files.len(), levels.len() + 2, "{files:?}"); // + geostatic, + levels.pvd
    assert_eq!(r.summary(&spec.study)["sf"], plain.summary(&spec.study)["sf"]);
    assert_eq!(r.solver.model.particles.x, plain.solver.model.particles.x);
    let n = r.solver.model.particles.len();
    for (k, file) in files[..files.len() - 1].iter().enumerate() {
        let piece = piece(&dir.join(file));
        let (factor, stable) = (array(&piece, "factor"), array(&piece, "stable"));
        assert_eq!(factor.len(), n);
        if k == 0 {
            assert_eq!(factor[0], 1.0, "the geostatic state under the starting factor");
        } else {
            let l = &levels[k - 1];
            assert!(factor.iter().all(|&f| f == l.factor), "{file}: {} against {}", factor[0], l.factor);
            assert!(stable.iter().all(|&s| s == if l.stable { 1.0 } else { 0.0 }), "{file}");
        }
    }
    let pvd = std::fs::read_to_string(dir.join("levels.pvd")).unwrap();
    assert_eq!(pvd.matches("part=\"0\"").count(), levels.len() + 1, "{pvd}");
    assert_eq!(pvd.matches("file=\"fissures.vtp\"").count(), levels.len() + 1, "{pvd}");
    assert!(dir.join("fissures.vtp").exists());
}
