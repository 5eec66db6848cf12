//! Why a slope failed at the starting factor: which fissure a block slid on (issue 11
//! §4: `unstable_at_start` only where a block really slides, and the message says which
//! fissure and why).

use crate::physics::joint_contact::NO_FISSURE;
use crate::solver::Solver;

/// Slip along a fissure below this many spacings is not named (elastic shear of the
/// joint, or a few particles settling)...
pub const NAMED_SLIP: f64 = 0.5;
/// ...nor below this fraction of the collapse threshold (the level stops once the crest
/// has moved that far, so a block's slip by then is about the threshold).
pub const NAMED_SLIP_OF_COLLAPSE: f64 = 0.5;

/// The fissure with the largest slip between the particles of the pairs it cuts, when
/// that slip exceeds the smaller of `NAMED_SLIP`·dx and `NAMED_SLIP_OF_COLLAPSE`·`collapse`
/// (the collapse threshold, m): its number (in generation order), geometry, slip, and
/// whether its dip alone explains the slide (steeper than φ_j with no cohesion).
pub fn sliding_fissure(solver: &Solver, collapse: f64) -> Option<String> {
    let m = &solver.model;
    let jc = m.joints.as_ref()?;
    let p = &m.particles;
    let mut slip = vec![0.0f64; m.fissures.len()];
    for i in 0..p.len() {
        for k in solver.nl.offsets[i]..solver.nl.offsets[i + 1] {
            let Some(&f) = jc.state.fissure.get(k) else { continue };
            if f == NO_FISSURE {
                continue;
            }
            let j = solver.nl.indices[k] as usize;
            let fis = &m.fissures[f as usize];
            let (tx, ty) = ((fis.x1 - fis.x0) / fis.length, (fis.y1 - fis.y0) / fis.length);
            let du = [(p.x[i] - p.x_ref[i]) - (p.x[j] - p.x_ref[j]), (p.y[i] - p.y_ref[i]) - (p.y[j] - p.y_ref[j])];
            let s = (du[0] * tx + du[1] * ty).abs();
            slip[f as usize] = slip[f as usize].max(s);
        }
    }
    let (k, &most) = slip.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1))?;
    if most < (NAMED_SLIP * m.dx).min(NAMED_SLIP_OF_COLLAPSE * collapse) {
        return None;
    }
    let f = &m.fissures[k];
    let dip = f.dip.rem_euclid(180.0);
    let inclination = dip.min(180.0 - dip);
    let phi = jc.joint.tan_phi.atan().to_degrees();
    let why = if inclination > phi && jc.joint.cohesion == 0.0 {
        format!(
            "it dips {inclination:.0}°, steeper than its friction angle {phi:.0}°, with no cohesion: a block it cuts out slides under its own weight"
        )
    } else {
        format!(
            "it dips {inclination:.0}° against its friction angle {phi:.0}° and cohesion {:.0} Pa: the rock around it gave way",
            jc.joint.cohesion
        )
    };
    Some(format!(
        "fissure {k} ({:.1} m long, centre ({:.1}, {:.1}) m) slipped {most:.2} m: {why}",
        f.length,
        0.5 * (f.x0 + f.x1),
        0.5 * (f.y0 + f.y1)
    ))
}
