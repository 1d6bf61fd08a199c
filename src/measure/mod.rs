//! Observables computed from the state: energies, pressure noise (the locking signature) and,
//! for granular columns, runout and heights.

pub mod column;
pub mod energy;
pub mod pressure_noise;
