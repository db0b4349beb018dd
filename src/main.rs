//! `mcint`: the command-line face of the crate. Each subcommand parses its options, calls the
//! library and prints; the work itself lives in `mcint::*`.

mod cli;

use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    // A result printed to a closed, full or failing standard output is lost: say so on one line
    // and exit 2, as for any other error (`println!` panics on a failed write). `… | head`
    // closing the pipe early is the reader's choice, not a failure: end quietly.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .unwrap_or_default();
        if let Some(reason) = message.strip_prefix("failed printing to stdout: ") {
            if reason.contains("Broken pipe") {
                std::process::exit(0);
            }
            let _ = writeln!(
                std::io::stderr(),
                "error: cannot write the result to standard output: {reason}"
            );
            std::process::exit(2);
        }
        // Standard error itself failing (full, closed pipe): nothing can be said; exit 2.
        if message.starts_with("failed printing to stderr") {
            std::process::exit(2);
        }
        default_hook(info);
    }));
    // Interrupted: no half-written file stays behind (unnamed temporaries need nothing; named
    // ones, on file systems without them, are removed here). 128 + SIGINT, as a shell reports it.
    // A run that checkpoints stops at its next block and writes its checkpoint first (a
    // scheduler's SIGTERM at a time limit loses no finished block); a second signal, or one
    // with no checkpoint, ends the process at once.
    let _ = ctrlc::set_handler(|| {
        if mcint::work::interrupted() || !mcint::work::interrupt() {
            mcint::io::remove_partial_files();
            std::process::exit(130);
        }
    });
    let (args, invocation) = match cli::parse() {
        Ok(parsed) => parsed,
        Err(e) => return cli::report_parse_error(e),
    };
    match cli::run(args, &invocation) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // Under MPI every rank fails alike; rank 0 alone says so.
            let status = cli::exit_status(e.as_ref());
            if cli::is_root() {
                // Status 3 is a merge of a run not done yet, not an error.
                eprintln!("{}: {e}", if status == 3 { "not done" } else { "error" });
            }
            ExitCode::from(status)
        }
    }
}
