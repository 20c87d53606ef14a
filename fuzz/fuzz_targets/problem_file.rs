//! Fuzzes the problem-file parser and validator: any bytes must give a problem or an
//! error, never a panic; a problem that loads must evaluate to numbers without panicking.
#![no_main]

use libfuzzer_sys::fuzz_target;
use stickslip::evaluate::Evaluation;
use stickslip::problem::Problem;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match Problem::from_toml(text, "fuzz") {
        Ok(problem) => {
            if let Some(design) = &problem.design {
                let e = Evaluation::new(&problem, design);
                let _ = e.feasible();
            }
        }
        Err(e) => {
            // every error names a key
            assert!(!e.key.is_empty(), "an error without a key: {e}");
        }
    }
});
