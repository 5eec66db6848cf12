//! The `iksph` command line: a thin front end over the library.

use clap::Parser;
use iksph::cli::{self, Cli};
use std::process::ExitCode;

fn main() -> ExitCode {
    restore_default_sigpipe();
    let cli = Cli::parse();
    match cli::dispatch(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

/// Output piped into a reader that stops early (`iksph status DIR | head`): end quietly,
/// as other command-line tools do, instead of panicking in `println!` (Rust ignores
/// SIGPIPE by default, so every write would fail with "Broken pipe").
fn restore_default_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first thing in main, before any thread exists; SIG_DFL is a valid
    // disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
