//! Cancellation: a raised flag stops a run at its next checkpoint, in the thread that
//! watches it and in a rayon pool's workers; a lowered one changes nothing.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

mod common;
use common::quad;
use stickslip::cancel::{self, Cancelled};
use stickslip::direct_search::{self, SearchSettings};
use stickslip::optimize::{self, OptimizeSettings};

/// A pool whose workers watch `flag`, as an interactive caller builds it.
fn pool(flag: &cancel::CancelFlag) -> rayon::ThreadPool {
    let flag = flag.clone();
    rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .start_handler(move |_| cancel::watch(Some(flag.clone())))
        .build()
        .expect("a pool")
}

#[test]
fn a_raised_flag_stops_a_simulation_at_its_first_period() {
    let problem = quad();
    let design = *problem.require_design().expect("a design");
    let flag = Arc::new(AtomicBool::new(true));
    cancel::watch(Some(flag.clone()));
    let run = catch_unwind(|| {
        stickslip::simulate::simulate(&problem, &design, &problem.simulation, None)
    });
    cancel::watch(None);
    let payload = run.expect_err("the run unwinds");
    assert_eq!(payload.downcast_ref::<Cancelled>(), Some(&Cancelled));
    // watching nothing, the same call runs to its end
    let r = stickslip::simulate::simulate(&problem, &design, &problem.simulation, None);
    assert!(r.is_ok());
}

#[test]
fn a_flag_lowered_throughout_leaves_the_optimum_unchanged() {
    let problem = quad();
    let settings = OptimizeSettings::default();
    let plain = optimize::optimize(&problem, &settings, &|| {}).expect("bounds");
    let flag = Arc::new(AtomicBool::new(false));
    let watched = pool(&flag)
        .install(|| optimize::optimize(&problem, &settings, &|| {}))
        .expect("bounds");
    // the same starts in the same order: the same design to the last bit
    assert_eq!(plain.evaluation.design, watched.evaluation.design);
}

#[test]
fn raising_the_flag_mid_run_stops_the_simulation_model_within_a_second() {
    let problem = quad();
    let flag = Arc::new(AtomicBool::new(false));
    let pool = pool(&flag);
    let raiser = {
        let flag = flag.clone();
        std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(300));
            flag.store(true, Ordering::Relaxed);
            Instant::now()
        })
    };
    // the whole optimum takes about 9 s on 2 cores
    // (benches/results/2026-12-21-2core-simulation-optimize.md); cancelled it must end soon
    // after the flag: a checkpoint each simulated period, each period well under a second
    let run = catch_unwind(AssertUnwindSafe(|| {
        pool.install(|| {
            direct_search::optimize(
                &problem,
                &problem.simulation,
                &SearchSettings::default(),
                &|| {},
            )
        })
    }));
    let ended = Instant::now();
    let raised = raiser.join().expect("the raiser");
    let payload = run.expect_err("the run unwinds");
    assert!(payload.downcast_ref::<Cancelled>().is_some());
    let lag = ended.saturating_duration_since(raised);
    assert!(
        lag < Duration::from_secs(1),
        "stopped {lag:?} after the flag"
    );
}

/// The binary stops a long run at Ctrl-C (SIGINT): exit 130, a message saying nothing was
/// written, and no file, temporary or not, where the answer would have gone.
#[cfg(unix)]
#[test]
fn sigint_stops_the_binary_and_writes_nothing() {
    use std::process::{Command, Stdio};
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("X.toml");
    let child = Command::new(env!("CARGO_BIN_EXE_stickslip"))
        .args([
            "optimize",
            "problems/pzt5a_brass_quad.toml",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    std::thread::sleep(Duration::from_secs(1));
    let sent = Instant::now();
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(kill.success());
    let o = child.wait_with_output().expect("wait");
    let stopped = sent.elapsed().as_secs_f64();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    assert_eq!(stderr.trim(), "stickslip: interrupted; nothing was written");
    assert!(o.stdout.is_empty());
    assert!(stopped < 5.0, "stopped {stopped} s after SIGINT");
    assert!(!out.exists());
    assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 0);
}
