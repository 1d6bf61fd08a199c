//! Observables computed from the state: energies (and, for granular columns, runout and heights).

pub mod column;
pub mod energy;
