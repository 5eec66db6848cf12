//! Two flaws joining under uniaxial compression (issue 12 §5, the paper's Fig. 14),
//! `studies/paper/double_flaw.yaml`: two parallel 12 mm flaws at 45°, 8 mm apart
//! across their planes and overlapping over 8 mm of their length. Their tips' wings
//! grow along the compression past the other flaw and link the two before the peak;
//! the same flaws 25 mm apart side by side grow wings that never meet.

use crate::common::{figure, run_study};
use iksph::random::fissures::Fissure;
use iksph::sph::particles::{Particles, State};

const STUDY: &str = "studies/paper/double_flaw.yaml";
const DX: f64 = 0.001;

/// Whether cracks that formed by time `by` (with the flaws' own band particles) link
/// flaw `a` to flaw `b`: a chain of such particles, each within 1.5 dx of the next in
/// the reference configuration, away from the platens (where wings that reach them
/// would meet through the platen's own cracks).
fn linked(p: &Particles, a: &Fissure, b: &Fissure, by: f64, height: f64) -> bool {
    let near = |f: &Fissure, i: usize| f.distance_to(p.x_ref[i], p.y_ref[i]) <= 1.1 * DX;
    let cracked: Vec<usize> = (0..p.len())
        .filter(|&i| p.is_solid(i) && p.y_ref[i] > 0.1 * height && p.y_ref[i] < 0.9 * height)
        .filter(|&i| {
            p.state[i] == State::Fissure
                || (matches!(p.state[i], State::Tensile | State::Shear)
                    && (p.failed_at[i] <= by || near(a, i) || near(b, i)))
        })
        .collect();
    let mut seen: Vec<bool> = cracked.iter().map(|&i| near(a, i)).collect();
    let mut front: Vec<usize> = (0..cracked.len()).filter(|&k| seen[k]).collect();
    while let Some(k) = front.pop() {
        let i = cracked[k];
        if near(b, i) {
            return true;
        }
        for (m, &j) in cracked.iter().enumerate() {
            if !seen[m] && (p.x_ref[i] - p.x_ref[j]).hypot(p.y_ref[i] - p.y_ref[j]) <= 1.5 * DX {
                seen[m] = true;
                front.push(m);
            }
        }
    }
    false
}

/// Large overlap (the shipped study): the flaws are linked by the peak, by tensile
/// cracks; the negative control (the same flaws side by side, 25 mm apart) grows as
/// many cracks but stays unlinked at its own peak, so the check is not met by cracks
/// alone.
#[test]
fn overlapping_flaws_link_before_the_peak_and_distant_ones_do_not() {
    for (traces, should_link) in [
        (None, true),
        (
            Some(
                "fissures.traces=[{centre: [0.0125, 0.05], length: 0.012, dip: 45}, \
                 {centre: [0.0375, 0.05], length: 0.012, dip: 45}]",
            ),
            false,
        ),
    ] {
        let mut sets = vec!["scene.max_strain=0.0042"];
        sets.extend(traces);
        let r = run_study(STUDY, &sets);
        assert_eq!(r.status(), "ok", "{}", r.outcome.message());
        let p = &r.solver.model.particles;
        let f = &r.solver.model.fissures;
        assert_eq!(f.len(), 2);
        let (tensile, shear, _) = iksph::run::crack_counts(p);
        let t_peak = figure(&r, "strain_at_peak") / 2.0; // the study's strain rate is 2/s
        let at_peak = linked(p, &f[0], &f[1], t_peak, 0.1);
        eprintln!(
            "traces {traces:?}: {tensile} tensile, {shear} shear cracks, peak {:.3e} Pa at t = {t_peak:.3e} s, \
             linked by the peak: {at_peak}",
            figure(&r, "peak_stress")
        );
        assert!(tensile >= 60 && tensile > 10 * shear, "{tensile} tensile, {shear} shear cracks");
        assert_eq!(at_peak, should_link, "linked by the peak: {at_peak}, expected {should_link}");
    }
}
