//! The wave-equation kernel against analytic solutions: fixed-free natural frequency a/(4L),
//! modal damping ratio = the dimensionless damping factor, static stretch under own weight,
//! under an end load and in a fluid, the exact standing-wave solution under harmonic top
//! motion, and its convergence order.
#![allow(clippy::unwrap_used)] // tests may unwrap

mod common;

use common::*;
use rodwear_longitudinal::{
    AxialGeometryTable, AxialSolver, PumpParams, PumpState, RodGrid, SolverParams,
};
use std::f64::consts::PI;

/// Run `solver` with the top fixed at 0, sampling the bottom displacement each step.
fn free_run(s: &mut AxialSolver, h: f64, steps: usize) -> Vec<(f64, f64)> {
    let last = s.grid().len() - 1;
    let mut out = Vec::with_capacity(steps);
    for _ in 0..steps {
        s.step(h, 0.0).unwrap();
        out.push((s.time(), s.displacement()[last]));
    }
    out
}

/// Mean period from upward zero crossings (linear interpolation).
fn mean_period(series: &[(f64, f64)]) -> f64 {
    let mut crossings = Vec::new();
    for w in series.windows(2) {
        let ((t0, y0), (t1, y1)) = (w[0], w[1]);
        if y0 < 0.0 && y1 >= 0.0 {
            crossings.push(t0 + (t1 - t0) * (-y0) / (y1 - y0));
        }
    }
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
}

fn mode_shape_state(s: &AxialSolver, amp: f64) -> (Vec<f64>, Vec<f64>) {
    let l = s.grid().length();
    let u: Vec<f64> = s
        .grid()
        .x
        .iter()
        .map(|x| amp * (PI * x / (2.0 * l)).sin())
        .collect();
    (u, vec![0.0; s.grid().len()])
}

#[test]
fn fixed_free_natural_frequency_is_a_over_4l() {
    let l = 500.0;
    let mut s = bare_solver(l, 5.0, 0.0, 0.0);
    let (u, v) = mode_shape_state(&s, 0.01);
    s.set_state(&u, &v, 0.0);
    let h = 0.9 * s.stable_time_step();
    let period_exact = 4.0 * l / wave_speed();
    let steps = (12.0 * period_exact / h) as usize;
    let series = free_run(&mut s, h, steps);
    let f = 1.0 / mean_period(&series);
    let f_exact = wave_speed() / (4.0 * l);
    let err = (f - f_exact).abs() / f_exact;
    println!("fixed-free rod L = {l} m, dx = 5 m: f = {f:.6} Hz, a/(4L) = {f_exact:.6} Hz, relative error {err:.2e}");
    // Leapfrog + lumped mass dispersion for mode 1 at Courant 0.9: ~ (k dx)^2 (1 - C^2) / 24
    // = 2e-6; zero-crossing interpolation adds O(h^2). 1e-4 leaves room for both.
    assert!(err < 1e-4, "relative frequency error {err:.2e}");
}

#[test]
fn damping_factor_is_the_damping_ratio_of_the_fundamental() {
    let l = 500.0;
    let d = 0.05;
    let grid = RodGrid::new(&[plain_rod(l)], 5.0, std::path::Path::new("t")).unwrap();
    // The documented definition: c = pi D / tau (tau = one-way travel time).
    let c = PI * d / grid.travel_time;
    let mut s = bare_solver(l, 5.0, c, 0.0);
    let (u, v) = mode_shape_state(&s, 0.01);
    s.set_state(&u, &v, 0.0);
    let h = 0.9 * s.stable_time_step();
    let steps = (6.0 * 4.0 * l / wave_speed() / h) as usize;
    let series = free_run(&mut s, h, steps);
    // Successive maxima of the bottom displacement.
    let peaks: Vec<f64> = series
        .windows(3)
        .filter(|w| w[1].1 > w[0].1 && w[1].1 >= w[2].1 && w[1].1 > 0.0)
        .map(|w| w[1].1)
        .collect();
    let n = peaks.len() - 1;
    let delta = (peaks[0] / peaks[n]).ln() / n as f64;
    let zeta = delta / (4.0 * PI * PI + delta * delta).sqrt();
    let err = (zeta - d).abs() / d;
    println!("damping factor D = {d}: measured fundamental damping ratio {zeta:.5} from {n} periods, relative error {err:.2e}");
    assert!(err < 0.01, "damping ratio {zeta} vs D = {d}");
}

/// Settle `s` from the unstretched state at rest (top fixed) with heavy damping; bottom stretch.
fn settle(mut s: AxialSolver, seconds: f64) -> f64 {
    let n = s.grid().len();
    s.set_state(&vec![0.0; n], &vec![0.0; n], 0.0);
    let h = 0.9 * s.stable_time_step();
    let steps = (seconds / h) as usize;
    for _ in 0..steps {
        s.step(h, 0.0).unwrap();
    }
    s.displacement()[n - 1]
}

#[test]
fn static_stretch_under_own_weight() {
    let l = 1000.0;
    let c = 8.0; // 1/s: transients decay as exp(-c t / 2)
    let s = bare_solver(l, 10.0, c, G);
    let stretch = settle(s, 8.0);
    let exact = 7800.0 * G * l * l / (2.0 * 210e9);
    let err = (stretch - exact).abs() / exact;
    println!("own weight: stretch {stretch:.6} m, rho g L^2 / (2E) = {exact:.6} m, relative error {err:.2e}");
    assert!(err < 1e-6, "{err}");
}

#[test]
fn static_stretch_under_an_end_load() {
    let l = 1000.0;
    let load = 20e3;
    let grid = RodGrid::new(&[plain_rod(l)], 10.0, std::path::Path::new("t")).unwrap();
    let area = grid.seg_area[0];
    let plunger = 1e-3;
    let params = SolverParams {
        gravity: 0.0,
        fluid_density: 0.0,
        wellhead_pressure: 0.0,
        damping_rate_up: 8.0,
        damping_rate_down: 8.0,
        friction_coefficient: 0.0,
        friction_velocity: 0.005,
        stroke: 0.0,
        pump: PumpParams {
            plunger_area: plunger,
            intake_pressure: 0.0,
            discharge_pressure: load / plunger,
            fillage: 1.0,
            friction: 0.0,
            compression_rate: 1e-3, // a constant load: the barrel pressure hardly changes
        },
    };
    let pump = PumpState::top_of_stroke(&params.pump, 0.0);
    let s = AxialSolver::new_static(
        grid,
        AxialGeometryTable::vertical(l + 10.0),
        params,
        0.0,
        pump,
    );
    let stretch = settle(s, 8.0);
    let exact = load * l / (210e9 * area);
    let err = (stretch - exact).abs() / exact;
    println!("end load {load} N: stretch {stretch:.6} m, P L / (E A) = {exact:.6} m, relative error {err:.2e}");
    assert!(err < 1e-6, "{err}");
}

#[test]
fn static_stretch_in_a_fluid_counts_the_pressure_on_the_end_face() {
    // True force F_t = g A (rho_s (L - x) - rho_f L): stretch g L^2 (rho_s - 2 rho_f) / (2E).
    let l = 1000.0;
    let rho_f = 900.0;
    let grid = RodGrid::new(&[plain_rod(l)], 10.0, std::path::Path::new("t")).unwrap();
    let params = SolverParams {
        gravity: G,
        fluid_density: rho_f,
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
    let s = AxialSolver::new_static(
        grid,
        AxialGeometryTable::vertical(l + 10.0),
        params,
        0.0,
        pump,
    );
    let snap_static = s.snapshot();
    let stretch = settle(s, 8.0);
    let exact = G * l * l * (7800.0 - 2.0 * rho_f) / (2.0 * 210e9);
    let err = (stretch - exact).abs() / exact;
    println!("in fluid: stretch {stretch:.6} m, g L^2 (rho_s - 2 rho_f) / (2E) = {exact:.6} m, relative error {err:.2e}");
    // The rod's own stretch moves its MD by u, so the pressure is taken ~0.1 m off: 1e-4.
    assert!(err < 1e-4, "{err}");
    // Effective force at the bottom = 0 (no pump), true force = -p A (the end-face pressure).
    let n = snap_static.x.len();
    let area = PI * 0.022f64.powi(2) / 4.0;
    let p_bottom = rho_f * G * (l + stretch);
    let ft = snap_static.true_force[n - 1];
    println!(
        "bottom true force {ft:.2} N, -p A = {:.2} N",
        -p_bottom * area
    );
    assert!((ft + p_bottom * area).abs() < 1e-3 * p_bottom * area);
    assert!(snap_static.effective_force[n - 1].abs() < 1e-9);
}

/// Max error of the FD solution against the exact standing wave
/// `u = U sin(w t) cos(k (L - x)) / cos(k L)` after `t_end`, relative to its amplitude.
fn standing_wave_error(dx: f64, courant: f64, t_end: f64) -> f64 {
    let l = 1000.0;
    let a = wave_speed();
    let w = 0.6 * PI * a / (2.0 * l);
    let k = w / a;
    let amp = 0.1;
    let mut s = bare_solver(l, dx, 0.0, 0.0);
    let shape: Vec<f64> = s
        .grid()
        .x
        .iter()
        .map(|x| (k * (l - x)).cos() / (k * l).cos())
        .collect();
    let h_target = courant * s.stable_time_step();
    let steps = (t_end / h_target).ceil() as usize;
    let h = t_end / steps as f64;
    let u0 = vec![0.0; shape.len()];
    let v0: Vec<f64> = shape
        .iter()
        .map(|f| amp * w * (w * h / 2.0).cos() * f)
        .collect();
    s.set_state(&u0, &v0, 0.0);
    for n in 1..=steps {
        s.step(h, amp * (w * h * n as f64).sin()).unwrap();
    }
    let scale = amp * shape.iter().fold(0.0f64, |m, f| m.max(f.abs()));
    s.displacement()
        .iter()
        .zip(&shape)
        .map(|(u, f)| (u - amp * (w * t_end).sin() * f).abs())
        .fold(0.0, f64::max)
        / scale
}

#[test]
fn exact_standing_wave_and_second_order_convergence() {
    let t_end = 3.1;
    let errs: Vec<(f64, f64)> = [20.0, 10.0, 5.0]
        .iter()
        .map(|&dx| (dx, standing_wave_error(dx, 0.5, t_end)))
        .collect();
    for (dx, e) in &errs {
        println!("standing wave, dx = {dx} m (Courant 0.5): max relative error {e:.3e}");
    }
    let order1 = (errs[0].1 / errs[1].1).log2();
    let order2 = (errs[1].1 / errs[2].1).log2();
    println!("measured orders {order1:.3}, {order2:.3}");
    assert!(errs[2].1 < 1e-3, "finest error {}", errs[2].1);
    assert!(order1 > 1.8 && order2 > 1.8, "orders {order1} {order2}");
}

#[test]
fn undamped_free_vibration_conserves_the_discrete_energy() {
    let mut s = bare_solver(300.0, 5.0, 0.0, 0.0);
    let (u, v) = mode_shape_state(&s, 0.05);
    s.set_state(&u, &v, 0.0);
    let h = 0.9 * s.stable_time_step();
    s.step(h, 0.0).unwrap();
    let e0 = s.stored_energy();
    for _ in 0..20000 {
        s.step(h, 0.0).unwrap();
    }
    let drift = (s.stored_energy() - e0).abs() / e0;
    println!("undamped free vibration, 20000 steps: relative energy drift {drift:.2e}");
    assert!(drift < 1e-10, "{drift}");
}

/// Minimal complex arithmetic for the damped exact solution.
#[derive(Clone, Copy, Debug)]
struct C(f64, f64);
impl C {
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
    fn scale(self, s: f64) -> C {
        C(self.0 * s, self.1 * s)
    }
    fn cos(self) -> C {
        C(self.0.cos() * self.1.cosh(), -self.0.sin() * self.1.sinh())
    }
    fn sqrt(self) -> C {
        let r = (self.0 * self.0 + self.1 * self.1).sqrt();
        let re = ((r + self.0) / 2.0).sqrt();
        let im = ((r - self.0) / 2.0).sqrt().copysign(self.1);
        C(re, im)
    }
    fn expi(theta: f64) -> C {
        C(theta.cos(), theta.sin())
    }
}

/// Max error against the exact damped steady state `u = Re[U cos(k (L - x)) / cos(k L) e^{iwt}]`
/// with `k^2 = (w^2 - i c w) / a^2` (top `U cos(w t)`, free bottom), relative to its amplitude.
fn damped_wave_error(dx: f64, t_end: f64) -> f64 {
    let l = 1000.0;
    let a = wave_speed();
    let c = 2.0; // 1/s: a damping ratio of c / (2 w1) = 0.12 for the fundamental
    let w = 1.3 * PI * a / (2.0 * l); // between the first and second resonance
    let amp = 0.1;
    let k = C(w * w, -c * w).sqrt().scale(1.0 / a);
    let mut s = bare_solver(l, dx, c, 0.0);
    let shape: Vec<C> = s
        .grid()
        .x
        .iter()
        .map(|x| k.scale(l - x).cos().div(k.scale(l).cos()).scale(amp))
        .collect();
    let h_target = 0.5 * s.stable_time_step();
    let steps = (t_end / h_target).ceil() as usize;
    let h = t_end / steps as f64;
    let u0: Vec<f64> = shape.iter().map(|z| z.0).collect();
    let v0: Vec<f64> = shape
        .iter()
        .map(|z| z.mul(C(0.0, w)).mul(C::expi(-w * h / 2.0)).0)
        .collect();
    s.set_state(&u0, &v0, 0.0);
    for n in 1..=steps {
        s.step(h, amp * (w * h * n as f64).cos()).unwrap();
    }
    let e = C::expi(w * t_end);
    let scale = shape.iter().fold(0.0f64, |m, z| m.max(z.0.hypot(z.1)));
    s.displacement()
        .iter()
        .zip(&shape)
        .map(|(u, z)| (u - z.mul(e).0).abs())
        .fold(0.0, f64::max)
        / scale
}

#[test]
fn exact_damped_steady_state_and_its_convergence() {
    let t_end = 2.3;
    let errs: Vec<(f64, f64)> = [20.0, 10.0, 5.0]
        .iter()
        .map(|&dx| (dx, damped_wave_error(dx, t_end)))
        .collect();
    for (dx, e) in &errs {
        println!("damped standing wave (c = 2 1/s), dx = {dx} m: max relative error {e:.3e}");
    }
    let orders: Vec<f64> = errs.windows(2).map(|p| (p[0].1 / p[1].1).log2()).collect();
    println!("measured orders {orders:?}");
    assert!(errs[2].1 < 1e-3, "finest error {}", errs[2].1);
    assert!(orders.iter().all(|o| *o > 1.8), "orders {orders:?}");
}
