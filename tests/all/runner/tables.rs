//! The tables: reproduce, polars reading them back, summarize.

use super::*;

#[test]
fn reproduce_reports_bit_equality_and_differences() {
    let out = reference();
    let o = ok(&["reproduce", s(out), "3", "--threads", "2"]);
    let st = String::from_utf8_lossy(&o.stdout);
    assert!(st.contains("identical"), "{st}");
    for f in ["run.parquet", "history.parquet", "particles.parquet", "summary.json"] {
        assert!(out.join("reproduce/3").join(f).exists(), "{f}");
    }
    // A folder whose stored row was tampered with: reported, exit code 1.
    let dir = scratch("runner/tampered");
    std::fs::create_dir_all(dir.join("runs")).unwrap();
    let (mut row, meta) = read_parquet(&out.join("runs/3.parquet")).unwrap();
    for c in &mut row.columns {
        if c.name == "sf" {
            c.data = ColumnData::OptF64(vec![Some(1.5)]);
        }
    }
    write_parquet(&dir.join("runs/3.parquet"), &row, &meta).unwrap();
    let o = iksph(&["reproduce", s(&dir), "3"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let st = String::from_utf8_lossy(&o.stdout);
    assert!(st.contains("DIFFERENT") && st.contains("sf: stored"), "{st}");
}

#[test]
fn polars_reads_runs_parquet_with_its_schema_and_metadata() {
    use polars::prelude::*;
    let path = reference().join("runs.parquet");
    let mut reader = ParquetReader::new(std::fs::File::open(&path).unwrap());
    let meta = reader.get_metadata().unwrap().clone();
    let df = reader.finish().unwrap();
    assert_eq!(df.height(), N_RUNS);
    let want = [
        ("run_index", DataType::UInt64),
        ("case_id", DataType::UInt64),
        ("replicate", DataType::UInt64),
        ("sample", DataType::Int64),
        ("seed", DataType::String),
        ("seed_u64", DataType::UInt64),
        ("status", DataType::String),
        ("error", DataType::String),
        ("sf", DataType::Float64),
        ("sf_low", DataType::Float64),
        ("sf_high", DataType::Float64),
        ("cracks_tensile", DataType::Int64),
        ("cracks_shear", DataType::Int64),
        ("cracks_total", DataType::Int64),
        ("fissure_particles", DataType::Int64),
        ("n_particles", DataType::Int64),
        ("steps", DataType::Int64),
        ("steps_run", DataType::Int64),
        ("period", DataType::Float64),
        ("peak_stress", DataType::Float64),
        ("crack_depth_median", DataType::Float64),
        ("crack_depth_p90", DataType::Float64),
        ("fissure_count", DataType::Int64),
        ("fissure_length_mean", DataType::Float64),
        ("fissure_dip_mean", DataType::Float64),
        ("wall_seconds", DataType::Float64),
        ("material.density", DataType::Float64),
        ("material.youngs_modulus", DataType::Float64),
    ];
    let got: Vec<(String, DataType)> = df.columns().iter().map(|c| (c.name().to_string(), c.dtype().clone())).collect();
    let want: Vec<(String, DataType)> = want.iter().map(|(n, t)| (n.to_string(), t.clone())).collect();
    assert_eq!(got, want);
    let sf: Vec<Option<f64>> = df.column("sf").unwrap().f64().unwrap().iter().collect();
    assert!(sf.iter().all(|&x| x == Some(2.0)), "{sf:?}");
    let seed = df.column("seed").unwrap().str().unwrap().get(0).unwrap().to_string();
    let seed_u64 = df.column("seed_u64").unwrap().u64().unwrap().get(0).unwrap();
    assert_eq!(u64::from_str_radix(&seed, 16).unwrap(), seed_u64);

    let kv: std::collections::BTreeMap<String, String> = meta
        .key_value_metadata()
        .clone()
        .unwrap()
        .into_iter()
        .map(|kv| (kv.key, kv.value.unwrap_or_default()))
        .collect();
    assert_eq!(kv["iksph.study_yaml"], STUDY);
    assert_eq!(kv["iksph.overrides"], "[]");
    assert_eq!(kv["iksph.schema_version"], iksph::output::SCHEMA_VERSION);
    let loaded = iksph::study::load_study_str(STUDY, "x", &[]).unwrap();
    assert_eq!(kv["iksph.design_hash"], iksph::study::design_hash(&loaded));
}

/// Case 0: four ok runs (sf 1.2, 0.8, 1.5, 0.9), one no_failure (sf 10), one
/// unstable at start 1.0, one diverged, one error. Case 1: a single ok run, sf 2.
fn synthetic_runs(path: &Path) {
    use ColumnData::*;
    let status = ["ok", "ok", "ok", "ok", "no_failure", "unstable_at_start", "diverged", "error", "ok"];
    let sf = [Some(1.2), Some(0.8), Some(1.5), Some(0.9), Some(10.0), None, Some(1.0), None, Some(2.0)];
    let sf_high = [Some(1.3), Some(0.9), Some(1.6), Some(1.0), None, Some(1.0), None, None, Some(2.1)];
    let cracks = |k: i64| OptI64((0..9).map(|i| (i != 7).then_some(k * (i + 1))).collect());
    let t = Table::from_columns([
        ("run_index", U64((0..9).collect())),
        ("case_id", U64(vec![0, 0, 0, 0, 0, 0, 0, 0, 1])),
        ("status", Str(status.iter().map(|s| s.to_string()).collect())),
        ("sf", OptF64(sf.to_vec())),
        ("sf_high", OptF64(sf_high.to_vec())),
        ("cracks_tensile", cracks(10)),
        ("cracks_shear", cracks(1)),
        ("cracks_total", cracks(11)),
        ("fissure_particles", cracks(0)),
    ])
    .unwrap();
    write_parquet(path, &t, &[]).unwrap();
}

#[test]
fn summarize_matches_a_hand_computation() {
    use iksph::analysis::{Z95, wilson};
    let dir = scratch("runner/summarize");
    let path = dir.join("runs.parquet");
    synthetic_runs(&path);
    let o = ok(&["summarize", s(&path), "--format", "json", "--threshold", "1.0"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let f = |row: usize, k: &str| v[row][k].as_f64().unwrap_or_else(|| panic!("{k}: {}", v[row]));
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
    // Case 0, by hand. SF over the ok runs: sorted 0.8, 0.9, 1.2, 1.5.
    assert_eq!((f(0, "n"), f(0, "n_sf")), (8.0, 4.0));
    assert!(close(f(0, "sf_mean"), 1.1));
    assert!(close(f(0, "sf_sd"), (0.30f64 / 3.0).sqrt())); // Σ(x − 1.1)² = 0.30
    assert_eq!((f(0, "sf_min"), f(0, "sf_max")), (0.8, 1.5));
    assert!(close(f(0, "sf_median"), 1.05));
    assert!(close(f(0, "sf_q05"), 0.8 + 0.15 * 0.1)); // h = 0.05·3 = 0.15
    assert!(close(f(0, "sf_q95"), 1.2 + 0.85 * 0.3)); // h = 2.85
    // Answered: 4 ok + no_failure + unstable_at_start; below 1.0: 0.8, 0.9, unstable.
    assert_eq!((f(0, "n_answered"), f(0, "n_below")), (6.0, 3.0));
    assert!(close(f(0, "pf"), 0.5));
    // Wilson, written out: (p + z²/2n ± z√(p(1−p)/n + z²/4n²)) / (1 + z²/n).
    let (z, n, p) = (1.959963984540054f64, 6.0, 0.5);
    let c = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let h = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    assert!(close(f(0, "pf_low"), c - h) && close(f(0, "pf_high"), c + h));
    assert!((c - h - 0.1876).abs() < 1e-4 && (c + h - 0.8124).abs() < 1e-4, "published table");
    assert!(close(f(0, "beta"), 0.1 / (0.30f64 / 3.0).sqrt()));
    assert!(close(f(0, "cracks_tensile_mean"), 25.0)); // ok runs 1–4: 10, 20, 30, 40
    assert!(close(f(0, "cracks_total_mean"), 27.5));
    let counts = ["no_failure", "unstable_at_start", "failed", "diverged"].map(|k| f(0, k));
    assert_eq!(counts, [1.0, 1.0, 2.0, 1.0]);
    // Case 1: one run; no sd, so no β; Wilson for 0 of 1 is [0, z²/(1 + z²)].
    assert_eq!((f(1, "n"), f(1, "sf_mean"), f(1, "pf")), (1.0, 2.0, 0.0));
    assert!(v[1]["sf_sd"].is_null() && v[1]["beta"].is_null());
    assert!(close(f(1, "pf_high"), z * z / (1.0 + z * z)) && f(1, "pf_low") == 0.0);
    assert_eq!(wilson(0, 0, Z95), None);

    // Grouping by another column, a threshold, and the other formats.
    let o = ok(&["summarize", s(&path), "--by", "status", "--threshold", "1.25", "--format", "csv"]);
    let csv = String::from_utf8(o.stdout).unwrap();
    assert!(csv.starts_with("status,n,n_sf,sf_mean"), "{csv}");
    let ok_row = csv.lines().find(|l| l.starts_with("ok,")).unwrap();
    assert!(ok_row.starts_with("ok,5,5,1.28,"), "{ok_row}");
    let out = dir.join("summary.parquet");
    ok(&["summarize", s(&path), "--format", "parquet", "--output", s(&out)]);
    let (t, meta) = read_parquet(&out).unwrap();
    assert_eq!(t.n_rows(), 2);
    assert!(meta.iter().any(|(k, v)| k == "iksph.summary.threshold" && v == "1"));
    let o = iksph(&["summarize", s(&path), "--by", "nope"]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("no column `nope`"));
}

/// `summarize --accuracy` on a first-order answer A(h) = 2 + 0.4 h: the errors against
/// the exact 2 halve with h (order 1), the table says so, and accuracy.png is drawn.
/// On the reference sweep (every run `no_failure`, no `ok` answer) it refuses, naming
/// why, with the design's grid key as the setting.
#[test]
fn summarize_accuracy_gives_errors_orders_and_a_picture() {
    use ColumnData::*;
    let dir = scratch("runner/accuracy");
    let path = dir.join("runs.parquet");
    let h = [1.0, 0.5, 0.25, 0.125];
    let t = Table::from_columns([
        ("run_index", U64((0..4).collect())),
        ("case_id", U64((0..4).collect())),
        ("status", Str(vec!["ok".to_string(); 4])),
        ("sf", OptF64(h.iter().map(|h| Some(2.0 + 0.4 * h)).collect())),
        ("wall_seconds", OptF64(vec![Some(1.0), Some(4.0), Some(16.0), Some(64.0)])),
        ("scene.spacing", F64(h.to_vec())),
    ])
    .unwrap();
    write_parquet(&path, &t, &[]).unwrap();
    let args = ["summarize", s(&path), "--accuracy", "--by", "scene.spacing", "--reference", "2.0"];
    let o = ok(&[&args[..], &["--format", "json"]].concat());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for (k, h) in h.iter().enumerate() {
        let err = v[k]["error_pct"].as_f64().unwrap();
        assert!((err - 100.0 * 0.4 * h / 2.0).abs() < 1e-9, "{}", v[k]);
        if k > 0 {
            assert!((v[k]["order"].as_f64().unwrap() - 1.0).abs() < 1e-9, "{}", v[k]);
        }
    }
    assert!(dir.join("pictures/accuracy.png").metadata().unwrap().len() > 1000);
    let o = iksph(&["summarize", s(reference()), "--accuracy"]);
    assert!(!o.status.success());
    assert!(text(&o).contains("the finest level has no `ok` run"), "{}", text(&o));
    let o = iksph(&["summarize", s(&path), "--accuracy"]);
    assert!(text(&o).contains("name the setting with --by COLUMN"), "{}", text(&o));
}

/// `summarize --paired` through the CLI: case 1's SF is case 0's minus 0.1, 0.2, 0.3
/// in replicates 0–2 (replicate order shuffled in the table), so the paired mean is
/// −0.2 with the interval ±t(0.975, 2)·0.1/√3 = ±0.2484, although the replicates span
/// 0.5–3.5; against case 1 the sign turns; a baseline that is not a case is refused.
#[test]
fn summarize_paired_compares_cases_replicate_by_replicate() {
    use ColumnData::*;
    let dir = scratch("runner/paired");
    let path = dir.join("runs.parquet");
    let t = Table::from_columns([
        ("run_index", U64(vec![0, 1, 2, 3, 4, 5])),
        ("case_id", U64(vec![0, 0, 0, 1, 1, 1])),
        ("replicate", U64(vec![0, 1, 2, 2, 0, 1])),
        ("status", Str(vec!["ok".to_string(); 6])),
        ("sf", OptF64([0.5, 2.0, 3.5, 3.2, 0.4, 1.8].map(Some).to_vec())),
    ])
    .unwrap();
    write_parquet(&path, &t, &[]).unwrap();
    let o = ok(&["summarize", s(&path), "--paired", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 1, "{v}");
    let f = |k: &str| v[0][k].as_f64().unwrap_or_else(|| panic!("{k}: {}", v[0]));
    assert_eq!((f("case_id"), f("pairs"), f("lower"), f("unpaired")), (1.0, 3.0, 3.0, 0.0));
    assert!((f("difference") + 0.2).abs() < 1e-12);
    assert!((f("ci_high") + 0.2 - 0.2484).abs() < 1e-4 && (-0.2 - f("ci_low") - 0.2484).abs() < 1e-4);
    let o = ok(&["summarize", s(&path), "--paired", "--baseline", "1", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v[0]["difference"].as_f64().unwrap() - 0.2).abs() < 1e-12, "{v}");
    let o = iksph(&["summarize", s(&path), "--paired", "--baseline", "5"]);
    assert!(!o.status.success());
    assert!(text(&o).contains("--baseline 5 is not a case of this sweep (cases: 0, 1)"), "{}", text(&o));
}
