//! Wing cracks from a single inclined flaw under uniaxial compression (issue 12 §5,
//! the paper's Fig. 13), `studies/paper/inclined_flaw.yaml` at half size (25 × 50 mm,
//! flaw 8 mm at 45°, dx = 1 mm): what the paper trusts its slope cracks for. Under
//! compression a closed frictional flaw slides, its tips concentrate tension, and the
//! cracks that grow from them (wings) turn to the direction of the largest compression
//! (here vertical) and run towards the platens.

use crate::common::{figure, run_study};
use iksph::sph::particles::State;

const STUDY: &str = "studies/paper/inclined_flaw.yaml";
const HALF_SIZE: [&str; 4] = [
    "scene.width=0.025",
    "scene.height=0.05",
    "fissures.length=0.008",
    "fissures.region=[[0.01249, 0.02499], [0.01251, 0.02501]]",
];
const DX: f64 = 0.001;

/// A wing's path: per lattice row (distance beyond its tip, in the wing's direction),
/// the x of the row's first tensile crack (the wing's front passes first; branches
/// and platen cracks come later), for rows `from`..`to` beyond the tip.
fn wing_path(cracks: &[(f64, f64, f64)], tip: (f64, f64), upward: bool, from: f64, to: f64) -> Vec<(f64, f64)> {
    let mut rows: std::collections::BTreeMap<i64, (f64, f64)> = Default::default();
    for &(x, y, t) in cracks {
        let beyond = if upward { y - tip.1 } else { tip.1 - y };
        if beyond < from || beyond > to {
            continue;
        }
        let row = (beyond / DX).round() as i64;
        let e = rows.entry(row).or_insert((t, x));
        if t < e.0 {
            *e = (t, x);
        }
    }
    rows.into_iter().map(|(row, (_, x))| (row as f64 * DX, x)).collect()
}

/// The angle (degrees) between the least-squares line x(d) through the path and the
/// vertical.
fn angle_to_vertical(path: &[(f64, f64)]) -> f64 {
    let n = path.len() as f64;
    let (md, mx) = (path.iter().map(|p| p.0).sum::<f64>() / n, path.iter().map(|p| p.1).sum::<f64>() / n);
    let sdd: f64 = path.iter().map(|p| (p.0 - md).powi(2)).sum();
    let sdx: f64 = path.iter().map(|p| (p.0 - md) * (p.1 - mx)).sum();
    (sdx / sdd).atan().to_degrees().abs()
}

/// The flawed specimen cracks in tension only, first next to the flaw's tips; from each tip
/// a wing grows away from the flaw (up from the upper tip, down from the lower) over
/// at least one and a half flaw lengths, its direction within 15° of the vertical
/// compression. The intact specimen carries 1.5 times the flawed peak without a crack.
/// (The particle lattice is aligned with the load, so this does not tell a lattice
/// preference from the physics; the wing is vertical from its first particle, where
/// a line crack's first kink would be about 25° off vertical: see the README.)
#[test]
fn wing_cracks_start_at_the_flaw_tips_and_turn_to_the_compression() {
    let mut flawed: Vec<&str> = HALF_SIZE.to_vec();
    flawed.push("scene.max_strain=0.0036");
    let r = run_study(STUDY, &flawed);
    assert_eq!(r.status(), "ok", "{}", r.outcome.message());
    let p = &r.solver.model.particles;
    let f = r.solver.model.fissures[0];
    let (lower, upper) = ((f.x0, f.y0), (f.x1, f.y1));
    assert!(upper.1 > lower.1 && (f.dip - 45.0).abs() < 1e-9);
    let (tensile, shear, _) = iksph::run::crack_counts(p);
    assert!(tensile >= 40 && shear == 0, "{tensile} tensile, {shear} shear cracks");
    let mut cracks: Vec<(f64, f64, f64)> =
        (0..p.len()).filter(|&i| p.state[i] == State::Tensile).map(|i| (p.x[i], p.y[i], p.failed_at[i])).collect();
    cracks.sort_by(|a, b| a.2.total_cmp(&b.2));
    let to_tip = |c: &(f64, f64, f64)| (c.0 - lower.0).hypot(c.1 - lower.1).min((c.0 - upper.0).hypot(c.1 - upper.1));
    // The fissure band ends 1.1 dx beyond each tip; its first neighbours lie within
    // about 3 dx of the tip.
    for c in &cracks[..4] {
        assert!(
            to_tip(c) < 3.0 * DX,
            "an early crack at ({:.4}, {:.4}) is {:.2} mm from both tips",
            c.0,
            c.1,
            1e3 * to_tip(c)
        );
    }
    let first_stress = figure(&r, "stress_at_first_crack");
    for (tip, upward) in [(upper, true), (lower, false)] {
        let path = wing_path(&cracks, tip, upward, 2.0 * DX, 2.0 * f.length);
        let reach = path.last().map_or(0.0, |p| p.0);
        assert!(reach >= 1.5 * f.length, "the wing from {tip:?} reaches {:.1} mm beyond it", 1e3 * reach);
        let far: Vec<(f64, f64)> = path.iter().copied().filter(|p| p.0 >= 0.5 * f.length).collect();
        let angle = angle_to_vertical(&far);
        assert!(angle < 15.0, "the wing from {tip:?} runs {angle:.1}° off the compression: {far:?}");
        eprintln!(
            "wing from {tip:?}: {:.1}° off vertical over {} rows; first crack at {first_stress:.3e} Pa",
            angle,
            far.len()
        );
    }
    let peak = figure(&r, "peak_stress");
    let mut intact: Vec<&str> = HALF_SIZE.to_vec();
    intact.extend(["fissures=null", "scene.max_strain=0.0055"]);
    let r = run_study(STUDY, &intact);
    let (tensile, shear, _) = iksph::run::crack_counts(&r.solver.model.particles);
    let carried = figure(&r, "peak_stress");
    assert!(
        carried > 1.5 * peak && tensile + shear == 0,
        "intact specimen: {carried:.3e} Pa with {tensile} + {shear} cracks, against the flawed peak {peak:.3e} Pa"
    );
}
