//! The trajectory against analytic curves: helix, circular arc, straight and planar wells;
//! frame orthonormality, the Bishop frame against Frenet, derivative consistency.

#![allow(clippy::unwrap_used, clippy::float_cmp)]

use std::f64::consts::PI;
use std::path::PathBuf;

use nalgebra::Vector3;
use rodwear_well::{load_well, Station, Survey, Trajectory, TrajectoryPoint};

fn survey(stations: Vec<(f64, f64, f64)>) -> Survey {
    Survey {
        path: PathBuf::from("test"),
        stations: stations
            .into_iter()
            .map(|(md, inc, azi)| Station {
                md,
                inclination: inc,
                azimuth: azi.rem_euclid(2.0 * PI),
            })
            .collect(),
    }
}

/// Every field of a point is finite.
fn finite(p: &TrajectoryPoint) -> bool {
    let v = [
        p.md,
        p.inclination,
        p.azimuth,
        p.k1,
        p.k2,
        p.dk1,
        p.dk2,
        p.d2k1,
        p.d2k2,
        p.curvature,
        p.torsion,
        p.dcurvature,
        p.d2curvature,
        p.dtorsion,
    ];
    v.iter().all(|x| x.is_finite())
        && [p.position, p.tangent, p.m1, p.m2]
            .iter()
            .all(|w| w.iter().all(|x| x.is_finite()))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Helix: constant inclination a, azimuth p = p' s. Stations every 2 m.
fn helix(a: f64, dp: f64, length: f64, step: f64) -> Trajectory {
    let n = (length / step).round() as usize;
    let st = (0..=n)
        .map(|i| {
            let s = i as f64 * step;
            (s, a, dp * s)
        })
        .collect();
    Trajectory::from_survey(&survey(st)).unwrap()
}

#[test]
fn helix_curvature_and_torsion_match_the_analytic_values() {
    // Erratum 1: with a' = 0, k = p' sin a and T = p' cos a. Checked away from the first and
    // last 10 m, where the one-sided derivative estimates of the end nodes act.
    let mut worst = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for &(a_deg, dp) in &[(30.0f64, 0.01), (60.0, 0.004), (120.0, 0.006), (5.0, 0.02)] {
        let a = a_deg.to_radians();
        let traj = helix(a, dp, 600.0, 2.0);
        let (k_ref, t_ref) = (dp * a.sin(), dp * a.cos());
        let mut s = 10.0;
        while s <= 590.0 {
            let p = traj.at(s);
            assert!(finite(&p));
            worst.0 = worst.0.max(rel(p.curvature, k_ref));
            worst.1 = worst.1.max(rel(p.torsion, t_ref));
            // k and T are constant.
            // k and T are constant: their change over one station interval (2 m) relative to them.
            worst.2 = worst
                .2
                .max(p.dcurvature.abs() * 2.0 / k_ref)
                .max(p.dtorsion.abs() * 2.0 / t_ref.abs());
            // Bishop curvature vector rotates at rate T: theta' = (k1 k2' - k2 k1') / k^2.
            let theta_rate = (p.k1 * p.dk2 - p.k2 * p.dk1) / (p.k1 * p.k1 + p.k2 * p.k2);
            worst.3 = worst.3.max(rel(theta_rate, t_ref));
            s += 0.37;
        }
    }
    println!(
        "helix: max rel error k {:.2e}, T {:.2e}; max change of k, T over a station interval {:.2e}; Bishop rotation rate vs T {:.2e}",
        worst.0, worst.1, worst.2, worst.3
    );
    assert!(worst.0 < 1e-6, "curvature {}", worst.0);
    assert!(worst.1 < 1e-6, "torsion {}", worst.1);
    assert!(worst.2 < 1e-5, "derivatives {}", worst.2);
    assert!(worst.3 < 1e-6, "Bishop rotation {}", worst.3);
}

#[test]
fn helix_bishop_angle_advances_by_the_integral_of_torsion() {
    // Finite rotation of (k1, k2) over 100 m against T * 100 m, independent of the derivative
    // identities used above.
    let a = 40f64.to_radians();
    let dp = 0.008;
    let traj = helix(a, dp, 600.0, 2.0);
    let t_ref = dp * a.cos();
    let mut theta_prev = {
        let p = traj.at(100.0);
        p.k2.atan2(p.k1)
    };
    let mut total = 0.0;
    let mut s = 100.0;
    while s < 200.0 - 1e-9 {
        s += 0.5;
        let p = traj.at(s);
        let th = p.k2.atan2(p.k1);
        let mut d = th - theta_prev;
        if d > PI {
            d -= 2.0 * PI;
        }
        if d < -PI {
            d += 2.0 * PI;
        }
        total += d;
        theta_prev = th;
    }
    let err = rel(total, t_ref * 100.0);
    println!(
        "helix: Bishop angle over 100 m {total:.9} rad vs T*L {:.9} rad, rel {err:.2e}",
        t_ref * 100.0
    );
    assert!(err < 1e-6, "{err}");
}

#[test]
fn helix_positions_match_the_analytic_helix() {
    let a = 30f64.to_radians();
    let dp = 0.01;
    let traj = helix(a, dp, 600.0, 2.0);
    let mut worst: f64 = 0.0;
    for i in 0..=600 {
        let s = i as f64;
        let exact = Vector3::new(
            a.sin() / dp * (dp * s).sin(),
            a.sin() / dp * (1.0 - (dp * s).cos()),
            a.cos() * s,
        );
        worst = worst.max((traj.at(s).position - exact).norm());
    }
    println!("helix: max position error {worst:.2e} m");
    assert!(worst < 1e-5, "{worst}");
}

#[test]
fn circular_build_matches_the_arc_for_minimum_curvature_and_the_smooth_curve() {
    // Vertical to 210 m (a station), then a constant build of 4 deg/30 m in the plane of
    // azimuth 30 deg, stations every 30 m: minimum curvature is exact on an arc.
    let rate = 4f64.to_radians() / 30.0;
    let azi = 30f64.to_radians();
    let st: Vec<(f64, f64, f64)> = (0..=30)
        .map(|i| {
            let s = i as f64 * 30.0;
            (s, ((s - 210.0).max(0.0) * rate).min(PI), azi)
        })
        .collect();
    let traj = Trajectory::from_survey(&survey(st.clone())).unwrap();
    let r = 1.0 / rate;
    let exact = |s: f64| {
        if s <= 210.0 {
            Vector3::new(0.0, 0.0, s)
        } else {
            let th = (s - 210.0) * rate;
            let h = r * (1.0 - th.cos());
            Vector3::new(h * azi.cos(), h * azi.sin(), 210.0 + r * th.sin())
        }
    };
    let mc = traj.minimum_curvature_positions();
    let mut worst_mc: f64 = 0.0;
    for (p, &(s, _, _)) in mc.iter().zip(&st) {
        worst_mc = worst_mc.max((p - exact(s)).norm());
        // Minimum curvature between stations also lies on the arc.
        if s + 13.0 < traj.total_md() {
            worst_mc = worst_mc.max((traj.minimum_curvature_at(s + 13.0) - exact(s + 13.0)).norm());
        }
        if s > 0.0 {
            let dls = traj.dogleg_severity(s);
            let expect = if s <= 210.0 { 0.0 } else { rate };
            assert!(
                (dls - expect).abs() < 1e-12,
                "dls at {s}: {dls} vs {expect}"
            );
        }
    }
    assert!(
        worst_mc < 1e-9,
        "minimum curvature off the arc by {worst_mc} m"
    );
    // The smooth curve: curvature equals the build rate well inside the arc, torsion 0.
    let mut worst_k: f64 = 0.0;
    for i in 0..1000 {
        let s = 260.0 + i as f64 * 0.6;
        let p = traj.at(s);
        worst_k = worst_k.max(rel(p.curvature, rate));
        assert!(p.torsion.abs() < 1e-9, "torsion {} at {s}", p.torsion);
    }
    println!(
        "arc: minimum-curvature error {worst_mc:.1e} m, smooth curvature rel error {worst_k:.1e}"
    );
    assert!(worst_k < 1e-6, "{worst_k}");
}

#[test]
fn straight_and_vertical_wells_have_zero_curvature_and_nothing_nan() {
    for (inc, azi) in [(0.0f64, 0.0f64), (40.0, 200.0), (90.0, 359.0)] {
        let (i, a) = (inc.to_radians(), azi.to_radians());
        let traj = Trajectory::from_survey(&survey(vec![
            (0.0, i, a),
            (100.0, i, a),
            (250.0, i, a),
            (700.0, i, a),
        ]))
        .unwrap();
        let t = Vector3::new(i.sin() * a.cos(), i.sin() * a.sin(), i.cos());
        for k in 0..=1400 {
            let s = k as f64 * 0.5;
            let p = traj.at(s);
            assert!(finite(&p), "NaN at {s}: {p:?}");
            assert!(p.curvature < 1e-14 && p.k1.abs() < 1e-14 && p.k2.abs() < 1e-14);
            assert!(p.dk1.abs() < 1e-14 && p.d2k1.abs() < 1e-14 && p.d2k2.abs() < 1e-14);
            assert_eq!(p.torsion, 0.0);
            assert_eq!(p.dtorsion, 0.0);
            assert!((p.position - t * s).norm() < 1e-9);
            assert!((p.tangent - t).norm() < 1e-14);
        }
        if inc == 0.0 {
            // Vertical top: m1 = north, m2 = east.
            let p = traj.at(123.4);
            assert!((p.m1 - Vector3::x()).norm() < 1e-14 && (p.m2 - Vector3::y()).norm() < 1e-14);
        }
    }
}

#[test]
fn planar_wells_have_zero_torsion() {
    // S-shaped in the vertical plane of azimuth 135 deg (crossing back to vertical), and a
    // horizontal well turning in the horizontal plane.
    let azi = 135f64.to_radians();
    let s_well: Vec<(f64, f64, f64)> = (0..=65)
        .map(|i| {
            let s = i as f64 * 30.0;
            let inc = if s < 300.0 {
                0.0
            } else if s < 600.0 {
                (s - 300.0) / 300.0 * 0.35
            } else if s < 1200.0 {
                0.35
            } else if s < 1500.0 {
                0.35 * (1500.0 - s) / 300.0
            } else {
                0.0
            };
            (s, inc, azi)
        })
        .collect();
    let turn: Vec<(f64, f64, f64)> = (0..=60)
        .map(|i| {
            let s = i as f64 * 20.0;
            (s, PI / 2.0, 0.3 + 0.002 * s + 1e-6 * s * s)
        })
        .collect();
    for st in [s_well, turn] {
        let traj = Trajectory::from_survey(&survey(st)).unwrap();
        let mut max_t: f64 = 0.0;
        let mut max_k: f64 = 0.0;
        let mut s = 0.0;
        while s <= traj.total_md() {
            let p = traj.at(s);
            assert!(finite(&p));
            max_t = max_t.max(p.torsion.abs());
            max_k = max_k.max(p.curvature);
            s += 0.25;
        }
        println!("planar: max |T| = {max_t:.2e} 1/m (max k {max_k:.2e} 1/m)");
        assert!(max_k > 1e-4);
        assert!(max_t < 1e-9, "{max_t}");
    }
}

/// Deterministic pseudo-random surveys (xorshift).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn random_survey(rng: &mut Rng) -> Survey {
    let n = 3 + (rng.next() * 60.0) as usize;
    let mut md = 0.0;
    let mut inc: f64 = if rng.next() < 0.3 {
        0.0
    } else {
        rng.next() * 1.2
    };
    let mut azi = rng.next() * 2.0 * PI;
    let mut st = vec![(md, inc, azi)];
    for _ in 1..n {
        let h = 1.0 + rng.next() * 60.0;
        md += h;
        if rng.next() < 0.2 {
            // straight interval
        } else {
            let rate = rng.next() * 0.006; // up to ~10 deg/30 m
            inc = (inc + (rng.next() - 0.4) * rate * h).clamp(0.0, 2.0);
            azi += (rng.next() - 0.5) * 3.0 * rate * h;
        }
        st.push((md, inc, azi));
    }
    survey(st)
}

fn bundled_trajectories() -> Vec<(String, Trajectory)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../wells");
    let mut v = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.join("well.toml").exists() {
            let w = load_well(&p).unwrap();
            v.push((w.name.clone(), Trajectory::from_survey(&w.survey).unwrap()));
        }
    }
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

#[test]
fn frames_are_orthonormal_and_consistent_everywhere() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut all = bundled_trajectories();
    for i in 0..40 {
        all.push((
            format!("random {i}"),
            Trajectory::from_survey(&random_survey(&mut rng)).unwrap(),
        ));
    }
    let mut worst: f64 = 0.0;
    for (name, traj) in &all {
        let mut s = traj.start_md();
        while s <= traj.total_md() {
            let p = traj.at(s);
            assert!(finite(&p), "{name}: NaN at {s}");
            let e = [
                (p.tangent.norm() - 1.0).abs(),
                (p.m1.norm() - 1.0).abs(),
                (p.m2.norm() - 1.0).abs(),
                p.m1.dot(&p.tangent).abs(),
                p.m2.dot(&p.tangent).abs(),
                p.m1.dot(&p.m2).abs(),
                (p.tangent.cross(&p.m1) - p.m2).norm(),
                // Bishop vs Frenet: k1^2 + k2^2 = k^2.
                ((p.k1 * p.k1 + p.k2 * p.k2).sqrt() - p.curvature).abs() / p.curvature.max(1e-6),
            ];
            let m = e.iter().cloned().fold(0.0, f64::max);
            worst = worst.max(m);
            assert!(m < 1e-12, "{name} at {s}: {e:?}");
            // Inclination and azimuth describe the tangent.
            let t = Vector3::new(
                p.inclination.sin() * p.azimuth.cos(),
                p.inclination.sin() * p.azimuth.sin(),
                p.inclination.cos(),
            );
            assert!((t - p.tangent).norm() < 1e-12 && (0.0..2.0 * PI).contains(&p.azimuth));
            s += 0.77;
        }
    }
    println!(
        "frames: worst orthonormality / Bishop-Frenet error {worst:.1e} over {} wells",
        all.len()
    );
}

/// Central difference of `f` at `s`.
fn fd(traj: &Trajectory, s: f64, h: f64, f: impl Fn(&TrajectoryPoint) -> f64) -> f64 {
    (f(&traj.at(s + h)) - f(&traj.at(s - h))) / (2.0 * h)
}

#[test]
fn derivatives_agree_with_finite_differences() {
    // At points inside the interpolation pieces (k'' jumps at nodes, so differences there
    // straddle the jump): position' = t, t' = k1 m1 + k2 m2, m1' is along t (rotation
    // minimising), k1' = dk1, dk1' = d2k1, k' = dcurvature, T' = dtorsion.
    let mut rng = Rng(12345);
    let mut all = bundled_trajectories();
    for i in 0..20 {
        all.push((
            format!("random {i}"),
            Trajectory::from_survey(&random_survey(&mut rng)).unwrap(),
        ));
    }
    let h = 1e-3;
    let mut worst = [0.0f64; 6];
    for (name, traj) in &all {
        let nodes: Vec<f64> = traj.node_md().to_vec();
        // Scale: the largest curvature of the well.
        let kmax = (0..=2000)
            .map(|i| {
                traj.at(traj.start_md() + i as f64 / 2000.0 * (traj.total_md() - traj.start_md()))
                    .curvature
            })
            .fold(1e-4, f64::max);
        for w in nodes.windows(2) {
            // Points inside the interpolation pieces, away from the nodes.
            let piece = w[1] - w[0];
            let sub = (piece / 5.0).ceil() as usize;
            for j in 0..sub {
                let s = w[0] + (j as f64 + 0.37) / sub as f64 * piece;
                let p = traj.at(s);
                let scale = kmax;
                let dpos = (traj.at(s + h).position - traj.at(s - h).position) / (2.0 * h);
                let dt = (traj.at(s + h).tangent - traj.at(s - h).tangent) / (2.0 * h);
                let dm1 = (traj.at(s + h).m1 - traj.at(s - h).m1) / (2.0 * h);
                let e = [
                    (dpos - p.tangent).norm(),
                    (dt - (p.m1 * p.k1 + p.m2 * p.k2)).norm() / scale,
                    dm1.dot(&p.m2).abs() / scale,
                    ((fd(traj, s, h, |q| q.k1) - p.dk1).abs()
                        + (fd(traj, s, h, |q| q.k2) - p.dk2).abs())
                        * piece
                        / scale,
                    ((fd(traj, s, h, |q| q.dk1) - p.d2k1).abs()
                        + (fd(traj, s, h, |q| q.dk2) - p.d2k2).abs())
                        * piece
                        * piece
                        / scale,
                    // |k| is not smooth where the curvature vector passes near zero.
                    if p.curvature > 0.05 * kmax {
                        (fd(traj, s, h, |q| q.curvature) - p.dcurvature).abs() * piece / scale
                    } else {
                        0.0
                    },
                ];
                for (a, b) in worst.iter_mut().zip(e) {
                    *a = a.max(b);
                }
                assert!(e.iter().all(|x| *x < 1e-5), "{name} at {s}: {e:?}");
            }
        }
    }
    println!("finite differences: worst relative mismatch (position, tangent, m1 twist, k1, dk1, k) {worst:?}");
}

#[test]
fn torsion_equals_the_corrected_formula_of_erratum_1() {
    // T = [sin a (a' p'' - a'' p') + cos a (p'^3 sin^2 a + 2 a'^2 p')] / k^2, with the angle
    // derivatives taken by finite differences of the smooth curve's inclination and azimuth,
    // on the 3-D wells (not vertical, so azimuth is defined).
    for (name, traj) in bundled_trajectories() {
        let mut checked = 0;
        let mut worst: f64 = 0.0;
        let mut worst_k: f64 = 0.0;
        let st = traj.node_md().to_vec();
        for w in st.windows(2) {
            // Points inside interpolation pieces (k'' jumps at nodes, so the differences stay
            // inside a piece).
            let sub = ((w[1] - w[0]) / 5.0).ceil() as usize;
            for j in 0..sub {
                let s = w[0] + (j as f64 + 0.5) / sub as f64 * (w[1] - w[0]);
                let p = traj.at(s);
                let h = 0.01;
                let (pm, pp) = (traj.at(s - h), traj.at(s + h));
                if p.inclination < 0.05
                    || p.curvature < 2e-4
                    || (pm.azimuth - pp.azimuth).abs() > 1.0
                {
                    continue;
                }
                let a = p.inclination;
                let (ap, am) = (pp.inclination, pm.inclination);
                let (zp, z0, zm) = (pp.azimuth, p.azimuth, pm.azimuth);
                let da = (ap - am) / (2.0 * h);
                let dda = (ap - 2.0 * a + am) / (h * h);
                let dz = (zp - zm) / (2.0 * h);
                let ddz = (zp - 2.0 * z0 + zm) / (h * h);
                let k2 = da * da + dz * dz * a.sin().powi(2);
                let t = (a.sin() * (da * ddz - dda * dz)
                    + a.cos() * (dz.powi(3) * a.sin().powi(2) + 2.0 * da * da * dz))
                    / k2;
                worst = worst.max((t - p.torsion).abs() / (p.torsion.abs() + 1e-3));
                worst_k = worst_k.max((k2.sqrt() - p.curvature).abs() / p.curvature);
                checked += 1;
            }
        }
        println!("{name}: erratum-1 torsion vs t.(t' x t'')/k^2: worst {worst:.1e}, k from angles {worst_k:.1e}, at {checked} points");
        assert!(worst_k < 1e-4, "{name}: {worst_k}");
        // The same finite differences give k to 2e-5 (checked above): T agrees to that accuracy.
        assert!(worst < 1e-4, "{name}: {worst}");
    }
}

#[test]
fn curvature_steps_are_rounded_off_without_overshoot() {
    // Vertical to 300 m, build 3 deg/30 m to 600 m, hold: 30 m stations. Minimum curvature
    // steps k from 0 to k_b at 300 m and back at 600 m; the smooth curve must ramp
    // monotonically within [0, k_b] (no ringing, no overshoot), with zero torsion.
    let kb = 3f64.to_radians() / 30.0;
    let st: Vec<(f64, f64, f64)> = (0..=40)
        .map(|i| {
            let s = i as f64 * 30.0;
            (s, (s - 300.0).clamp(0.0, 300.0) * kb, 0.7)
        })
        .collect();
    let traj = Trajectory::from_survey(&survey(st)).unwrap();
    let l = rodwear_well::trajectory::BLEND_HALF_WIDTH;
    let mut prev = 0.0;
    let mut s = 250.0;
    while s <= 650.0 {
        let p = traj.at(s);
        // No overshoot beyond the accuracy of the arc itself (1e-5, below).
        assert!(
            p.curvature <= kb * (1.0 + 1e-5),
            "overshoot {} at {s}",
            p.curvature / kb
        );
        assert!(p.torsion.abs() < 1e-9);
        if s <= 450.0 {
            assert!(p.curvature >= prev - 1e-6 * kb, "not monotone at {s}");
        } else {
            assert!(p.curvature <= prev + 1e-6 * kb, "not monotone at {s}");
        }
        if (s - 300.0).abs() >= l && (s - 600.0).abs() >= l {
            // Outside the blends: the line, or the arc interpolated from its stations (5-point
            // derivative estimates, relative error of order (k h)^4 = 7e-6 at 30 m).
            let expect = if (300.0..=600.0).contains(&s) {
                kb
            } else {
                0.0
            };
            assert!(
                (p.curvature - expect).abs() < 1e-5 * kb,
                "{s}: {} vs {expect}",
                p.curvature
            );
        }
        prev = p.curvature;
        s += 0.1;
    }
    // At the station the tangent leaves the measured one by 0.1875 L dk (the blend's shift).
    let inc = traj.at(300.0).inclination;
    assert!((inc - 0.1875 * l * kb).abs() < 1e-5 * inc, "{inc}");
    println!(
        "kick-off blend: tangent shift at the station {:.4} deg (survey resolution ~0.1 deg), position change {:.2} mm",
        inc.to_degrees(),
        (traj.at(1200.0).position - traj.minimum_curvature_positions()[40]).norm() * 1e3
    );
}

#[test]
fn smooth_curve_is_closer_than_minimum_curvature_to_a_smooth_3d_well() {
    // The 3d-build-turn design (inclination and azimuth linear in MD by sections) surveyed at
    // 30 m: positions at the stations against the exact curve, integrated finely (Simpson).
    let inc = |s: f64| ((s - 300.0) / 450.0 * 45.0).clamp(0.0, 45.0).to_radians();
    let azi = |s: f64| (330.0 + ((s - 450.0) / 750.0).clamp(0.0, 1.0) * 90.0).to_radians();
    let tan = |s: f64| {
        Vector3::new(
            inc(s).sin() * azi(s).cos(),
            inc(s).sin() * azi(s).sin(),
            inc(s).cos(),
        )
    };
    let st: Vec<(f64, f64, f64)> = (0..=54)
        .map(|i| (i as f64 * 30.0, inc(i as f64 * 30.0), azi(i as f64 * 30.0)))
        .collect();
    let traj = Trajectory::from_survey(&survey(st.clone())).unwrap();
    let mc = traj.minimum_curvature_positions();
    let mut exact = Vector3::zeros();
    let (mut worst_smooth, mut worst_mc): (f64, f64) = (0.0, 0.0);
    for (i, &(s, _, _)) in st.iter().enumerate() {
        if i > 0 {
            let a = s - 30.0;
            let n = 3000;
            let h = 30.0 / n as f64;
            let mut acc = tan(a) + tan(s);
            for k in 1..n {
                acc += tan(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
            }
            exact += acc * (h / 3.0);
        }
        worst_smooth = worst_smooth.max((traj.at(s).position - exact).norm());
        worst_mc = worst_mc.max((mc[i] - exact).norm());
    }
    println!(
        "smooth 3-D well at 30 m stations: max position error smooth {:.1} mm, minimum curvature {:.1} mm",
        worst_smooth * 1e3,
        worst_mc * 1e3
    );
    assert!(worst_smooth < 0.02, "{worst_smooth}");
    assert!(worst_smooth < worst_mc / 3.0);
}
