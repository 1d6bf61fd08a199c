//! talus — an implicit material point method for granular flow and large-deformation solids.
//!
//! The method of Iaconeta, Larese, Rossi & Oñate (variational implicit MPM in Kratos), built as:
//! [`grid`] (background mesh) + [`particles`] (material points) + [`material`] (constitutive laws)
//! → [`step`] (one implicit step, as phases) with [`formulation`] (the point contributions of the
//! irreducible and mixed forms) and [`linalg`] (equations and solvers).
// Index loops mirror the index notation of the mathematics; `!(x > 0.0)` deliberately catches NaN.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord, clippy::too_many_arguments, clippy::type_complexity)]

pub mod bench;
pub mod case;
pub mod formulation;
pub mod gmsh;
pub mod gravity_stage;
pub mod grid;
pub mod kratos;
pub mod linalg;
pub mod material;
pub mod math;
pub mod measure;
pub mod model;
pub mod output;
pub mod particles;
pub mod plot;
pub mod run;
pub mod simulation;
pub mod step;
