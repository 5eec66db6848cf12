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
fissures: {count: 3, length: 0.2, dip: {uniform: {min: 0.0, max: 90.0}}, friction_angle: 30, cohesion: 0}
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
fissures: {count: 1, length: 1.0, dip: 30.0, friction_angle: 30, cohesion: 0}
analysis: {method: gravity_increase, start: 1.0, step: 0.5, tolerance: 0.25, max_factor: 4.0}
numerics: {artificial_stress: 0.0, damping: adaptive, equilibrium_tolerance: 1.0e-3}
run: {max_steps: 4000}
"#;
    let loaded = load_study_str(study, "series.yaml", &[]).unwrap_or_else(|e| panic!("{e}"));
    let spec = &expand(&loaded).unwrap()[0];
    let dir = scratch("vtk-series");
    let series = iksph::run::vtk::Series::new(&dir);
    let observe = |s: &Solver, l: &iksph::stability::Level| series.level(s, l);
    let observers = iksph::run::Observers { level: Some(&observe), row: None };
    let r = iksph::run::execute_observed(&spec.study, spec.seed, &|_| {}, observers).unwrap();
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

/// A dynamic run with a ParaView series every N steps: a file at step 0 and at every
/// history row N or more steps after the last one written, plus the final state; each
/// file holds the particles as they were at its step (its `time` column is that step's
/// simulated time, increasing), steps.pvd lists them on the simulated time with the
/// fissures as a second part, and the run itself is the one without the series.
#[test]
fn a_dynamic_run_writes_its_state_every_n_steps() {
    let loaded =
        load_study_str(STUDY, "vtk.yaml", &["run.output_every=10".into(), "run.until={end_time: 0.01}".into()])
            .unwrap_or_else(|e| panic!("{e}"));
    let spec = &expand(&loaded).unwrap()[0];
    let dir = scratch("vtk-steps");
    let series = iksph::run::vtk::Series::every(&dir, 25);
    let level = |s: &Solver, l: &iksph::stability::Level| series.level(s, l);
    let row = |s: &Solver| series.row(s);
    let observers = iksph::run::Observers { level: Some(&level), row: Some(&row) };
    let r = iksph::run::execute_observed(&spec.study, spec.seed, &|_| {}, observers).unwrap();
    let plain = iksph::run::execute(&spec.study, spec.seed).unwrap();
    assert_eq!(r.solver.model.particles.x, plain.solver.model.particles.x);
    let last = r.solver.step;
    assert!(last > 60, "{last} steps: too few to test the interval");
    let files = series.finish(&r.solver).unwrap();
    // Rows every 10 steps, a state every 25 or more: steps 0, 30, 60, ... and the last.
    let mut expected: Vec<u64> = (0..).map(|k| 30 * k).take_while(|&s| s <= last).collect();
    if *expected.last().unwrap() != last {
        expected.push(last);
    }
    let names: Vec<String> = expected.iter().map(|s| format!("steps/step_{s}.vtp")).collect();
    assert_eq!(files[..files.len() - 1], names[..], "{files:?}");
    assert_eq!(files.last().map(String::as_str), Some("steps.pvd"));
    let mut previous = -1.0;
    for file in &names {
        let t = array(&piece(&dir.join(file)), "time");
        assert!(t.iter().all(|&x| x == t[0]) && t[0] > previous, "{file}: time {} after {previous}", t[0]);
        previous = t[0];
    }
    assert_eq!(previous, r.solver.time, "the last file is the final state");
    let xyz = piece(&dir.join(names.last().unwrap())).points.cast_into::<f64>().unwrap();
    let x: Vec<f64> = xyz.chunks(3).map(|c| c[0]).collect();
    assert_eq!(x, r.solver.model.particles.x);
    let first = piece(&dir.join(&names[0])).points.cast_into::<f64>().unwrap();
    assert_ne!(first, xyz, "the states differ: the body moved under gravity");
    let pvd = std::fs::read_to_string(dir.join("steps.pvd")).unwrap();
    assert_eq!(pvd.matches("part=\"0\"").count(), names.len(), "{pvd}");
    assert_eq!(pvd.matches("file=\"fissures.vtp\"").count(), names.len(), "{pvd}");
    assert!(pvd.contains(&format!("timestep=\"{}\"", r.solver.time)), "{pvd}");
}
