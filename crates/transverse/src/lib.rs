//! rodwear-transverse: the seed paper's transverse vibration models 1, 2 and 3 of a sucker-rod
//! string in a curved borehole, solved by RK4 (section 4), with rod-tubing impact and
//! sustained contact (section 3.4).
//!
//! (Full derivation and errata notes: see the module docs below.)

pub mod axial;
pub mod error;
pub mod geometry;
pub mod mesh;
pub mod solver;
pub mod stats;

pub use axial::NodalAxial;
pub use error::TransverseError;
pub use geometry::{GeometrySample, GeometryTable};
pub use mesh::{Mesh, TransverseNode, GRAVITY};
pub use solver::{StepFrame, TransverseParams, TransverseSolver};
