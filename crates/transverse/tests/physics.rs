//! Physics checks of the transverse model against analytic answers (docs/physics.md, section 8).
//! Each test prints its measured error.

#![allow(clippy::unwrap_used)] // tests may unwrap

use nalgebra::{DMatrix, SymmetricEigen};
use rodwear_transverse::{
    GeometrySample, GeometryTable, Mesh, NodalAxial, TransverseParams, TransverseSolver,
};
use rodwear_well::{ContactForceRule, TransverseModel};

const EI: f64 = 2.4e3; // 22 mm rod: pi d^4/64 * 210 GPa ~ 2.46e3
const RHO_A: f64 = 2.97;

fn params(model: TransverseModel, damping: f64) -> TransverseParams {
    TransverseParams {
        model,
        stroke: 0.0,
        damping,
        ..TransverseParams::default()
    }
}

fn solver(
    mesh: Mesh,
    geometry: GeometryTable,
    p: TransverseParams,
    force: f64,
) -> TransverseSolver {
    let n = mesh.len();
    let init = NodalAxial::uniform(n, 0.0, 0.0, force);
    TransverseSolver::new(mesh, geometry, p, &init).unwrap()
}

fn straight(len: f64) -> GeometryTable {
    GeometryTable::constant(len, GeometrySample::default())
}

/// Natural angular frequencies (ascending) of the free nodes of the discrete operator, from
/// the accelerations of unit displacements (the RHS actually integrated).
fn frequencies(s: &mut TransverseSolver) -> Vec<f64> {
    let n = s.mesh().len();
    let free: Vec<usize> = (1..n - 1).collect();
    let m = free.len();
    let mut a = DMatrix::<f64>::zeros(m, m);
    let zeros = vec![0.0; n];
    for (col, &j) in free.iter().enumerate() {
        let mut u = vec![0.0; n];
        u[j] = 1.0;
        s.set_state(&u, &zeros, &zeros, &zeros);
        let (au, _) = s.accelerations();
        for (row, &i) in free.iter().enumerate() {
            a[(row, col)] = -au[i];
        }
    }
    let sym = (&a + a.transpose()) * 0.5;
    let eig = SymmetricEigen::new(sym);
    let mut w: Vec<f64> = eig.eigenvalues.iter().map(|&l| l.max(0.0).sqrt()).collect();
    w.sort_by(f64::total_cmp);
    w
}

/// Clamped-clamped beam under tension T: 2 l1 l2 (1 - cosh(l1 L) cos(l2 L))
/// + (l1^2 - l2^2) sinh(l1 L) sin(l2 L) = 0, l1^2 - l2^2 = T/EI, l1 l2 = omega sqrt(rhoA/EI).
fn tensioned_frequency(len: f64, tension: f64) -> f64 {
    let g = |omega: f64| {
        let p = tension / EI;
        let q = omega * (RHO_A / EI).sqrt();
        let l1 = ((p + (p * p + 4.0 * q * q).sqrt()) / 2.0).sqrt();
        let l2 = q / l1;
        2.0 * l1 * l2 * (1.0 - (l1 * len).cosh() * (l2 * len).cos())
            + (l1 * l1 - l2 * l2) * (l1 * len).sinh() * (l2 * len).sin()
    };
    // The first sign change of g, scanning up from near zero, brackets omega_1.
    let mut a = 1e-3;
    while g(a) * g(a + 0.01) > 0.0 {
        a += 0.01;
        assert!(a < 1e4, "no root");
    }
    let mut b = a + 0.01;
    let ga = g(a);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if g(m) * ga > 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[test]
fn clamped_clamped_frequencies_with_and_without_tension() {
    let len: f64 = 10.0;
    let scale = (EI / (RHO_A * len.powi(4))).sqrt();
    let exact0 = [
        4.730_040_7_f64.powi(2) * scale,
        7.853_204_6_f64.powi(2) * scale,
    ];
    let mut errors = Vec::new();
    for &n in &[25usize, 50, 100, 200] {
        let mesh = Mesh::uniform(len, n, RHO_A, EI, 1e3, 0.0);
        let mut s = solver(mesh, straight(len), params(TransverseModel::Two, 0.0), 0.0);
        let w = frequencies(&mut s);
        let e1 = (w[0] - exact0[0]).abs() / exact0[0];
        let e2 = (w[1] - exact0[1]).abs() / exact0[1];
        println!("untensioned n = {n}: omega1 {:.5} (exact {:.5}, rel err {e1:.2e}), omega2 {:.5} (exact {:.5}, rel err {e2:.2e})", w[0], exact0[0], w[1], exact0[1]);
        errors.push(e1);
        if n == 200 {
            assert!(e1 < 1e-3 && e2 < 2e-3);
        }
    }
    // Second order in space: error ratio ~4 per halving.
    for k in 1..errors.len() {
        let order = (errors[k - 1] / errors[k]).log2();
        println!(
            "space convergence order (omega1) at n = {}: {order:.3}",
            25 << k
        );
        assert!((order - 2.0).abs() < 0.25, "order {order}");
    }
    // Tension raises the frequencies, as the exact tensioned-beam equation says.
    for &tension in &[1e3, 1e4] {
        let mesh = Mesh::uniform(len, 200, RHO_A, EI, 1e3, 0.0);
        let mut s = solver(
            mesh,
            straight(len),
            params(TransverseModel::Two, 0.0),
            tension,
        );
        let w = frequencies(&mut s);
        let string1 = std::f64::consts::PI / len * (tension / RHO_A).sqrt();
        let ex1 = tensioned_frequency(len, tension);
        assert!(ex1 > string1 && ex1 < exact0[0] + string1);
        let e = (w[0] - ex1).abs() / ex1;
        println!(
            "tension {tension} N: omega1 {:.5} exact {ex1:.5} (untensioned {:.5}) rel err {e:.2e}",
            w[0], exact0[0]
        );
        assert!(e < 2e-3, "{e}");
        assert!(w[0] > exact0[0] * 1.01);
    }
}

#[test]
fn buckling_above_the_euler_load_and_not_below() {
    let len: f64 = 10.0;
    let p_cr = 4.0 * std::f64::consts::PI.powi(2) * EI / (len * len);
    let mut growth = Vec::new();
    for &ratio in &[0.9, 1.1] {
        let n = 40;
        let mesh = Mesh::uniform(len, n, RHO_A, EI, 1e3, 0.0);
        let mut s = solver(
            mesh,
            straight(len),
            params(TransverseModel::Two, 0.0),
            -ratio * p_cr,
        );
        let x: Vec<f64> = s.mesh().nodes().iter().map(|p| p.x).collect();
        let amp = 1e-6;
        let u: Vec<f64> = x
            .iter()
            .map(|&x| amp * (1.0 - (2.0 * std::f64::consts::PI * x / len).cos()))
            .collect();
        let z = vec![0.0; x.len()];
        s.set_state(&u, &z, &z, &z);
        let dt = s.stable_time_step(0.0);
        let mut end = NodalAxial::uniform(x.len(), 0.0, 0.0, -ratio * p_cr);
        let mut peak: f64 = 0.0;
        let steps = (3.0 / dt).ceil() as usize;
        for k in 1..=steps {
            end.time = k as f64 * dt;
            s.step(&end).unwrap();
            peak = peak.max(s.u().iter().fold(0.0f64, |m, v| m.max(v.abs())));
        }
        let g = peak / (2.0 * amp);
        println!("P = {ratio} P_cr: largest |u| over 3 s / initial = {g:.3e}");
        growth.push(g);
    }
    assert!(growth[0] < 2.0, "bounded below the Euler load");
    assert!(growth[1] > 100.0, "grows above the Euler load");

    // The discrete critical load (lowest eigenvalue crossing zero) against 4 pi^2 EI / L^2.
    let n = 100;
    let lowest = |p: f64| {
        let mesh = Mesh::uniform(len, n, RHO_A, EI, 1e3, 0.0);
        let mut s = solver(mesh, straight(len), params(TransverseModel::Two, 0.0), -p);
        let freeidx: Vec<usize> = (1..n).collect();
        let m = freeidx.len();
        let mut a = DMatrix::<f64>::zeros(m, m);
        let z = vec![0.0; n + 1];
        for (c, &j) in freeidx.iter().enumerate() {
            let mut u = vec![0.0; n + 1];
            u[j] = 1.0;
            s.set_state(&u, &z, &z, &z);
            let (au, _) = s.accelerations();
            for (r, &i) in freeidx.iter().enumerate() {
                a[(r, c)] = -au[i];
            }
        }
        let sym = (&a + a.transpose()) * 0.5;
        SymmetricEigen::new(sym)
            .eigenvalues
            .iter()
            .fold(f64::INFINITY, |m, &v| m.min(v))
    };
    let (mut lo, mut hi) = (0.5 * p_cr, 1.5 * p_cr);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if lowest(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let err = (0.5 * (lo + hi) - p_cr).abs() / p_cr;
    println!(
        "discrete buckling load {:.3} N vs 4 pi^2 EI/L^2 = {p_cr:.3} N: rel err {err:.2e}",
        0.5 * (lo + hi)
    );
    assert!(err < 2e-3);
}

/// Run `s` under constant loading for `t_total`, time-averaging the contact force of the
/// nodes in [x0, x1] over the last `t_avg` seconds.
fn averaged_contact(
    s: &mut TransverseSolver,
    force: f64,
    t_total: f64,
    t_avg: f64,
    x0: f64,
    x1: f64,
) -> (f64, f64) {
    let n = s.mesh().len();
    let dt = s.stable_time_step(force.max(0.0));
    let steps = (t_total / dt).ceil() as usize;
    let mut end = NodalAxial::uniform(n, 0.0, 0.0, force);
    let idx: Vec<usize> = (0..n)
        .filter(|&i| (x0..=x1).contains(&s.mesh().nodes()[i].x))
        .collect();
    let mut sum = 0.0;
    let mut time = 0.0;
    let mut angle_sum = 0.0;
    let mut angle_count = 0.0;
    for k in 1..=steps {
        end.time = k as f64 * dt;
        s.step(&end).unwrap();
        if end.time > t_total - t_avg {
            let f = s.frame();
            let mean: f64 =
                idx.iter().map(|&i| f.force_per_length[i]).sum::<f64>() / idx.len() as f64;
            sum += mean * dt;
            time += dt;
            for &i in &idx {
                if f.in_contact[i] {
                    angle_sum += f.angle_from_high_side[i];
                    angle_count += 1.0;
                }
            }
        }
    }
    (
        sum / time,
        if angle_count > 0.0 {
            angle_sum / angle_count
        } else {
            f64::NAN
        },
    )
}

#[test]
fn static_contact_force_on_a_constant_curvature_arc_is_f_k() {
    let len = 60.0;
    let k = 0.003;
    let tension = 5e4;
    let geometry = GeometryTable::constant(
        len,
        GeometrySample {
            k1: k,
            ..Default::default()
        },
    );
    for model in [TransverseModel::One, TransverseModel::Two] {
        let mesh = Mesh::uniform(len, 120, RHO_A, EI, 0.02, 0.0);
        let mut s = solver(mesh, geometry.clone(), params(model, 30.0), tension);
        let (f, _) = averaged_contact(&mut s, tension, 4.0, 1.0, 20.0, 40.0);
        let exact = tension * k;
        let err = (f - exact).abs() / exact;
        println!(
            "{model:?}: arc contact force {f:.4} N/m vs F k = {exact:.4} N/m, rel err {err:.2e}"
        );
        assert!(err < 0.01, "{err}");
    }
}

#[test]
fn inclined_section_rests_on_the_low_side_with_the_buoyant_weight() {
    let len = 60.0;
    let a = 30_f64.to_radians();
    let area = std::f64::consts::PI * 0.022_f64.powi(2) / 4.0;
    let weight = (7800.0 - 900.0) * rodwear_transverse::GRAVITY * area;
    // m1 towards the low side: m1 . down = sin a.
    let geometry = GeometryTable::constant(
        len,
        GeometrySample {
            down1: a.sin(),
            ..Default::default()
        },
    );
    let exact = weight * a.sin();
    for rule in [ContactForceRule::Physical, ContactForceRule::Paper] {
        let mesh = Mesh::uniform(len, 120, RHO_A, EI, 0.02, weight);
        let mut p = params(TransverseModel::Two, 0.5);
        p.contact_rule = rule;
        let mut s = solver(mesh, geometry.clone(), p, 2e4);
        let (f, angle) = averaged_contact(&mut s, 2e4, 4.0, 2.0, 10.0, 50.0);
        let err = (f - exact).abs() / exact;
        println!("{rule:?}: time-averaged contact force {f:.4} N/m vs (rho - rho_l) g A sin a = {exact:.4} N/m (ratio {:.4}, rel err {err:.2e}); mean contact angle from high side {:.2} deg", f / exact, angle.to_degrees());
        match rule {
            ContactForceRule::Physical => {
                assert!(err < 0.01, "{err}");
                assert!((angle - std::f64::consts::PI).abs() < 1e-6, "low side");
            }
            // Eq. (30) double counts (erratum 7): about twice the load.
            ContactForceRule::Paper => assert!(f / exact > 1.5),
        }
    }
}

#[test]
fn a_node_striking_the_wall_rebounds_at_gamma_times_its_radial_speed() {
    let len: f64 = 10.0;
    let n = 20;
    let c = 0.01;
    // Almost no stiffness, so only the wall acts on the node.
    let mesh = Mesh::uniform(len, n, RHO_A, 1e-9, c, 0.0);
    let mut p = params(TransverseModel::Two, 0.0);
    p.restitution = 0.3;
    let mut s = solver(mesh, straight(len), p, 0.0);
    let i = 10;
    let (vr, vt) = (0.8, 0.5);
    let mut u = vec![0.0; n + 1];
    let mut vu = vec![0.0; n + 1];
    let mut vw = vec![0.0; n + 1];
    let z = vec![0.0; n + 1];
    u[i] = c - 1e-5;
    vu[i] = vr;
    vw[i] = vt;
    s.set_state(&u, &z, &vu, &vw);
    let dt = 1e-4;
    let mut end = NodalAxial::uniform(n + 1, 0.0, 0.0, 0.0);
    end.time = dt;
    s.step(&end).unwrap();
    // The node crossed the wall within the step: it is put back on it (eq. 24) ...
    let r = s.u()[i].hypot(s.w()[i]);
    assert!((r - c).abs() < 1e-12);
    let (e1, e2) = (s.u()[i] / r, s.w()[i] / r);
    let v_rad = s.velocity_u()[i] * e1 + s.velocity_w()[i] * e2;
    let v_tan = -s.velocity_u()[i] * e2 + s.velocity_w()[i] * e1;
    let vr_in = vr * e1 + vt * e2;
    let vt_in = -vr * e2 + vt * e1;
    let err_r = (v_rad + 0.3 * vr_in).abs() / (0.3 * vr_in);
    let err_t = (v_tan - vt_in).abs() / vt_in.abs();
    println!("rebound radial speed {v_rad:.6} m/s vs -gamma v_r = {:.6} (rel err {err_r:.2e}); circumferential {v_tan:.6} vs {vt_in:.6} kept (rel err {err_t:.2e})", -0.3 * vr_in);
    assert!(err_r < 1e-9 && err_t < 1e-9);
    // ... and its impulse m (1 + gamma) v_r comes out as force over t_s (eq. 28).
    let mass = s.mesh().nodes()[i].mass;
    let trib = s.mesh().nodes()[i].tributary_length;
    let mut impulse = s.frame().force_per_length[i] * trib * dt;
    let peak = s.frame().force_per_length[i];
    for k in 2..40 {
        end.time = k as f64 * dt;
        s.step(&end).unwrap();
        impulse += s.frame().force_per_length[i] * trib * dt;
    }
    let exact = mass * 1.3 * vr_in;
    let err_j = (impulse - exact).abs() / exact;
    let fs = RHO_A / 1e-3 * 1.3 * vr_in;
    let err_fs = (peak - fs).abs() / fs;
    println!("impulse {impulse:.6e} N s vs m (1 + gamma) v_r = {exact:.6e} (rel err {err_j:.2e}); force {peak:.3} N/m vs eq. (28) rhoA (1 + gamma) v / t_s = {fs:.3} (rel err {err_fs:.2e})");
    assert!(err_j < 1e-9 && err_fs < 1e-9);
}

fn smooth_state(x: &[f64], len: f64, amp: f64) -> (Vec<f64>, Vec<f64>) {
    let pi = std::f64::consts::PI;
    let u = x
        .iter()
        .map(|&x| {
            amp * ((2.0 * pi * x / len).sin().powi(2) + 0.3 * (3.0 * pi * x / len).sin().powi(2))
        })
        .collect();
    let w = x
        .iter()
        .map(|&x| -0.5 * amp * (pi * x / len).sin().powi(4))
        .collect();
    (u, w)
}

#[test]
fn discrete_energy_is_conserved_without_damping_and_contact() {
    let len = 20.0;
    let n = 80;
    let mesh = Mesh::uniform(len, n, RHO_A, EI, 1e3, 0.0);
    let tension = 2e4;
    let mut s = solver(
        mesh,
        straight(len),
        params(TransverseModel::Two, 0.0),
        tension,
    );
    let x: Vec<f64> = s.mesh().nodes().iter().map(|p| p.x).collect();
    let (u, w) = smooth_state(&x, len, 0.01);
    let z = vec![0.0; x.len()];
    s.set_state(&u, &w, &z, &z);
    let e0 = s.discrete_energy();
    // RK4 conserves energy only to its order, and dissipates the highest discrete modes near
    // the stability limit (|R(i omega dt)| < 1). The semi-discrete energy is exact: the drift
    // over a fixed time must vanish as dt^4 or faster.
    let dt0 = s.stable_time_step(tension);
    let t_total = 2000.0 * 0.25 * dt0;
    let mut drifts = Vec::new();
    for &div in &[4.0, 8.0, 16.0] {
        let mesh = Mesh::uniform(len, n, RHO_A, EI, 1e3, 0.0);
        let mut s = solver(
            mesh,
            straight(len),
            params(TransverseModel::Two, 0.0),
            tension,
        );
        s.set_state(&u, &w, &z, &z);
        let dt = dt0 / div;
        let steps = (t_total / dt).round() as usize;
        let mut end = NodalAxial::uniform(x.len(), 0.0, 0.0, tension);
        let mut worst: f64 = 0.0;
        let mut last = 0.0;
        for k in 1..=steps {
            end.time = k as f64 * dt;
            s.step(&end).unwrap();
            last = (s.discrete_energy() - e0) / e0;
            worst = worst.max(last.abs());
        }
        println!("energy over {t_total:.3} s at dt = limit/{div}: max rel drift {worst:.3e}, final {last:.3e}");
        drifts.push(worst);
    }
    for k in 1..drifts.len() {
        let order = (drifts[k - 1] / drifts[k]).log2();
        println!("energy drift order in dt: {order:.2}");
        assert!(order > 3.5);
    }
    let worst = drifts[2];

    assert!(worst < 1e-6);
}

#[test]
fn fourth_order_convergence_in_time() {
    let len = 20.0;
    let n = 40;
    let tension = 2e4;
    let t_end = 0.2;
    let run = |steps: usize| -> Vec<f64> {
        let mesh = Mesh::uniform(len, n, RHO_A, EI, 1e3, 0.0);
        let mut s = solver(
            mesh,
            straight(len),
            params(TransverseModel::Two, 0.5),
            tension,
        );
        let x: Vec<f64> = s.mesh().nodes().iter().map(|p| p.x).collect();
        let (u, w) = smooth_state(&x, len, 0.01);
        let z = vec![0.0; x.len()];
        s.set_state(&u, &w, &z, &z);
        let dt = t_end / steps as f64;
        let mut end = NodalAxial::uniform(x.len(), 0.0, 0.0, tension);
        for k in 1..=steps {
            end.time = k as f64 * dt;
            s.step(&end).unwrap();
        }
        s.u().to_vec()
    };
    let mesh = Mesh::uniform(len, n, RHO_A, EI, 1e3, 0.0);
    let probe = solver(
        mesh,
        straight(len),
        params(TransverseModel::Two, 0.5),
        tension,
    );
    let base = (t_end / probe.stable_time_step(tension)).ceil() as usize;
    let reference = run(base * 128);
    let err = |steps: usize| {
        run(steps)
            .iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    // From a quarter of the stability limit down (the asymptotic range of every mode).
    let errs: Vec<f64> = [4, 8, 16].iter().map(|&m| err(base * m)).collect();
    for k in 1..errs.len() {
        let order = (errs[k - 1] / errs[k]).log2();
        println!(
            "time convergence: err {:.3e} -> {:.3e}, order {order:.3}",
            errs[k - 1],
            errs[k]
        );
        assert!((order - 4.0).abs() < 0.3, "order {order}");
    }
}

/// Erratum 5: the Bishop-frame form F k1 - EI k1'' (and k2) equals the Frenet form
/// F k - EI (k'' - T^2 k) along n and -EI (T' k + 2 T k') along b, rotated, to discretisation
/// error: here on a helix (constant k, T) and on a planar curve of varying curvature.
#[test]
fn bishop_form_equals_the_frenet_form_on_a_helix_and_a_planar_curve() {
    let len = 100.0;
    let n = 400;
    let tension = 3e4;
    // Helix: k = 0.01 1/m, T = 0.05 1/m; the principal normal turns at rate T against the
    // Bishop frame: k1 = k cos(T s), k2 = k sin(T s).
    let (k, t) = (0.01, 0.05);
    let helix = GeometryTable::from_fn(0.0, len, 0.01, |s| GeometrySample {
        k1: k * (t * s).cos(),
        k2: k * (t * s).sin(),
        ..Default::default()
    })
    .unwrap();
    // Planar: k(s) = 0.01 sin(pi s / 50), T = 0: the Frenet form is F k - EI k''.
    let kp = |s: f64| 0.01 * (std::f64::consts::PI * s / 50.0).sin();
    let kpp = |s: f64| {
        -0.01 * (std::f64::consts::PI / 50.0).powi(2) * (std::f64::consts::PI * s / 50.0).sin()
    };
    let planar = GeometryTable::from_fn(0.0, len, 0.01, |s| GeometrySample {
        k1: kp(s),
        ..Default::default()
    })
    .unwrap();
    for (name, geometry) in [("helix", helix), ("planar", planar)] {
        let mesh = Mesh::uniform(len, n, RHO_A, EI, 1e3, 0.0);
        let mut s = solver(mesh, geometry, params(TransverseModel::One, 0.0), tension);
        let (au, aw) = s.accelerations();
        let mut worst: f64 = 0.0;
        let mut scale: f64 = 0.0;
        for i in 20..n - 20 {
            let x = s.mesh().nodes()[i].x;
            let (fn_, fb, phi) = if name == "helix" {
                // F k - EI (k'' - T^2 k) on n; -EI (T' k + 2 T k') = 0 on b.
                (tension * k + EI * t * t * k, 0.0, t * x)
            } else {
                (tension * kp(x) - EI * kpp(x), 0.0, 0.0)
            };
            let f1 = fn_ * phi.cos() - fb * phi.sin();
            let f2 = fn_ * phi.sin() + fb * phi.cos();
            let g1 = au[i] * RHO_A;
            let g2 = aw[i] * RHO_A;
            worst = worst.max((g1 - f1).abs().max((g2 - f2).abs()));
            scale = scale.max(f1.abs().max(f2.abs()));
        }
        println!("{name}: Bishop vs Frenet distributed force, max abs diff {worst:.3e} N/m of {scale:.3e} N/m (rel {:.2e})", worst / scale);
        assert!(worst / scale < 1e-3);
    }
}

/// Eq. (16): in model 1 the hole's geometry under rod point x is at s_w = x - (S - u_s), so
/// a bend fixed in the hole loads rod points shifted by the polished-rod displacement.
#[test]
fn model_1_geometry_follows_the_polished_rod() {
    let len = 100.0;
    let stroke = 6.0;
    // A smooth bend between MD 40 and 60 m.
    let bend = |md: f64| {
        if (40.0..=60.0).contains(&md) {
            0.004 * (std::f64::consts::PI * (md - 40.0) / 20.0).sin().powi(2)
        } else {
            0.0
        }
    };
    let geometry = GeometryTable::from_fn(0.0, len, 0.05, |md| GeometrySample {
        k1: bend(md),
        ..Default::default()
    })
    .unwrap();
    let centroid = |u_s: f64| {
        let mesh = Mesh::uniform(len, 200, RHO_A, EI, 0.02, 0.0);
        let n = mesh.len();
        let mut p = params(TransverseModel::One, 30.0);
        p.stroke = stroke;
        let init = NodalAxial::uniform(n, 0.0, u_s, 3e4);
        let mut s = TransverseSolver::new(mesh, geometry.clone(), p, &init).unwrap();
        let dt = s.stable_time_step(3e4);
        let mut end = init.clone();
        let (mut fx, mut f) = (0.0, 0.0);
        let steps = (3.0 / dt) as usize;
        for k in 1..=steps {
            end.time = k as f64 * dt;
            s.step(&end).unwrap();
            if k > steps / 2 {
                let fr = s.frame();
                for i in 0..n {
                    fx += fr.force_per_length[i] * fr.x[i];
                    f += fr.force_per_length[i];
                }
            }
        }
        fx / f
    };
    let (a, b) = (centroid(0.0), centroid(stroke));
    let shift = a - b;
    println!("contact-force centroid at u_s = 0: x = {a:.4} m; at u_s = S: x = {b:.4} m; shift {shift:.4} m vs S - u_s change {stroke} m");
    assert!((shift - stroke).abs() < 0.05);
    // And it sits under the bend: x = md + S - u_s.
    assert!((b - 50.0).abs() < 0.5 && (a - 56.0).abs() < 0.5);
}

#[test]
fn a_step_beyond_the_stability_limit_diverges_with_an_error_naming_node_and_time() {
    let len = 10.0;
    let mesh = Mesh::uniform(len, 40, RHO_A, EI, 0.02, 0.0);
    let mut s = solver(mesh, straight(len), params(TransverseModel::Two, 0.0), 1e4);
    let n = s.mesh().len();
    let x: Vec<f64> = s.mesh().nodes().iter().map(|p| p.x).collect();
    let (u, w) = smooth_state(&x, len, 1e-6);
    let z = vec![0.0; n];
    s.set_state(&u, &w, &z, &z);
    let dt = 3.0 * s.stable_time_step(1e4);
    let mut end = NodalAxial::uniform(n, 0.0, 0.0, 1e4);
    let mut result = Ok(());
    for k in 1..=10_000 {
        end.time = k as f64 * dt;
        result = s.step(&end);
        if result.is_err() {
            break;
        }
    }
    let err = result.expect_err("an unstable step must blow up");
    println!("{err}");
    match err {
        rodwear_transverse::TransverseError::Diverged {
            node, x_m, time_s, ..
        } => {
            assert!(node > 0 && node < n - 1);
            assert!((x_m - x[node]).abs() < 1e-12);
            assert!(time_s > 0.0);
        }
        other => panic!("unexpected {other}"),
    }
}

/// Non-uniform stencils at a taper change: a clamped-clamped stepped beam (two tapers, the
/// spacing halving at the step) against the exact transfer-matrix frequency.
#[test]
fn stepped_beam_frequency_with_non_uniform_spacing() {
    // The node at the step carries the length-weighted harmonic mean of EI, as
    // Mesh::build gives it.
    for (name, ei_ratio, ra_ratio, refine) in [
        ("uniform properties, spacing halving at 6 m", 1.0, 1.0, 2),
        (
            "EI x0.5 and rho A x0.7 at 6 m, uniform spacing",
            0.5,
            0.7,
            1,
        ),
        (
            "EI x0.5 and rho A x0.7 at 6 m, spacing halving",
            0.5,
            0.7,
            2,
        ),
    ] {
        let errs = stepped_beam(ei_ratio, ra_ratio, refine);
        for k in 1..errs.len() {
            let order = (errs[k - 1] / errs[k]).log2();
            println!(
                "{name}: rel err {:.2e} -> {:.2e}, order {order:.2}",
                errs[k - 1],
                errs[k]
            );
            assert!(order > 1.8, "{name}: order {order}");
        }
        assert!(errs[errs.len() - 1] < 2e-4);
    }
}

fn stepped_beam(ei_ratio: f64, ra_ratio: f64, refine: usize) -> Vec<f64> {
    use rodwear_transverse::TransverseNode;
    use rodwear_well::ContactBody;
    let (l1, l2) = (6.0, 4.0);
    let (ei1, ei2) = (EI, EI * ei_ratio);
    let (ra1, ra2) = (RHO_A, RHO_A * ra_ratio);
    // Exact: Krylov-function transfer matrices for state (w, w', EI w'', EI w''').
    let transfer = |ei: f64, ra: f64, l: f64, omega: f64, st: [f64; 4]| -> [f64; 4] {
        let b = (ra * omega * omega / ei).powf(0.25);
        let x = b * l;
        let (s, t, u, v) = (
            0.5 * (x.cosh() + x.cos()),
            0.5 * (x.sinh() + x.sin()),
            0.5 * (x.cosh() - x.cos()),
            0.5 * (x.sinh() - x.sin()),
        );
        let [w, wp, m, q] = st;
        [
            w * s + wp * t / b + m * u / (ei * b * b) + q * v / (ei * b * b * b),
            w * b * v + wp * s + m * t / (ei * b) + q * u / (ei * b * b),
            ei * (w * b * b * u + wp * b * v) + m * s + q * t / b,
            ei * (w * b * b * b * t + wp * b * b * u) + m * b * v + q * s,
        ]
    };
    let det = |omega: f64| {
        let a = transfer(
            ei2,
            ra2,
            l2,
            omega,
            transfer(ei1, ra1, l1, omega, [0.0, 0.0, 1.0, 0.0]),
        );
        let b = transfer(
            ei2,
            ra2,
            l2,
            omega,
            transfer(ei1, ra1, l1, omega, [0.0, 0.0, 0.0, 1.0]),
        );
        a[0] * b[1] - a[1] * b[0]
    };
    let mut lo = 0.5;
    while det(lo) * det(lo + 0.01) > 0.0 {
        lo += 0.01;
    }
    let mut hi = lo + 0.01;
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if det(mid) * det(lo) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let exact = 0.5 * (lo + hi);
    let mut errs = Vec::new();
    for &n1 in &[30usize, 60, 120] {
        let n2 = refine * n1 * 4 / 6; // `refine` times as many intervals per metre below
        let (h1, h2) = (l1 / n1 as f64, l2 / n2 as f64);
        let mut nodes = Vec::new();
        for i in 0..=n1 + n2 {
            let (x, trib, mass, ei) = if i < n1 {
                let trib = if i == 0 { h1 / 2.0 } else { h1 };
                (i as f64 * h1, trib, ra1 * trib, ei1)
            } else if i == n1 {
                (
                    l1,
                    0.5 * (h1 + h2),
                    0.5 * (ra1 * h1 + ra2 * h2),
                    (h1 + h2) / (h1 / ei1 + h2 / ei2),
                )
            } else {
                let trib = if i == n1 + n2 { h2 / 2.0 } else { h2 };
                (l1 + (i - n1) as f64 * h2, trib, ra2 * trib, ei2)
            };
            nodes.push(TransverseNode {
                x,
                body: ContactBody::Rod,
                radius: 0.011,
                clearance: 1e3,
                tributary_length: trib,
                body_length: trib,
                mass,
                buoyant_weight: 0.0,
                bending_stiffness: ei,
                taper: usize::from(i > n1),
                rod: 1,
                coupling: None,
                guide: None,
            });
        }
        let mesh = Mesh::from_nodes(nodes).unwrap();
        let mut s = solver(
            mesh,
            straight(l1 + l2),
            params(TransverseModel::Two, 0.0),
            0.0,
        );
        // Generalised eigenproblem K v = w^2 M v: symmetrise with M^(1/2).
        let n = s.mesh().len();
        let m: Vec<f64> = s.mesh().nodes().iter().map(|p| p.mass).collect();
        let free: Vec<usize> = (1..n - 1).collect();
        let mut a = DMatrix::<f64>::zeros(free.len(), free.len());
        let z = vec![0.0; n];
        for (c, &j) in free.iter().enumerate() {
            let mut u = vec![0.0; n];
            u[j] = 1.0;
            s.set_state(&u, &z, &z, &z);
            let (au, _) = s.accelerations();
            for (r, &i) in free.iter().enumerate() {
                // -accel = M^-1 K e_j ; M^(1/2) (M^-1 K) M^(-1/2)
                a[(r, c)] = -au[i] * m[i].sqrt() / m[j].sqrt();
            }
        }
        let sym = (&a + a.transpose()) * 0.5;
        let w1 = SymmetricEigen::new(sym)
            .eigenvalues
            .iter()
            .fold(f64::INFINITY, |acc, &l| acc.min(l))
            .sqrt();
        let e = (w1 - exact).abs() / exact;
        println!("stepped beam n1 = {n1}, n2 = {n2} (h {h1:.4} / {h2:.4} m): omega1 {w1:.5} vs exact {exact:.5} rad/s, rel err {e:.2e}");
        errs.push(e);
    }
    errs
}

/// The inclined section while pumping (model 1: the string slides 6 m through the wellhead
/// clamp at 0.1 Hz, tension swinging 10-30 kN): the time-averaged contact force of the nodes
/// that stay below the wellhead still balances the buoyant weight's normal component.
#[test]
fn inclined_section_balance_holds_while_pumping() {
    let len = 80.0;
    let a = 30_f64.to_radians();
    let area = std::f64::consts::PI * 0.022_f64.powi(2) / 4.0;
    let weight = (7800.0 - 900.0) * rodwear_transverse::GRAVITY * area;
    let geometry = GeometryTable::constant(
        len,
        GeometrySample {
            down1: a.sin(),
            ..Default::default()
        },
    );
    let mesh = Mesh::uniform(len, 160, RHO_A, EI, 0.02, weight);
    let n = mesh.len();
    let stroke = 6.0;
    let mut p = params(TransverseModel::One, 0.5);
    p.stroke = stroke;
    let period = 10.0;
    let axial = |t: f64| {
        let w = 2.0 * std::f64::consts::PI / period;
        let mut s = NodalAxial::uniform(
            n,
            t,
            0.5 * stroke * (1.0 - (w * t).cos()),
            2e4 - 1e4 * (w * t).cos(),
        );
        s.polished_rod_velocity = 0.5 * stroke * w * (w * t).sin();
        s.axial_velocity.fill(s.polished_rod_velocity);
        s
    };
    let mut s = TransverseSolver::new(mesh, geometry, p, &axial(0.0)).unwrap();
    let dt = s.stable_time_step(3e4);
    let idx: Vec<usize> = (0..n)
        .filter(|&i| (20.0..=60.0).contains(&s.mesh().nodes()[i].x))
        .collect();
    let (mut sum, mut time) = (0.0, 0.0);
    for k in 1..=2000 {
        let t = k as f64 * 0.01;
        let mut obs = |f: &rodwear_transverse::StepFrame<'_>| {
            if f.time > period {
                let mean: f64 =
                    idx.iter().map(|&i| f.force_per_length[i]).sum::<f64>() / idx.len() as f64;
                sum += mean * f.dt;
                time += f.dt;
            }
        };
        s.advance(&axial(t), dt, &mut obs).unwrap();
    }
    let f = sum / time;
    let exact = weight * a.sin();
    let err = (f - exact).abs() / exact;
    println!("pumping: time-averaged contact force {f:.4} N/m vs (rho - rho_l) g A sin a = {exact:.4} N/m, rel err {err:.2e}; impacts {}", s.impacts());
    assert!(err < 0.01, "{err}");
}
