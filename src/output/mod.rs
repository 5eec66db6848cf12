//! Output files: a column table type, Parquet reading and writing with
//! provenance metadata, atomic writes, and the merge of per-run parts.
//!
//! Depends only on external crates (arrow, parquet, tempfile, serde_json).

pub mod atomic;
pub mod merge;
pub mod parquet_io;
pub mod provenance;
pub mod table;
pub mod vtk;

pub use atomic::{write_atomic, write_json_atomic};
pub use merge::{
    DoneRun, HISTORIES_DIR, HISTORIES_FILE, MergeReport, RUNS_DIR, RUNS_FILE, ScanReport, SkippedPart,
    history_part_path, merge_dir, run_part_path, scan_done_runs,
};
pub use parquet_io::{read_parquet, read_parquet_metadata, write_parquet};
pub use provenance::{SCHEMA_VERSION, provenance};
pub use table::{Column, ColumnData, Table};
