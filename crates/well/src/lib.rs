//! rodwear-well: the well description (well.toml + survey.csv), units, and the borehole
//! trajectory with curvature, torsion and a frame that stays finite in straight sections.
//!
//! Axis convention (the only one in rodwear): north, east, down. MD positive down from the
//! wellhead. The file formats are in `docs/formats.md`, the trajectory's method in
//! `docs/physics.md` (section 2) and in [`trajectory`].
//!
//! - [`parse`]: well.toml ([`load_well`], [`parse_well`]) with errors naming file, line and key.
//! - [`csv_input`]: survey.csv ([`parse_survey`]) and the measured polished-rod position file.
//! - [`defaults`]: every default value of well.toml, with its source.
//! - [`units`]: quantity strings with units, to SI.
//! - [`trajectory`]: minimum curvature and the smooth trajectory.
//! - [`model`]: the typed, SI well description.
//! - [`examples`]: wells the tests share, built in code or from text.
//! - [`validate`]: [`Well::validate`], the physical and consistency checks of a well however it
//!   was made.
//!
//! # Example
//!
//! A helix built in code (inclination 30 degrees, azimuth turning 0.01 rad/m, a station every
//! 2 m) has curvature `p' sin a` and torsion `p' cos a`:
//!
//! ```
//! use rodwear_well::{Station, Survey, Trajectory};
//! let (inc, turn) = (30f64.to_radians(), 0.01); // rad, rad/m
//! let stations = (0..=300)
//!     .map(|i| {
//!         let md = 2.0 * i as f64;
//!         Station { md, inclination: inc, azimuth: (turn * md).rem_euclid(std::f64::consts::TAU) }
//!     })
//!     .collect();
//! let survey = Survey { path: "helix.csv".into(), stations };
//! let traj = Trajectory::from_survey(&survey)?;
//! let p = traj.at(300.0); // the smooth curve: position, inc/azi, Bishop frame, k1, k2, k, T, ...
//! assert!((p.curvature - turn * inc.sin()).abs() < 1e-6 * turn);
//! assert!((p.torsion - turn * inc.cos()).abs() < 1e-6 * turn);
//! assert!((p.k1.hypot(p.k2) - p.curvature).abs() < 1e-12);
//! # Ok::<(), rodwear_well::InputError>(())
//! ```
//!
//! A well folder is read with [`load_well`] (the folder or its well.toml), and
//! `Trajectory::from_survey(&well.survey)` gives its trajectory.

pub mod csv_input;
pub mod defaults;
pub mod error;
pub mod examples;
pub mod model;
pub mod survey;
pub mod trajectory;
pub mod units;
pub mod validate;
pub mod validate_unit;

pub use error::InputError;
pub use model::*;
pub use survey::{Station, Survey};
pub use trajectory::{Trajectory, TrajectoryPoint};

pub mod parse;
pub use parse::{load_well, parse_survey, parse_well, parse_well_at, well_toml_path};
