//! Analysis of a sweep's results: per-case summaries of `runs.parquet` (polars), and
//! the text, CSV and JSON forms that `expand` and `summarize` print.

pub mod export;
pub mod plots;
pub mod run_pictures;
pub mod summary;
pub mod sweep_pictures;

pub use export::Format;
pub use summary::{Z95, read_runs, summarize, wilson};
