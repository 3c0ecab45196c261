//! A uniform, undamped vertical rod without fluid: the diagnostic against the exact
//! travelling-wave (d'Alembert) solution plus the static stretch under the rod's own weight.
//!
//! u(x, t) = phi(t + x/a) + psi(t - x/a) + u_st(x), F = E A u_x, u_st from
//! E A u_st'' = -w (w = m g), F(L) = P0. The surface card (u(0, t), F(0, t)) is built from it
//! analytically, the diagnostic marches down, and the pump card is compared with
//! (u(L, t), F(L, t)).
//!
//! Tolerance: the march is exact for d'Alembert waves on the characteristic grid dx = a dt;
//! what remains is second order in dt: the lumped top node (the force of the first segment
//! sits dx/2 below the clamp, O(dx^2) = O(a^2 dt^2) relative error of its load) and the
//! rounding of each taper to a whole number of segments (dx slightly below a dt, an
//! O(dt^2 (1 - r^2)) error). Halving dt must divide the error by about 4.
#![allow(clippy::unwrap_used)]

use std::f64::consts::PI;
use std::path::PathBuf;

use rodwear_card::{Diagnostic, DiagnosticOptions, SurfaceCard, TimePlacement};
use rodwear_longitudinal::AxialGeometryTable;
use rodwear_well::load_well;

const G: f64 = 9.80665;

struct Exact {
    a: f64,
    ea: f64,
    w: f64,
    l: f64,
    p0: f64,
    omega: f64,
}

impl Exact {
    // phi, psi and their derivatives.
    fn phi(&self, s: f64) -> (f64, f64) {
        let o = self.omega;
        (
            0.9 * (o * s).cos() + 0.15 * (2.0 * o * s).sin(),
            -0.9 * o * (o * s).sin() + 0.3 * o * (2.0 * o * s).cos(),
        )
    }
    fn psi(&self, s: f64) -> (f64, f64) {
        let o = self.omega;
        (
            0.6 * (o * s + 0.4).cos() + 0.05 * (3.0 * o * s).sin(),
            -0.6 * o * (o * s + 0.4).sin() + 0.15 * o * (3.0 * o * s).cos(),
        )
    }
    /// (u, F) at (x, t).
    fn at(&self, x: f64, t: f64) -> (f64, f64) {
        let (p, dp) = self.phi(t + x / self.a);
        let (q, dq) = self.psi(t - x / self.a);
        let f_top = self.p0 + self.w * self.l;
        let u_st = f_top * x / self.ea - self.w * x * x / (2.0 * self.ea);
        let f_st = self.p0 + self.w * (self.l - x);
        (p + q + u_st, self.ea / self.a * (dp - dq) + f_st)
    }
}

fn setup() -> (rodwear_well::Well, Exact, f64) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../wells/vertical");
    let mut well = load_well(&dir).unwrap();
    well.fluid.density = 0.0;
    well.fluid.damping = 0.0;
    well.longitudinal.friction_coefficient = 0.0;
    well.tubing.wellhead_pressure = 0.0;
    assert_eq!(well.rods.len(), 1, "wells/vertical is one taper");
    let r = &well.rods[0];
    let m = r.density * r.area() + r.coupling_extra_mass() / r.rod_length;
    let ea = r.elastic_modulus * r.area();
    let period = 1.0 / well.unit.speed;
    let exact = Exact {
        a: (ea / m).sqrt(),
        ea,
        w: m * G,
        l: r.length,
        p0: 12_000.0,
        omega: 2.0 * PI / period,
    };
    (well, exact, period)
}

/// Max pump-load error (N) and pump-displacement error (m) with `nt` time points.
fn errors(nt: usize) -> (f64, f64, f64) {
    let (well, ex, period) = setup();
    let n_card = 1000;
    let mut card = SurfaceCard {
        source: "exact.csv".into(),
        time: Vec::new(),
        period,
        position: Vec::new(),
        load: Vec::new(),
        lines: Vec::new(),
        placement: TimePlacement::FromFile,
    };
    let u0: Vec<(f64, f64)> = (0..n_card)
        .map(|k| {
            let t = period * k as f64 / n_card as f64;
            (t, ex.at(0.0, t).0)
        })
        .collect();
    // Card convention: position up from the bottom = max(u) - u.
    let umax = u0.iter().fold(f64::NEG_INFINITY, |m, p| m.max(p.1));
    let umin = u0.iter().fold(f64::INFINITY, |m, p| m.min(p.1));
    for (t, u) in &u0 {
        card.time.push(*t);
        card.position.push(umax - u);
        card.load.push(ex.at(0.0, *t).1);
        card.lines.push(0);
    }
    let geometry = AxialGeometryTable::vertical(ex.l + 20.0);
    let opts = DiagnosticOptions {
        time_samples: Some(nt),
        ..DiagnosticOptions::default()
    };
    let d = Diagnostic::with_geometry(&well, geometry, opts).unwrap();
    let out = d.run(&card).unwrap();
    assert_eq!(out.n_t(), nt);
    let last = out.x.len() - 1;
    assert!((out.x[last] - ex.l).abs() < 1e-9);
    let mut e_load: f64 = 0.0;
    let mut e_disp: f64 = 0.0;
    let mut amp: f64 = 0.0;
    for (n, &t) in out.times.iter().enumerate() {
        let (u, f) = ex.at(ex.l, t);
        e_load = e_load.max((out.pump_load[n] - f).abs());
        amp = amp.max((f - ex.p0).abs());
        // The diagnostic's u is measured from the top of the stroke (u(0) - min u(0)).
        let u_diag = out.displacement[last * nt + n] + umin;
        e_disp = e_disp.max((u_diag - u).abs());
    }
    (e_load, e_disp, amp)
}

#[test]
fn pump_card_matches_dalembert_with_second_order_convergence() {
    let (e1, d1, amp) = errors(1000);
    let (e2, d2, _) = errors(2000);
    let (e3, d3, _) = errors(4000);
    eprintln!("pump load error: {e1:.3} {e2:.3} {e3:.3} N (dynamic amplitude {amp:.0} N)");
    eprintln!("pump position error: {d1:.3e} {d2:.3e} {d3:.3e} m");
    let r12 = e1 / e2;
    let r23 = e2 / e3;
    eprintln!("load error ratios {r12:.2} {r23:.2}");
    // Second order: ratio 4 on halving dt (3..5.5 for the taper rounding's irregularity).
    assert!((3.0..5.5).contains(&r23), "order: ratio {r23}");
    assert!((3.0..5.5).contains(&r12), "order: ratio {r12}");
    // The leading term: the top node's load error ~ (dx/2)^2 |F_xx| ~ (a dt / 2)^2 m omega_max^2 amp / EA ...
    // bounded well below 1 % of the dynamic amplitude at 1000 points per period.
    assert!(e1 < 0.01 * amp, "error {e1} N vs amplitude {amp} N");
    assert!(d3 < 1e-4, "displacement error {d3} m");
}
