//! Simulation (SPEC §7): seeded, portable randomness, noise models, missions, Monte Carlo.

pub mod rng;

pub use rng::SimRng;
