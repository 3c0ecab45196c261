//! Polished-rod motion: harmonic, conventional four-bar (against the closed-form extreme
//! beam angles of API 11E), measured (periodic spline), and their input errors.
#![allow(clippy::unwrap_used)] // tests may unwrap

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use rodwear_longitudinal::{LongitudinalError, PolishedRodMotion};
use rodwear_well::{ConventionalGeometry, PumpingUnit, UnitKind};

fn geometry() -> ConventionalGeometry {
    ConventionalGeometry {
        a: 3.0,
        c: 2.4,
        i: 2.4,
        p: 3.3,
        h: 6.0,
        g: 2.0,
        r: 0.9,
        clockwise: true,
    }
}

/// Stroke from the extreme beam angles, where crank and pitman are in line (|OE| = P +- R):
/// the angle at the saddle bearing between B->O and B->E by the law of cosines.
fn closed_form_stroke(g: &ConventionalGeometry) -> f64 {
    let k = (g.i * g.i + (g.h - g.g).powi(2)).sqrt();
    let beta = |d: f64| ((g.c * g.c + k * k - d * d) / (2.0 * g.c * k)).acos();
    g.a * (beta(g.p + g.r) - beta(g.p - g.r)).abs()
}

fn unit(kind: UnitKind, stroke: f64, speed: f64) -> PumpingUnit {
    PumpingUnit {
        kind,
        stroke,
        speed,
    }
}

fn sample(m: &PolishedRodMotion, n: usize) -> Vec<(f64, f64, f64)> {
    (0..=n)
        .map(|k| {
            let t = m.period() * k as f64 / n as f64;
            let (u, v) = m.at(t);
            (t, u, v)
        })
        .collect()
}

/// Max |v - du/dt (central difference)| relative to max |v|.
fn velocity_consistency(m: &PolishedRodMotion) -> f64 {
    let d = 1e-5;
    let mut worst: f64 = 0.0;
    let mut vmax: f64 = 0.0;
    for (t, _, v) in sample(m, 500) {
        let fd = (m.position(t + d) - m.position(t - d)) / (2.0 * d);
        worst = worst.max((fd - v).abs());
        vmax = vmax.max(v.abs());
    }
    worst / vmax
}

#[test]
fn harmonic_motion() {
    let m = PolishedRodMotion::new(&unit(UnitKind::Harmonic, 6.0, 0.1), Path::new("w")).unwrap();
    assert!(m.position(0.0).abs() < 1e-12);
    assert!((m.position(5.0) - 6.0).abs() < 1e-12);
    assert!((m.velocity(2.5) - 3.0 * 2.0 * PI * 0.1).abs() < 1e-12);
    let e = velocity_consistency(&m);
    println!("harmonic: velocity vs finite difference of position {e:.2e}");
    assert!(e < 1e-8);
}

#[test]
fn conventional_stroke_matches_the_closed_form_and_velocity_is_consistent() {
    let g = geometry();
    let expected = closed_form_stroke(&g);
    let m = PolishedRodMotion::new(
        &unit(UnitKind::Conventional(g.clone()), expected, 0.1),
        Path::new("w"),
    )
    .unwrap();
    let err = (m.stroke() - expected).abs() / expected;
    println!(
        "four-bar stroke {:.9} m, closed form {:.9} m, relative error {err:.2e}",
        m.stroke(),
        expected
    );
    assert!(err < 1e-9);
    let s = sample(&m, 4000);
    let (umin, umax) = s
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    assert!(
        m.position(0.0).abs() < 1e-12 && umin > -1e-9,
        "t = 0 is the top of the stroke"
    );
    assert!((umax - m.stroke()).abs() < 1e-6 * m.stroke());
    let e = velocity_consistency(&m);
    println!("four-bar: velocity vs finite difference of position {e:.2e}");
    assert!(e < 1e-6);
    // Not harmonic: the bottom of the stroke is not at T/2.
    let t_bottom = s
        .iter()
        .fold((0.0, f64::NEG_INFINITY), |b, p| {
            if p.1 > b.1 {
                (p.0, p.1)
            } else {
                b
            }
        })
        .0;
    println!("four-bar: bottom of the stroke at t = {t_bottom:.3} s of the 10 s period");
    assert!((t_bottom - 5.0).abs() > 0.05);
}

#[test]
fn reversing_the_crank_reverses_time() {
    let g = geometry();
    let s = closed_form_stroke(&g);
    let cw = PolishedRodMotion::new(
        &unit(UnitKind::Conventional(g.clone()), s, 0.1),
        Path::new("w"),
    )
    .unwrap();
    let ccw = PolishedRodMotion::new(
        &unit(
            UnitKind::Conventional(ConventionalGeometry {
                clockwise: false,
                ..g
            }),
            s,
            0.1,
        ),
        Path::new("w"),
    )
    .unwrap();
    let worst = (0..200)
        .map(|k| {
            let t = 0.05 * k as f64;
            (cw.position(t) - ccw.position(10.0 - t)).abs()
        })
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn a_small_crank_on_long_links_is_nearly_harmonic() {
    // Crank radius R << P, C: the beam angle is ~ linear in the crank pin's height, so the
    // motion tends to S/2 (1 - cos(omega t)) with an error O(R/P).
    let g = ConventionalGeometry {
        r: 0.05,
        ..geometry()
    };
    let s = closed_form_stroke(&g);
    let m = PolishedRodMotion::new(
        &unit(UnitKind::Conventional(g.clone()), s, 0.1),
        Path::new("w"),
    )
    .unwrap();
    let h =
        PolishedRodMotion::new(&unit(UnitKind::Harmonic, m.stroke(), 0.1), Path::new("w")).unwrap();
    let worst = (0..400)
        .map(|k| (m.position(0.025 * k as f64) - h.position(0.025 * k as f64)).abs())
        .fold(0.0, f64::max)
        / m.stroke();
    println!(
        "R/P = {:.3}: max deviation from harmonic {worst:.2e} of the stroke",
        g.r / g.p
    );
    assert!(worst < 2.0 * g.r / g.p);
}

#[test]
fn conventional_input_errors() {
    let bad = ConventionalGeometry {
        p: 0.5,
        ..geometry()
    };
    let e = PolishedRodMotion::new(
        &unit(UnitKind::Conventional(bad), 2.0, 0.1),
        Path::new("w.toml"),
    )
    .unwrap_err();
    println!("{e}");
    assert!(
        matches!(e, LongitudinalError::Input(_)) && e.to_string().contains("does not assemble")
    );
    let g = geometry();
    let s = closed_form_stroke(&g);
    let e = PolishedRodMotion::new(
        &unit(UnitKind::Conventional(g), 1.2 * s, 0.1),
        Path::new("w.toml"),
    )
    .unwrap_err();
    println!("{e}");
    assert!(e.to_string().contains("unit.stroke"));
}

fn measured(samples: Vec<(f64, f64)>) -> UnitKind {
    UnitKind::Measured {
        position_file: PathBuf::from("polished_rod.csv"),
        samples,
    }
}

#[test]
fn measured_motion_is_a_smooth_periodic_interpolation() {
    // One cycle of a harmonic motion sampled every 0.25 s, file clock starting at 100 s and
    // half a stroke in: the motion is shifted to start at the top.
    let (s, period) = (4.0, 8.0);
    let w = 2.0 * PI / period;
    let samples: Vec<(f64, f64)> = (0..=32)
        .map(|k| {
            let t = 100.0 + 0.25 * k as f64;
            (t, 0.5 * s * (1.0 - (w * (t - 100.0) + PI / 2.0).cos()))
        })
        .collect();
    let m =
        PolishedRodMotion::new(&unit(measured(samples), s, 1.0 / period), Path::new("w")).unwrap();
    let h =
        PolishedRodMotion::new(&unit(UnitKind::Harmonic, s, 1.0 / period), Path::new("w")).unwrap();
    let mut worst: f64 = 0.0;
    let mut worst_v: f64 = 0.0;
    for k in 0..1000 {
        let t = -3.0 + 0.0217 * k as f64;
        worst = worst.max((m.position(t) - h.position(t)).abs());
        worst_v = worst_v.max((m.velocity(t) - h.velocity(t)).abs());
    }
    println!("measured (32 samples/cycle) vs harmonic: position error {:.2e} of the stroke, velocity error {:.2e} m/s", worst / s, worst_v);
    // Cubic spline: (5/384) h^4 |u''''| = 5/384 * 0.25^4 * 2 * (pi/4)^4 = 3.8e-5 m.
    assert!(worst < 5e-5);
    assert!(velocity_consistency(&m) < 1e-6);
}

#[test]
fn measured_motion_input_errors() {
    let speed = 0.1;
    let one_row = vec![(0.0, 0.0)];
    let e =
        PolishedRodMotion::new(&unit(measured(one_row), 6.0, speed), Path::new("w")).unwrap_err();
    println!("{e}");
    assert!(e.to_string().contains("at least 4"));
    // A gap of 4 s in a 10 s period.
    let gappy = vec![
        (0.0, 0.0),
        (1.0, 0.5),
        (2.0, 3.0),
        (3.0, 6.0),
        (7.0, 3.0),
        (9.0, 0.5),
        (10.0, 0.0),
    ];
    let e = PolishedRodMotion::new(&unit(measured(gappy), 6.0, speed), Path::new("w")).unwrap_err();
    println!("{e}");
    assert!(e.to_string().contains("gap"));
    // Does not come back to its start.
    let open = vec![
        (0.0, 0.0),
        (2.0, 2.0),
        (4.0, 5.0),
        (5.0, 6.0),
        (6.0, 5.5),
        (8.0, 4.0),
        (10.0, 2.5),
    ];
    let e = PolishedRodMotion::new(&unit(measured(open), 6.0, speed), Path::new("w")).unwrap_err();
    println!("{e}");
    assert!(e.to_string().contains("does not repeat"));
    // Zero speed.
    let e =
        PolishedRodMotion::new(&unit(UnitKind::Harmonic, 6.0, 0.0), Path::new("w")).unwrap_err();
    println!("{e}");
    assert!(e.to_string().contains("unit.speed"));
}
