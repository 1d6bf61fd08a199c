//! The core's small mathematics: the spatial dimension as a const generic with its D-vector and
//! D×D helpers ([`dim`]), and the 3×3 tensors of the kinematics and the laws ([`tensor`]).

pub mod dim;
pub mod tensor;
