//! The shipped quickstart's first run answers (regression: after the level-start and
//! joint-contact changes met, the joint history missed the Verlet rebuild of a scaled
//! level start and the run panicked with an index out of bounds; then an opening joint
//! pair's negative Coulomb cap panicked in `clamp`).

use std::process::Command;

#[test]
fn quickstart_first_run_ends_with_an_answer() {
    let dir = tempfile::tempdir().unwrap();
    let study = concat!(env!("CARGO_MANIFEST_DIR"), "/studies/quickstart.yaml");
    let out = Command::new(env!("CARGO_BIN_EXE_iksph"))
        .args(["run", study, "--quiet", "--threads", "1", "--out"])
        .arg(dir.path())
        .args(["--set", "design.replicates=1", "--set", "design.grid={fissures.length.normal.mean: [4.0]}"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let status = Command::new(env!("CARGO_BIN_EXE_iksph")).arg("status").arg(dir.path()).output().unwrap();
    let text = String::from_utf8_lossy(&status.stdout).to_string() + &String::from_utf8_lossy(&status.stderr);
    let failed = text.lines().find(|l| l.starts_with("failed")).and_then(|l| l.split_whitespace().nth(1));
    assert!(text.contains("ok 1") && failed == Some("0"), "{text}");
}
