//! Analysis of a sweep's results: per-case summaries of `runs.parquet` (polars), and
//! the text, CSV and JSON forms that `expand` and `summarize` print.

pub mod accuracy;
pub mod charts;
pub mod crack_history;
pub mod export;
pub mod fissure_traces;
pub mod paired;
pub mod plots;
pub mod run_pictures;
pub mod stats;
pub mod summary;
pub mod sweep_convergence;
pub mod sweep_data;
pub mod sweep_pictures;

pub use export::Format;
pub use summary::{Z95, read_runs, summarize, wilson};
