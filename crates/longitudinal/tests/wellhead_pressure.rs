//! The wellhead (tubing-head) pressure on the polished rod.
#![allow(clippy::unwrap_used)]

mod common;

use common::*;
use rodwear_longitudinal::{
    AxialGeometryTable, AxialSolver, PumpParams, PumpState, RodGrid, SolverParams,
};

/// A uniform rod hanging in a vertical well with a gas-filled (weightless) annulus at the
/// wellhead pressure p, no pump load: the rod's top is above the wellhead (stroke S), the
/// pressure acts on its bottom face only (a constant section takes no axial force from the
/// lateral pressure, nor from the stuffing box seal), so statically the true force at the
/// bottom is -p A and the polished-rod load is the weight in air less p A.
#[test]
fn wellhead_pressure_lifts_the_polished_rod_by_p_times_rod_area() {
    let length = 1000.0;
    let p_wh = 2e6;
    let grid = RodGrid::new(&[plain_rod(length)], 5.0, std::path::Path::new("test")).unwrap();
    let params = SolverParams {
        gravity: G,
        fluid_density: 0.0,
        wellhead_pressure: p_wh,
        damping_rate_up: 0.0,
        damping_rate_down: 0.0,
        friction_coefficient: 0.0,
        friction_velocity: 0.005,
        stroke: 6.0,
        pump: PumpParams {
            plunger_area: 1e-3,
            intake_pressure: p_wh,
            discharge_pressure: p_wh,
            fillage: 1.0,
            friction: 0.0,
            compression_rate: 1.0,
        },
    };
    let pump = PumpState::top_of_stroke(&params.pump, 6.0);
    let s = AxialSolver::new_static(
        grid,
        AxialGeometryTable::vertical(length + 10.0),
        params,
        0.0,
        pump,
    );
    let snap = s.snapshot();
    let area = std::f64::consts::PI / 4.0 * 0.022 * 0.022;
    let weight = 7800.0 * area * length * G;
    let expected = weight - p_wh * area;
    let last = snap.true_force.len() - 1;
    eprintln!(
        "polished-rod load {:.3} N, expected {:.3} N (weight {:.3} N, p A {:.3} N); bottom true force {:.3} N",
        snap.polished_rod_load, expected, weight, p_wh * area, snap.true_force[last]
    );
    assert!((snap.true_force[last] + p_wh * area).abs() < 1e-6 * weight);
    assert!(
        (snap.polished_rod_load - expected).abs() < 1e-6 * weight,
        "polished-rod load {} N, want {} N",
        snap.polished_rod_load,
        expected
    );
}

/// The same rod in liquid below the wellhead, with a pump load: statically the polished-rod
/// load is the weight in air plus the true force at the bottom, `pump load - p_bottom A`,
/// p_bottom = p_wh + rho_f g (L - S): buoyancy acts through the bottom face only. The solver
/// buoys the unstretched immersed volume (small strain), so the depth is the unstretched one
/// below the wellhead, up to the stretch of the 6 m above it (~3 mm: ~3e-7 of the load);
/// with the stretched bottom depth the load would differ by rho_f g A u_bottom (~1 N here).
#[test]
fn polished_rod_load_is_weight_in_air_plus_true_bottom_force() {
    let (length, stroke, p_wh, rho_f) = (1000.0, 6.0, 0.5e6, 1000.0);
    let grid = RodGrid::new(&[plain_rod(length)], 5.0, std::path::Path::new("test")).unwrap();
    let p_d = p_wh + rho_f * G * (length - stroke);
    let params = SolverParams {
        gravity: G,
        fluid_density: rho_f,
        wellhead_pressure: p_wh,
        damping_rate_up: 0.0,
        damping_rate_down: 0.0,
        friction_coefficient: 0.0,
        friction_velocity: 0.005,
        stroke,
        pump: PumpParams {
            plunger_area: 1e-3,
            intake_pressure: 1e6,
            discharge_pressure: p_d,
            fillage: 1.0,
            friction: 0.0,
            compression_rate: 1.0,
        },
    };
    let pump = PumpState::top_of_stroke(&params.pump, stroke);
    let s = AxialSolver::new_static(
        grid,
        AxialGeometryTable::vertical(length + 10.0),
        params,
        0.0,
        pump,
    );
    let snap = s.snapshot();
    let area = std::f64::consts::PI / 4.0 * 0.022 * 0.022;
    let weight = 7800.0 * area * length * G;
    let p_bottom = p_wh + rho_f * G * (length - stroke);
    let expected = weight + snap.pump_load - p_bottom * area;
    let rel = (snap.polished_rod_load - expected).abs() / expected;
    eprintln!(
        "polished-rod load {:.3} N, expected {:.3} N (rel {rel:.2e})",
        snap.polished_rod_load, expected
    );
    assert!(snap.pump_load > 0.0);
    assert!(rel < 1e-6, "{} vs {}", snap.polished_rod_load, expected);
}
