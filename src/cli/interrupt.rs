//! Ctrl-C: the first SIGINT raises the flag that every thread doing a command's work
//! watches ([`stickslip::cancel`]), so the run unwinds at its next checkpoint; the command
//! then ends with exit 130. Files are written only after the work, atomically, so an
//! interrupted run has written nothing and leaves no temporary file. A second SIGINT ends
//! the program at once.

use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::atomic::Ordering;
use std::sync::{Arc, OnceLock};

use stickslip::cancel::{self, CancelFlag, Cancelled};

use super::{EXIT_INTERRUPTED, Failure};

/// The flag SIGINT raises.
fn flag() -> &'static CancelFlag {
    static FLAG: OnceLock<CancelFlag> = OnceLock::new();
    FLAG.get_or_init(|| Arc::new(Default::default()))
}

/// Whether SIGINT has come.
fn raised() -> bool {
    flag().load(Ordering::Relaxed)
}

/// Makes the current thread's checkpoints watch the SIGINT flag (for a worker pool's
/// `start_handler`).
pub fn watch() {
    cancel::watch(Some(flag().clone()));
}

/// Handles SIGINT: the first raises the flag, a second ends the program at once. A handler
/// that cannot be set (one already is) leaves Ctrl-C's default, which ends the program.
pub fn install() {
    let _ = ctrlc::set_handler(|| {
        if flag().swap(true, Ordering::Relaxed) {
            eprintln!("stickslip: interrupted twice; stopped at once");
            std::process::exit(i32::from(EXIT_INTERRUPTED));
        }
    });
}

/// Runs a command, watching the SIGINT flag; a run it cancelled ends with exit 130 and says
/// what was written (nothing, unless the interrupt came after the work).
pub fn run(command: impl FnOnce() -> Result<u8, Failure>) -> Result<u8, Failure> {
    watch();
    let result = catch_unwind(AssertUnwindSafe(command));
    cancel::watch(None);
    match result {
        Err(payload) if payload.is::<Cancelled>() => {
            eprintln!("stickslip: interrupted; nothing was written");
            Ok(EXIT_INTERRUPTED)
        }
        Err(payload) => resume_unwind(payload),
        Ok(Ok(_)) if raised() => {
            eprintln!("stickslip: interrupted after the work was done; its output was written");
            Ok(EXIT_INTERRUPTED)
        }
        Ok(done) => done,
    }
}
