//! Long runs off the interpreter: the work runs on its own thread (a rayon pool whose
//! workers watch a cancel flag) while the calling thread, without the GIL, waits in slices
//! of 50 ms and between them takes the GIL to look for signals. Ctrl-C raises the flag, the
//! run stops at its next checkpoint (`stickslip::cancel`), and `KeyboardInterrupt` is raised
//! here; a panic becomes a Python exception instead of ending the interpreter.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

use pyo3::prelude::*;

use stickslip::cancel::{self, Cancelled};

use crate::failure::{Failure, internal};

/// How often the waiting thread looks for signals.
const POLL: Duration = Duration::from_millis(50);

/// What a run's thread sends back.
type Outcome<T> = Result<Result<T, Failure>, String>;

/// Runs `job` on `threads` worker threads (default: all cores) and returns its result,
/// releasing the GIL meanwhile and answering signals within [`POLL`] plus one checkpoint.
pub fn run<T, F>(py: Python<'_>, threads: Option<usize>, job: F) -> PyResult<T>
where
    T: Send + 'static,
    F: FnOnce() -> Result<T, Failure> + Send + 'static,
{
    let flag: cancel::CancelFlag = Arc::new(AtomicBool::new(false));
    let (send, receive) = mpsc::channel::<Outcome<T>>();
    let watched = flag.clone();
    std::thread::Builder::new()
        .name("stickslip-run".into())
        .spawn(move || {
            let _ = send.send(in_pool(threads, watched, job));
        })
        .map_err(|e| internal(format!("cannot start a thread: {e}")))?;
    let mut receive = receive;
    loop {
        // the receiver is Send but not Sync: it goes into the GIL-free wait and back
        let (got, back) = py.detach(move || (receive.recv_timeout(POLL), receive));
        receive = back;
        match got {
            Ok(Ok(result)) => return result.map_err(|f| f.into_pyerr(py)),
            Ok(Err(panic)) => return Err(internal(panic)),
            Err(RecvTimeoutError::Timeout) => {
                if let Err(signal) = py.check_signals() {
                    flag.store(true, Ordering::Relaxed);
                    // the run ends at its next checkpoint; wait so that it frees its cores
                    let _ = py.detach(move || receive.recv());
                    return Err(signal);
                }
            }
            Err(RecvTimeoutError::Disconnected) => {
                return Err(internal("the run's thread ended without a result".into()));
            }
        }
    }
}

/// The job in a pool whose workers watch `flag`; a panic as its message.
fn in_pool<T, F>(threads: Option<usize>, flag: cancel::CancelFlag, job: F) -> Outcome<T>
where
    T: Send,
    F: FnOnce() -> Result<T, Failure> + Send,
{
    let mut builder =
        rayon::ThreadPoolBuilder::new().start_handler(move |_| cancel::watch(Some(flag.clone())));
    if let Some(t) = threads {
        builder = builder.num_threads(t);
    }
    let pool = builder
        .build()
        .map_err(|e| format!("cannot start worker threads: {e}"))?;
    catch_unwind(AssertUnwindSafe(|| pool.install(job))).map_err(|payload| {
        if payload.downcast_ref::<Cancelled>().is_some() {
            "cancelled".to_string()
        } else if let Some(s) = payload.downcast_ref::<&str>() {
            (*s).to_string()
        } else if let Some(s) = payload.downcast_ref::<String>() {
            s.clone()
        } else {
            "a panic".to_string()
        }
    })
}
