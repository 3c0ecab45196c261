//! LongitudinalModel: externally driven stepping (the FMU's doStep) against the unit-driven
//! stepping, time-step limits, tapered strings, divergence and input errors.
#![allow(clippy::unwrap_used)] // tests may unwrap

mod common;

use common::*;
use rodwear_longitudinal::*;
use rodwear_well::{RodKind, RodTaper};

#[test]
fn external_drive_matches_the_internal_unit() {
    let well = paper_well();
    let opts = ModelOptions::default();
    let mut a = LongitudinalModel::with_geometry(&well, paper_geometry(), &opts).unwrap();
    let mut b = a.clone();
    let motion = a.motion().clone();
    let dt = 0.01; // a 10 ms master step, sub-stepped about 11 times inside
    let mut worst: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for k in 1..=1500 {
        let t = dt * k as f64;
        a.step(dt, motion.position(t)).unwrap();
        b.step_internal(dt).unwrap();
        let (sa, sb) = (a.snapshot(), b.snapshot());
        assert!((sa.time - t).abs() < 1e-9 && (sb.time - t).abs() < 1e-9);
        worst = worst.max((sa.polished_rod_load - sb.polished_rod_load).abs());
        scale = scale.max(sb.polished_rod_load.abs());
    }
    // The external drive interpolates the polished rod linearly within each 10 ms step: the
    // position error is <= a dt^2 / 8 = 1.2 m/s2 * 1e-4 / 8 = 1.5e-5 m, i.e. a load error
    // <= E A / dx * 1.5e-5 = 16 MN/m * 1.5e-5 m = 240 N in the top segment, and it is
    // smoothed by the string below: 0.5 % of the load.
    println!(
        "external vs internal drive over 15 s: max PRL difference {worst:.1} N of {scale:.0} N"
    );
    assert!(worst < 0.005 * scale);
}

#[test]
fn time_step_is_the_courant_limit() {
    let mut well = paper_well();
    well.rods[0].coupling_diameter = well.rods[0].diameter; // no couplings: a = sqrt(E / rho)
    well.pump.plunger_diameter = 1e-4; // negligible barrel spring
    let m = LongitudinalModel::with_geometry(&well, paper_geometry(), &ModelOptions::default())
        .unwrap();
    let dx = 1305.0 / (1305.0f64 / 5.0).ceil();
    let courant = m.max_time_step() * wave_speed() / dx;
    println!(
        "max time step {:.4e} s: Courant number {courant:.6}",
        m.max_time_step()
    );
    // The 0.1 mm plunger's barrel spring (K A_p ~ 2 N/m against E A / dx ~ 1.6e7 N/m) shifts
    // the Gershgorin bound by ~1e-7.
    assert!((courant - 0.9).abs() < 1e-6);
}

#[test]
fn tapered_string_stretches_as_the_sum_of_its_tapers() {
    // 25 mm over 19 mm over sinker bars 38 mm, in air: stretch = sum over tapers of
    // int F(x) / (E A_j) dx with F the weight below x.
    let taper = |d: f64, l: f64, kind| RodTaper {
        kind,
        diameter: d,
        length: l,
        ..plain_rod(l)
    };
    let rods = [
        taper(0.025, 400.0, RodKind::Rod),
        taper(0.019, 500.0, RodKind::Rod),
        taper(0.038, 100.0, RodKind::SinkerBar),
    ];
    let grid = RodGrid::new(&rods, 10.0, std::path::Path::new("t")).unwrap();
    let params = SolverParams {
        gravity: G,
        fluid_density: 0.0,
        wellhead_pressure: 0.0,
        damping_rate_up: 8.0,
        damping_rate_down: 8.0,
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
    let mut s = AxialSolver::new_static(
        grid,
        AxialGeometryTable::vertical(1100.0),
        params,
        0.0,
        pump,
    );
    let n = s.grid().len();
    s.set_state(&vec![0.0; n], &vec![0.0; n], 0.0);
    let h = 0.9 * s.stable_time_step();
    for _ in 0..(8.0 / h) as usize {
        s.step(h, 0.0).unwrap();
    }
    let stretch = s.displacement()[n - 1];
    // Analytic: w_j = rho g A_j; W_below(j) = weight of the tapers below taper j.
    let w: Vec<f64> = rods.iter().map(|r| 7800.0 * G * r.area()).collect();
    let mut exact = 0.0;
    let mut below = 0.0;
    for j in (0..3).rev() {
        let (l, ea) = (rods[j].length, 210e9 * rods[j].area());
        exact += (below * l + 0.5 * w[j] * l * l) / ea;
        below += w[j] * l;
    }
    let err = (stretch - exact).abs() / exact;
    println!(
        "tapered string: stretch {stretch:.6} m, analytic {exact:.6} m, relative error {err:.2e}"
    );
    assert!(err < 1e-6);
}

#[test]
fn divergence_names_the_node_and_the_time() {
    let mut s = bare_solver(300.0, 5.0, 0.0, G);
    let h = 1.2 * s.stable_time_step(); // beyond the Courant limit
    let n = s.grid().len();
    let u: Vec<f64> = (0..n).map(|i| 1e-6 * ((i * 7919) % 13) as f64).collect();
    s.set_state(&u, &vec![0.0; n], 0.0);
    let mut err = None;
    for _ in 0..100_000 {
        if let Err(e) = s.step(h, 0.0) {
            err = Some(e);
            break;
        }
    }
    let e = err.expect("an unstable step must diverge");
    println!("{e}");
    match e {
        LongitudinalError::Diverged { node, time_s, .. } => assert!(node > 0 && time_s > 0.0),
        other => panic!("{other}"),
    }
}

#[test]
fn bad_steps_and_bad_wells_are_errors() {
    let well = paper_well();
    let mut m = LongitudinalModel::with_geometry(&well, paper_geometry(), &ModelOptions::default())
        .unwrap();
    assert!(matches!(
        m.step(0.0, 0.0),
        Err(LongitudinalError::InvalidStep(_))
    ));
    assert!(matches!(
        m.step(0.01, f64::NAN),
        Err(LongitudinalError::InvalidStep(_))
    ));
    type Edit = Box<dyn Fn(&mut rodwear_well::Well)>;
    let cases: Vec<(&str, Edit)> = vec![
        ("pump.fillage", Box::new(|w| w.pump.fillage = 1.5)),
        ("pump.fillage", Box::new(|w| w.pump.fillage = 0.0)),
        ("unit.speed", Box::new(|w| w.unit.speed = 0.0)),
        ("unit.stroke", Box::new(|w| w.unit.stroke = -1.0)),
        (
            "pump.intake_pressure",
            Box::new(|w| w.pump.intake_pressure = 50e6),
        ),
        ("rods", Box::new(|w| w.rods.clear())),
        (
            "longitudinal.segment_length",
            Box::new(|w| w.longitudinal.segment_length = 0.0),
        ),
    ];
    for (field, edit) in cases {
        let mut w = well.clone();
        edit(&mut w);
        let e = LongitudinalModel::with_geometry(&w, paper_geometry(), &ModelOptions::default())
            .unwrap_err();
        println!("{e}");
        assert!(matches!(e, LongitudinalError::Input(_)));
        assert!(e.to_string().contains(field), "{e} should name {field}");
    }
}

#[test]
fn the_well_damping_factor_is_the_fundamental_damping_ratio() {
    // solver_setup turns fluid.damping D into c = pi D / tau; for a uniform string without
    // couplings tau = L / a, so c = 2 D omega_1 with omega_1 = pi a / (2 L).
    let mut well = paper_well();
    well.rods[0].coupling_diameter = well.rods[0].diameter;
    well.fluid.damping = 0.1;
    let m = LongitudinalModel::with_geometry(&well, paper_geometry(), &ModelOptions::default())
        .unwrap();
    let omega1 = std::f64::consts::PI * wave_speed() / (2.0 * 1305.0);
    let c = m.solver().params().damping_rate_down;
    let zeta = c / (2.0 * omega1);
    println!("D = 0.1: c = {c:.5} 1/s, c / (2 omega_1) = {zeta:.6}");
    assert!((zeta - 0.1).abs() < 1e-12);
}
