//! IKSPH fracture on the compression specimen (validation-references.md, "Strength").

use crate::common::{figure, run_study};

const UCS: &str = "studies/validation/ucs_homogeneous.yaml";

/// Elastic–perfectly plastic Mohr–Coulomb (Drucker–Prager matched in plane strain,
/// associated flow) in uniaxial compression: the plateau is the UCS
/// 2c·cos φ/(1 − sin φ) = 9.61 MPa within 3%.
#[test]
fn mohr_coulomb_specimen_peaks_at_the_ucs() {
    let r = run_study(
        UCS,
        &[
            "material.model=mohr_coulomb",
            "material.tensile_strength=null",
            "material.dilation_angle=35",
            "fracture=null",
            "scene.max_strain=0.002",
        ],
    );
    assert_eq!(r.status(), "ok", "{}", r.outcome.message());
    let peak = figure(&r, "peak_stress");
    let ucs = figure(&r, "ucs_mohr_coulomb");
    assert!((peak - ucs).abs() / ucs < 0.03, "peak {peak:.4e} vs UCS {ucs:.4e}");
}

/// The homogeneous brittle specimen (tensile strength high, so shear governs) peaks at
/// the Mohr–Coulomb UCS within 5%, fails in shear, and its curve drops after the peak.
/// (With the consistent kernel correction of the shipped study; without it the peak is
/// 8% low, see the study file.)
#[test]
fn brittle_specimen_fails_in_shear_at_the_ucs_and_drops() {
    let r = run_study(UCS, &[]);
    assert_eq!(r.status(), "ok", "{}", r.outcome.message());
    let (peak, ucs, last) = (figure(&r, "peak_stress"), figure(&r, "ucs_mohr_coulomb"), figure(&r, "final_stress"));
    assert!((peak - ucs).abs() / ucs < 0.05, "peak {peak:.4e} vs UCS {ucs:.4e}");
    assert!(last < 0.2 * peak, "no drop after the peak: {last:.3e} of {peak:.3e}");
    let (t, s, _) = iksph::run::crack_counts(&r.solver.model.particles);
    assert!(s > 10 * t.max(1), "expected shear failure, got {t} tensile and {s} shear");
}

/// Quasi-static loading: halving the strain rate moves the brittle peak by less than 2%.
#[test]
fn brittle_peak_does_not_depend_on_the_strain_rate() {
    let fast = run_study(UCS, &[]);
    let slow = run_study(UCS, &["scene.strain_rate=0.2"]);
    let (a, b) = (figure(&fast, "peak_stress"), figure(&slow, "peak_stress"));
    assert!((a - b).abs() / a < 0.02, "peak {a:.4e} at 0.4/s, {b:.4e} at 0.2/s");
}
