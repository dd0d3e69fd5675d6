//! Contact laws between grains: `pair_style granular` with Hooke normal force
//! (`src/GRANULAR/pair_granular.cpp`, doc `pair_granular.rst`).

pub mod granular;
pub mod law;
pub mod model;
pub mod real;
pub mod single;
#[cfg(target_arch = "x86_64")]
mod lanes;
#[cfg(target_arch = "x86_64")]
mod separation_lanes;
pub mod stability;

pub use granular::PairGranular;
pub use model::{ContactModel, Damping, Normal, Rolling, Tangential, Twisting};
