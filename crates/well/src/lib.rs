//! rodwear-well: the well description (well.toml + survey.csv), units, and the borehole
//! trajectory with curvature, torsion and a frame that stays finite in straight sections.
//!
//! Axis convention (the only one in rodwear): north, east, down. MD positive down from the
//! wellhead.

pub mod csv_input;
pub mod defaults;
pub mod error;
pub mod model;
pub mod survey;
pub mod trajectory;
pub mod units;

pub use error::InputError;
pub use model::*;
pub use survey::{Station, Survey};
pub use trajectory::{Trajectory, TrajectoryPoint};

pub mod parse;
pub use parse::{load_well, parse_survey, parse_well};
