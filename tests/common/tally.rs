//! A random test's own count of what it checked, so that a run whose generated problems were
//! mostly skipped (infeasible, or not solved to optimal) fails instead of passing vacuously.

use proptest::strategy::Strategy;
use proptest::test_runner::{Config, TestCaseResult, TestRunner};
use std::cell::Cell;

/// The cases of a random test: those whose claim was checked and those skipped.
#[derive(Default)]
pub struct Tally {
    checked: Cell<usize>,
    skipped: Cell<usize>,
}

impl Tally {
    /// One case whose claim was checked.
    pub fn checked(&self) {
        self.checked.set(self.checked.get() + 1);
    }

    /// One case skipped: the claim did not apply to it.
    pub fn skipped(&self) {
        self.skipped.set(self.skipped.get() + 1);
    }

    /// Fails when fewer than `least` cases were checked or more than `max_share` of all
    /// cases were skipped.
    pub fn assert_enough(&self, what: &str, least: usize, max_share: f64) {
        let (checked, skipped) = (self.checked.get(), self.skipped.get());
        let share = skipped as f64 / (checked + skipped).max(1) as f64;
        eprintln!(
            "{what}: {checked} checked, {skipped} skipped ({:.0}%)",
            100.0 * share
        );
        assert!(
            checked >= least,
            "{what}: only {checked} cases checked (at least {least})"
        );
        assert!(
            share <= max_share,
            "{what}: {skipped} of {} cases skipped, over {:.0}%",
            checked + skipped,
            100.0 * max_share
        );
    }
}

/// Runs `test` on `cases` values drawn from `strategy` (shrinking a failure to its smallest
/// case, as `proptest!` does) and returns the tally the test kept.
pub fn run_counted<S: Strategy>(
    cases: u32,
    strategy: S,
    test: impl Fn(S::Value, &Tally) -> TestCaseResult,
) -> Tally {
    let tally = Tally::default();
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    if let Err(e) = runner.run(&strategy, |value| test(value, &tally)) {
        panic!("{e}");
    }
    tally
}
