//! What the library's tests share: the shipped problems and small problems with answers known
//! in closed form (a zoo, as diffsol's `test_models`), the ways tests change them, their
//! optimum at the default settings, and random problems.
// Each test binary that includes this module uses a part of it (and of its re-exports).
#![allow(dead_code, unused_imports)]

mod grid;
mod problems;
mod random;
mod tally;

pub use grid::*;
pub use problems::*;
pub use random::*;
pub use tally::*;
