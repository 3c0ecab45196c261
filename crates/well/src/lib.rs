//! rodwear-well: the well description (well.toml + survey.csv), units, and the borehole
//! trajectory with curvature, torsion and a frame that stays finite in straight sections.
//!
//! Axis convention (the only one in rodwear): north, east, down. MD positive down from the
//! wellhead.
//!
//! ```no_run
//! use rodwear_well::{load_well, Trajectory};
//! # fn main() -> Result<(), rodwear_well::InputError> {
//! let well = load_well(std::path::Path::new("wells/paper-example"))?; // folder or well.toml
//! let traj = Trajectory::from_survey(&well.survey)?;
//! let p = traj.at(400.0); // smooth curve: position, inc/azi, Bishop frame, k1, k2, k, T, ...
//! let mc = traj.minimum_curvature_positions(); // at the stations
//! let dls = traj.dogleg_severity(400.0); // rad/m, minimum curvature
//! # let _ = (p, mc, dls); Ok(()) }
//! ```
//!
//! - [`parse`]: well.toml ([`load_well`], [`parse_well`]) with errors naming file, line and key.
//! - [`csv_input`]: survey.csv ([`parse_survey`]) and the measured polished-rod position file.
//! - [`defaults`]: every default value of well.toml, with its source.
//! - [`units`]: quantity strings with units, to SI.
//! - [`trajectory`]: minimum curvature and the smooth trajectory (see its docs for the method).
//! - [`model`]: the typed, SI well description.
//! - [`examples`]: wells the tests share, built in code or from text.
//! - [`validate`]: [`Well::validate`], the physical and consistency checks of a well however it
//!   was made.

pub mod csv_input;
pub mod defaults;
pub mod error;
pub mod examples;
pub mod model;
pub mod survey;
pub mod trajectory;
pub mod units;
pub mod validate;

pub use error::InputError;
pub use model::*;
pub use survey::{Station, Survey};
pub use trajectory::{Trajectory, TrajectoryPoint};

pub mod parse;
pub use parse::{load_well, parse_survey, parse_well, parse_well_at, well_toml_path};
