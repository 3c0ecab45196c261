//! Wells and grids built in code for the longitudinal tests.
#![allow(dead_code, clippy::unwrap_used)]

use std::path::PathBuf;

use rodwear_longitudinal::{
    AxialGeometryTable, AxialSolver, PumpParams, PumpState, RodGrid, SolverParams,
};
use rodwear_well::*;

pub const G: f64 = 9.80665;

/// A 22 mm steel rod taper without couplings.
pub fn plain_rod(length: f64) -> RodTaper {
    RodTaper {
        kind: RodKind::Rod,
        diameter: 0.022,
        length,
        rod_length: 9.0,
        coupling_diameter: 0.022,
        coupling_length: 0.0,
        density: 7800.0,
        elastic_modulus: 210e9,
        grade: rodwear_well::RodGrade::D,
    }
}

/// The seed paper's well (section 5.1) with its deviation built in code: rods 22 mm,
/// couplings 46 mm x 0.1 m, 1305 m, 7800 kg/m3, 210 GPa, stroke 6 m at 6 spm.
pub fn paper_well() -> Well {
    Well {
        name: "paper-like".into(),
        toml_path: PathBuf::from("paper-like/well.toml"),
        survey: Survey {
            path: PathBuf::new(),
            stations: vec![],
        },
        rods: vec![RodTaper {
            coupling_diameter: 0.046,
            coupling_length: 0.1,
            ..plain_rod(1305.0)
        }],
        // Tubing, pump, fluid, unit and settings of the shared J-shaped well: the same values.
        ..rodwear_well::examples::j_shaped()
    }
}

/// Smooth step 0 -> 1 over [a, b] (C1).
fn ramp(s: f64, a: f64, b: f64) -> f64 {
    let r = ((s - a) / (b - a)).clamp(0.0, 1.0);
    r * r * (3.0 - 2.0 * r)
}

/// Inclination of the paper-like well, rad: vertical to 330 m, build to 25 deg by 470 m
/// (about 5.4 deg/30 m, the first deviation section near 400 m), hold, drop to 12 deg between
/// 1050 m and 1150 m (the second section near 1100 m), hold to TD.
pub fn paper_inclination(md: f64) -> f64 {
    let a = 25f64.to_radians() * ramp(md, 330.0, 470.0);
    a - 13f64.to_radians() * ramp(md, 1050.0, 1150.0)
}

pub fn paper_geometry() -> AxialGeometryTable {
    AxialGeometryTable::planar(1400.0, 0.5, paper_inclination)
}

/// A bare solver for a uniform rod in air: no fluid, no pump, no friction; `gravity` as given.
pub fn bare_solver(length: f64, dx: f64, damping_rate: f64, gravity: f64) -> AxialSolver {
    let grid = RodGrid::new(&[plain_rod(length)], dx, std::path::Path::new("test")).unwrap();
    let params = SolverParams {
        gravity,
        fluid_density: 0.0,
        wellhead_pressure: 0.0,
        damping_rate_up: damping_rate,
        damping_rate_down: damping_rate,
        friction_coefficient: 0.0,
        friction_velocity: 0.005,
        stroke: 0.0,
        pump: PumpParams {
            plunger_area: 0.0,
            intake_pressure: 0.0,
            discharge_pressure: 0.0,
            fillage: 1.0,
            friction: 0.0,
            compression_rate: 1.0,
        },
    };
    let pump = PumpState::top_of_stroke(&params.pump, 0.0);
    AxialSolver::new_static(
        grid,
        AxialGeometryTable::vertical(length + 10.0),
        params,
        0.0,
        pump,
    )
}

pub fn wave_speed() -> f64 {
    (210e9f64 / 7800.0).sqrt()
}
