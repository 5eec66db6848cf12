//! Malformed studies exit non-zero with a message naming the key, the line and the
//! allowed range; never a panic.

use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

static CASE: AtomicUsize = AtomicUsize::new(0);

fn run_with(yaml: &str, extra: &[&str]) -> (i32, String) {
    let case = CASE.fetch_add(1, Ordering::SeqCst);
    let dir = std::env::temp_dir().join(format!("iksph-cli-{}-{case}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("study.yaml");
    std::fs::write(&path, yaml).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_iksph"))
        .arg("run")
        .arg(&path)
        .arg("--out")
        .arg(dir.join("out"))
        .arg("--quiet")
        .args(extra)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    (out.status.code().unwrap_or(-1), stderr)
}

const GOOD: &str = "name: tiny
seed: 1
scene:
  kind: column
  width: 0.4
  height: 0.4
  spacing: 0.1
material:
  model: elastic
  density: 2000.0
  youngs_modulus: 1.0e8
  poisson_ratio: 0.3
gravity: 9.81
run:
  max_steps: 20
";

#[test]
fn a_good_study_runs() {
    let (code, err) = run_with(GOOD, &[]);
    // 20 steps do not reach equilibrium: status not_converged, exit 1, but no error.
    assert_eq!(code, 1, "{err}");
}

#[test]
fn unknown_key_is_named_with_its_line() {
    let (code, err) = run_with(&GOOD.replace("  density: 2000.0", "  densty: 2000.0"), &[]);
    assert_eq!(code, 2);
    assert!(err.contains("densty") && err.contains(":10"), "{err}");
}

#[test]
fn negative_density_names_key_line_and_range() {
    let (code, err) = run_with(&GOOD.replace("density: 2000.0", "density: -5.0"), &[]);
    assert_eq!(code, 2);
    assert!(err.contains("material.density") && err.contains(":10") && err.contains("-5"), "{err}");
}

#[test]
fn poisson_ratio_of_one_half_is_refused() {
    let (code, err) = run_with(&GOOD.replace("poisson_ratio: 0.3", "poisson_ratio: 0.5"), &[]);
    assert_eq!(code, 2);
    assert!(err.contains("material.poisson_ratio") && err.contains("0.5") && err.contains(":12"), "{err}");
}

#[test]
fn spacing_larger_than_the_body_is_refused() {
    let (code, err) = run_with(&GOOD.replace("spacing: 0.1", "spacing: 0.5"), &[]);
    assert_eq!(code, 2);
    assert!(err.contains("scene.spacing") && err.contains(":7"), "{err}");
}

#[test]
fn wrong_type_is_refused() {
    let (code, err) = run_with(&GOOD.replace("density: 2000.0", "density: heavy"), &[]);
    assert_eq!(code, 2);
    assert!(err.contains("material.density") && err.contains(":10"), "{err}");
}

#[test]
fn bad_override_names_the_set_argument() {
    let (code, err) = run_with(GOOD, &["--set", "material.poisson_ratio=0.7"]);
    assert_eq!(code, 2);
    assert!(err.contains("--set") && err.contains("material.poisson_ratio"), "{err}");
}

#[test]
fn nonlocal_length_below_two_spacings_names_key_line_and_range() {
    let yaml = "name: t
seed: 1
scene: {kind: specimen, width: 0.05, height: 0.05, spacing: 0.005, strain_rate: 1.0, max_strain: 0.001}
material: {model: brittle, density: 2500, youngs_modulus: 1.0e10, poisson_ratio: 0.2, tensile_strength: 8.0e6, cohesion: 2.5e6, friction_angle: 35}
gravity: 0
fracture:
  coupling: pairwise
  nonlocal_length: 0.004
";
    let (code, err) = run_with(yaml, &[]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("fracture.nonlocal_length = 0.004 is out of range: allowed 0.01 ≤ ℓ ≤ 10000 m")
            && err.contains(":8"),
        "{err}"
    );
}

/// The joint contact's keys (physics::joint_contact) are range-checked with the key,
/// line and allowed range.
#[test]
fn joint_friction_keys_are_range_checked() {
    let fissured =
        format!("{GOOD}fissures: {{count: 1, length: 0.2, dip: 30.0, friction_angle: 95.0, cohesion: -1.0}}\n");
    let (code, err) = run_with(&fissured, &[]);
    assert_eq!(code, 2);
    assert!(err.contains("fissures.friction_angle") && err.contains("95") && err.contains("< 90"), "{err}");
    assert!(err.contains("fissures.cohesion") && err.contains("c_j ≥ 0"), "{err}");
    let band = format!(
        "{GOOD}fissures: {{count: 1, length: 0.2, dip: 30.0, friction_angle: 30, cohesion: 0, band: filled}}\n"
    );
    let (code, err) = run_with(&band, &[]);
    assert_eq!(code, 2);
    assert!(err.contains("fissures.band") && err.contains("one of: joint, void"), "{err}");
    let brittle = GOOD.replace(
        "  model: elastic\n",
        "  model: brittle\n  tensile_strength: 1.0e5\n  cohesion: 1.0e5\n  friction_angle: 30.0\n",
    );
    let (code, err) =
        run_with(&format!("{brittle}fracture: {{coupling: pairwise, residual_friction_angle: -3.0}}\n"), &[]);
    assert_eq!(code, 2);
    assert!(err.contains("fracture.residual_friction_angle") && err.contains("-3") && err.contains(":19"), "{err}");
}

#[test]
fn duplicate_key_is_named_with_its_line() {
    let (code, err) =
        run_with(&GOOD.replace("  poisson_ratio: 0.3\n", "  poisson_ratio: 0.3\n  density: 2100.0\n"), &[]);
    assert_eq!(code, 2);
    assert!(err.contains("duplicate key material.density") && err.contains(":13"), "{err}");
}

/// Output into a pipe the reader has already closed (`iksph expand … | head -0`): the
/// command ends quietly, as other command-line tools do, not with a panic about a broken
/// pipe (found by hand with `iksph status DIR | head`).
#[test]
fn closed_output_pipe_is_not_a_panic() {
    let mut child = crate::common::command(&["expand", "studies/quickstart.yaml"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "panic on a closed pipe: {stderr}");
}
