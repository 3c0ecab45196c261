//! The borehole trajectory: minimum-curvature positions and a smooth (C2 or better) curve with
//! curvature, torsion, their derivatives and a frame.
//!
//! API CONTRACT (other crates code against this; implementation to be completed):

use nalgebra::Vector3;

use crate::survey::Survey;

/// The trajectory at one MD. Vectors are in (north, east, down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryPoint {
    /// Measured depth, m.
    pub md: f64,
    /// Position (north, east, TVD), m, of the smooth curve.
    pub position: Vector3<f64>,
    /// Inclination, rad.
    pub inclination: f64,
    /// Azimuth, rad in [0, 2 pi).
    pub azimuth: f64,
    /// Unit tangent.
    pub tangent: Vector3<f64>,
    /// Rotation-minimising (Bishop) frame: m1, m2 orthonormal, tangent x m1 = m2. At the
    /// wellhead of a vertical top, m1 = north, m2 = east.
    pub m1: Vector3<f64>,
    pub m2: Vector3<f64>,
    /// Curvature vector in the Bishop frame: d tangent / ds = k1 m1 + k2 m2, 1/m.
    pub k1: f64,
    pub k2: f64,
    /// d k1/ds, d k2/ds, 1/m2.
    pub dk1: f64,
    pub dk2: f64,
    /// d2 k1/ds2, d2 k2/ds2, 1/m3.
    pub d2k1: f64,
    pub d2k2: f64,
    /// Frenet curvature k = |k1 m1 + k2 m2|, 1/m.
    pub curvature: f64,
    /// Frenet torsion T, 1/m (0 where the curvature vanishes).
    pub torsion: f64,
    /// dk/ds, 1/m2.
    pub dcurvature: f64,
    /// d2k/ds2, 1/m3.
    pub d2curvature: f64,
    /// dT/ds, 1/m2.
    pub dtorsion: f64,
}

/// A smooth borehole trajectory built from a survey.
#[derive(Debug, Clone)]
pub struct Trajectory {
    survey: Survey,
}

impl Trajectory {
    /// Build from a survey (at least two stations, MD increasing, first station at MD 0 or
    /// above the first rod).
    pub fn from_survey(survey: &Survey) -> Self {
        Trajectory {
            survey: survey.clone(),
        }
    }

    /// The survey this was built from.
    pub fn survey(&self) -> &Survey {
        &self.survey
    }

    /// MD of the last station, m.
    pub fn total_md(&self) -> f64 {
        self.survey.stations.last().map(|s| s.md).unwrap_or(0.0)
    }

    /// The smooth trajectory at `md` (clamped to the survey's range).
    pub fn at(&self, md: f64) -> TrajectoryPoint {
        let _ = md;
        todo!("smooth trajectory")
    }

    /// Minimum-curvature positions (north, east, TVD) at the survey stations, m.
    pub fn minimum_curvature_positions(&self) -> Vec<Vector3<f64>> {
        todo!("minimum curvature")
    }

    /// Dogleg severity of the minimum-curvature interval containing `md`, rad/m.
    pub fn dogleg_severity(&self, md: f64) -> f64 {
        let _ = md;
        todo!("dogleg severity")
    }
}
