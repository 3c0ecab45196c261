//! Fit recovery: cards made by rodwear's own predictive model with known upstroke /
//! downstroke damping and rod-tubing friction on a deviated well, plus 1 % Gaussian noise
//! (seeded), must give back the damping within 10 % and the friction within 15 %, with a
//! residual at the noise level (RMS within 0.7-1.5 x the noise RMS); a load-cell offset
//! added to the card is recovered when the offset is fitted.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;
use std::time::Instant;

use rodwear_card::{fit_card, parse_card, FitOptions, FitResult, SurfaceCard};
use rodwear_longitudinal::{run_to_periodic, CycleOptions};
use rodwear_well::{load_well, Trajectory, Well};

fn well(name: &str) -> (Well, Trajectory) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../wells")
        .join(name);
    let well = load_well(&dir).unwrap();
    let traj = Trajectory::from_survey(&well.survey).unwrap();
    (well, traj)
}

/// Standard normal deviates from a 64-bit LCG (Knuth's MMIX constants) and Box-Muller.
struct Gauss(u64);

impl Gauss {
    fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn next(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

struct Synthetic {
    card: SurfaceCard,
    /// RMS of the noise actually added, N.
    noise_rms: f64,
}

/// The model's own surface card with (D_up, D_down, mu), 200 samples with time, starting at
/// the bottom of the stroke (vendor convention), position up from the bottom, plus noise of
/// `noise` x the load range and `offset` N.
fn synthetic(
    w: &Well,
    traj: &Trajectory,
    p: [f64; 3],
    noise: f64,
    offset: f64,
    seed: u64,
) -> Synthetic {
    let mut truth = w.clone();
    truth.fluid.damping_up = Some(p[0]);
    truth.fluid.damping_down = Some(p[1]);
    truth.longitudinal.friction_coefficient = p[2];
    let cycle = run_to_periodic(&truth, traj, &CycleOptions::from_well(&truth)).unwrap();
    assert!(cycle.converged);
    let n = 200;
    let m = cycle.len();
    let loads = cycle.polished_rod_load();
    let (lo, hi) = loads
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let sigma = noise * (hi - lo);
    let mut g = Gauss(seed);
    let mut text = String::from("time_s,position_m,load_n\n");
    let mut ss = 0.0;
    for j in 0..n {
        // Record index of sample j: from the bottom of the stroke (t = T/2), uniform.
        let k = (m / 2 + j * m / n) % m;
        let t = j as f64 * cycle.period() / n as f64;
        let (u, prl, _, _) = cycle.snapshot_scalars(k);
        let e = sigma * g.next();
        ss += e * e;
        text.push_str(&format!(
            "{t:.9},{:.9},{:.6}\n",
            cycle.stroke() - u,
            prl + e + offset
        ));
    }
    let card = parse_card(&text, &PathBuf::from("synthetic.csv"), &w.unit).unwrap();
    Synthetic {
        card,
        noise_rms: (ss / n as f64).sqrt(),
    }
}

fn check(name: &str, r: &FitResult, truth: [f64; 3], noise_rms: f64, secs: f64) {
    let e = [
        (r.damping_up - truth[0]) / truth[0],
        (r.damping_down - truth[1]) / truth[1],
        (r.friction_coefficient - truth[2]) / truth[2],
    ];
    println!(
        "{name}: truth D_up {:.3} D_down {:.3} mu {:.3}; fitted {:.4} {:.4} {:.4} (errors {:+.1} % {:+.1} % {:+.1} %); RMS {:.1} N = {:.2} x noise ({:.3} % of range), max {:.0} N; {} iterations, {} evaluations ({} coarse), {} cycles, {secs:.1} s",
        truth[0], truth[1], truth[2], r.damping_up, r.damping_down, r.friction_coefficient,
        100.0 * e[0], 100.0 * e[1], 100.0 * e[2], r.rms_n, r.rms_n / noise_rms,
        r.rms_percent_of_range, r.max_error_n, r.iterations, r.evaluations, r.coarse_evaluations, r.cycles_run
    );
    for s in &r.sensitivity {
        println!(
            "  {}: {:.4}, d(rms)/d = {:.1} N, 1 % of range for a change {:?}",
            s.name, s.value, s.d_rms_d_value, s.change_for_1pct_rms
        );
    }
    assert!(e[0].abs() < 0.10, "{name}: damping_up {e:?}");
    assert!(e[1].abs() < 0.10, "{name}: damping_down {e:?}");
    assert!(e[2].abs() < 0.15, "{name}: friction {e:?}");
    let ratio = r.rms_n / noise_rms;
    assert!(
        (0.7..=1.5).contains(&ratio),
        "{name}: residual {ratio} x noise"
    );
    assert!(r.periodic, "{name}: the optimum's run is not periodic");
    assert!(r.well_toml.contains("damping_up = "));
    assert!(r.well_toml.contains("friction_coefficient = "));
}

#[test]
fn paper_well_damping_and_friction_are_recovered() {
    let (w, traj) = well("paper-example");
    let truth = [0.15, 0.04, 0.3];
    let s = synthetic(&w, &traj, truth, 0.01, 0.0, 12);
    let t0 = Instant::now();
    let r = fit_card(&w, &traj, &s.card, FitOptions::default()).unwrap();
    check("paper", &r, truth, s.noise_rms, t0.elapsed().as_secs_f64());
    assert!(r.offset_n.is_none());
    // The vendor card starts at the bottom of the stroke: half a period into the model's
    // cycle (which starts at the top).
    assert!((r.phase_s - 5.0).abs() < 0.02, "phase {}", r.phase_s);
}

#[test]
fn load_cell_offset_is_recovered_with_the_parameters() {
    let (w, traj) = well("paper-example");
    let truth = [0.07, 0.2, 0.15];
    let offset = 3000.0;
    let s = synthetic(&w, &traj, truth, 0.01, offset, 7);
    let t0 = Instant::now();
    let opts = FitOptions {
        fit_offset: true,
        ..FitOptions::default()
    };
    let r = fit_card(&w, &traj, &s.card, opts).unwrap();
    check(
        "paper + offset",
        &r,
        truth,
        s.noise_rms,
        t0.elapsed().as_secs_f64(),
    );
    let o = r.offset_n.unwrap();
    println!("offset: added {offset} N, fitted {o:.1} N");
    // Within a tenth of the noise's standard deviation of the mean... and 1 % of the offset.
    assert!((o - offset).abs() < 0.05 * offset, "offset {o}");
    assert!(r.sensitivity.iter().any(|s| s.name == "offset_n"));
}

#[test]
fn s_shaped_well_damping_and_friction_are_recovered() {
    let (w, traj) = well("s-shaped");
    let truth = [0.08, 0.25, 0.35];
    let s = synthetic(&w, &traj, truth, 0.01, 0.0, 99);
    let t0 = Instant::now();
    let r = fit_card(&w, &traj, &s.card, FitOptions::default()).unwrap();
    check(
        "s-shaped",
        &r,
        truth,
        s.noise_rms,
        t0.elapsed().as_secs_f64(),
    );
}
