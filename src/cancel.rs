//! Cooperative cancellation of long runs (an interactive caller's Ctrl-C).
//!
//! A caller that may want to stop a run gives each thread that does its work a
//! [`CancelFlag`] by [`watch`] (for a rayon pool: in its `start_handler`); the long loops
//! call [`checkpoint`] between units of work (each simulated period, each optimiser start),
//! which unwinds with a [`Cancelled`] payload once the flag is raised. The caller catches
//! it with [`std::panic::catch_unwind`] and drops the run whole: nothing half-done comes
//! back. This is how salsa cancels queries (`Cancelled::throw`): an error return would have
//! to be threaded through every search, study and simulation for a condition that only
//! ends the run. [`std::panic::resume_unwind`] does not call the panic hook, so nothing is
//! printed. A thread that watches no flag (the command line) never stops at a checkpoint.

use std::cell::RefCell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Raised (set to `true`) to ask the runs that watch it to stop.
pub type CancelFlag = Arc<AtomicBool>;

/// The unwinding payload of a cancelled run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cancelled;

thread_local! {
    static WATCHED: RefCell<Option<CancelFlag>> = const { RefCell::new(None) };
}

/// Makes the current thread's checkpoints watch `flag` (`None`: watch nothing).
pub fn watch(flag: Option<CancelFlag>) {
    WATCHED.with(|w| *w.borrow_mut() = flag);
}

/// Whether the flag the current thread watches is raised.
pub fn requested() -> bool {
    WATCHED.with(|w| {
        w.borrow()
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
    })
}

/// Unwinds with [`Cancelled`] when the current thread's flag is raised; else returns.
pub fn checkpoint() {
    if requested() {
        std::panic::resume_unwind(Box::new(Cancelled));
    }
}
