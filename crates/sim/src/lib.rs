//! rodwear-sim: the coupled driver — longitudinal model, transverse models 1-3 with contact,
//! and the wear accumulator — shared by `rodwear simulate`, the FMU, `rodwear report` and
//! `rodwear batch`, so all of them run the same code.
//!
//! Two ways in:
//!
//! - **Stepping** (the FMU's doStep): [`Simulation::new`] builds everything from a [`Well`]
//!   and [`SimOptions`]; [`Simulation::step`] advances the live longitudinal model and the
//!   transverse model together by `dt` (the transverse model sub-steps as its stability limit
//!   needs), driven by the well's own pumping unit ([`Drive::Internal`]) or by a polished-rod
//!   position given from outside ([`Drive::PolishedRod`]); [`Simulation::outputs`] reads the
//!   current [`Outputs`]; [`Simulation::reset`] goes back to t = 0 (eq. 22: at rest on the
//!   axis, top of the stroke).
//! - **Batch / CLI**: [`run`] takes the longitudinal model to its periodic state
//!   (`run_to_periodic`), then plays that cycle back to the transverse model for
//!   `opts.cycles` cycles from rest (eq. 22) and records the last cycle: per-node statistics,
//!   the seed's Tables 1-4, snapshots, monitors, a depth-time map, side loads per coupling
//!   and rod, and the wear result. [`compare`] gives the statistics between models (the
//!   "standard deviation of the difference with model 1" of the seed's tables).
//!
//! Problem, integrator and driver are kept apart: the equations and RK4 live in
//! rodwear-transverse ([`rodwear_transverse::TransverseSolver`]), the loop and its observers
//! live here.

mod driver;
mod error;
mod result;

pub use driver::{
    compare, geometry_table, run, run_with, AxialCycle, Drive, Outputs, Progress, SimOptions,
    Simulation,
};
pub use error::SimError;
pub use result::{
    ContactMap, LongitudinalCycle, ModelComparison, ModelDifference, RunResult, SideLoad,
};

pub use rodwear_transverse::stats::{
    CycleTable, MonitorSeries, MonitorTable, NodeStats, Snapshot, SnapshotTable,
};
pub use rodwear_transverse::TransverseNode;
pub use rodwear_well::{ContactBody, ContactForceRule, TransverseModel, Well};
