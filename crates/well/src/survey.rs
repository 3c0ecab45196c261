//! The directional survey (survey.csv).

use std::path::PathBuf;

/// One survey station, SI units (m, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    /// Measured depth, m.
    pub md: f64,
    /// Inclination from vertical, rad, in [0, pi].
    pub inclination: f64,
    /// Azimuth from north towards east, rad, normalised to [0, 2 pi).
    pub azimuth: f64,
}

/// A survey: stations with strictly increasing MD.
#[derive(Debug, Clone, PartialEq)]
pub struct Survey {
    /// File it was read from (empty for a survey built in code).
    pub path: PathBuf,
    pub stations: Vec<Station>,
}
