//! rodwear-transverse: the seed paper's transverse vibration models 1, 2 and 3 of a sucker-rod
//! string in a curved borehole, solved by RK4 as the paper does (section 4, eq. 31), with the
//! tubing as a constraint the rod strikes and leans on (section 3.4).
//!
//! The equations are written in the rotation-minimising (Bishop) frame of the hole, so they
//! stay finite in straight sections; the derivation, the three models, the discretisation,
//! the contact rule and the seed's errata are in `docs/physics.md` (sections 4, 5 and 7).
//!
//! Layout (problem / integrator / driver apart):
//! - [`mesh`]: the string cut into nodes (couplings on nodes, lumped coupling mass, guides);
//! - [`geometry`]: the borehole as a fine MD table of Bishop curvature and gravity components;
//! - [`axial`]: the effective axial force and u_s(t) on the nodes (from the longitudinal
//!   model's [`rodwear_longitudinal::AxialSnapshot`]);
//! - [`solver`]: right-hand side (eqs. 9, 13, 14 / 17, 18 / 19, 20), RK4 and the restraint
//!   (eqs. 23-30 with errata 3, 4, 7);
//! - [`stats`]: observers and the statistics of the seed's Tables 1-4.
//!
//! The loop that feeds axial loading and observers lives in rodwear-sim.
//!
//! # Example
//!
//! A 10 m span of 22 mm rod in a straight hole: the automatic time step is 0.9 of RK4's
//! stability limit `2.8 / omega_max`, with `omega_max^2 = EI/(rho A) (2/h)^4` without
//! tension; a step from rest on the axis stays at rest.
//!
//! ```
//! use rodwear_transverse::{
//!     GeometrySample, GeometryTable, Mesh, NodalAxial, TransverseParams, TransverseSolver,
//! };
//! let (ei, rho_a, len, n) = (2.4e3, 2.97, 10.0, 20); // N m2, kg/m, m, intervals
//! let mesh = Mesh::uniform(len, n, rho_a, ei, 0.01, 0.0); // clearance 1 cm, weightless
//! let hole = GeometryTable::constant(len, GeometrySample::default()); // straight
//! let params = TransverseParams { stroke: 0.0, ..TransverseParams::default() };
//! let rest = NodalAxial::uniform(mesh.len(), 0.0, 0.0, 0.0); // time 0, no axial force
//! let mut solver = TransverseSolver::new(mesh, hole, params, &rest).unwrap();
//!
//! let h = len / n as f64;
//! let omega_max = (ei / rho_a).sqrt() * (2.0 / h).powi(2);
//! let dt = solver.stable_time_step(0.0);
//! assert!((dt - 0.9 * 2.8 / omega_max).abs() < 1e-9 * dt);
//!
//! solver.step(&NodalAxial::uniform(solver.mesh().len(), dt, 0.0, 0.0)).unwrap();
//! assert!(solver.u().iter().all(|&u| u == 0.0));
//! ```
//!
//! # Units
//!
//! SI inside: m, s, kg, N; contact force per node tributary length in N/m (the seed's unit);
//! side load per node in N.

pub mod axial;
pub mod error;
pub mod geometry;
pub mod mesh;
pub mod observer;
pub mod solver;
pub mod stats;

pub use axial::NodalAxial;
pub use error::TransverseError;
pub use geometry::{GeometrySample, GeometryTable};
pub use mesh::{Mesh, TransverseNode, GRAVITY};
pub use observer::{StepFrame, StepObserver};
pub use solver::{TransverseParams, TransverseSolver};
