//! Upstroke / downstroke damping (`fluid.damping_up`, `fluid.damping_down`) and the
//! surface-only periodic run the card fit uses.
#![allow(clippy::unwrap_used)]
#![deny(clippy::float_cmp)]

use std::path::PathBuf;

use rodwear_longitudinal::{
    run_model_to_periodic_mut, run_model_to_periodic_surface, run_to_periodic, CycleOptions,
    LongitudinalModel,
};
use rodwear_well::{load_well, Trajectory, Well};

fn well(name: &str) -> (Well, Trajectory) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../wells")
        .join(name);
    let well = load_well(&dir).unwrap();
    let traj = Trajectory::from_survey(&well.survey).unwrap();
    (well, traj)
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn equal_stroke_dampings_are_the_single_damping_bit_for_bit() {
    let (mut w, traj) = well("paper-example");
    let opts = CycleOptions::from_well(&w);
    assert!(w.fluid.damping_up.is_none() && w.fluid.damping_down.is_none());
    let plain = run_to_periodic(&w, &traj, &opts).unwrap();
    w.fluid.damping_up = Some(w.fluid.damping);
    w.fluid.damping_down = Some(w.fluid.damping);
    let split = run_to_periodic(&w, &traj, &opts).unwrap();
    assert_eq!(plain.cycles_run, split.cycles_run);
    assert_eq!(
        bits(plain.polished_rod_load()),
        bits(split.polished_rod_load())
    );
    assert_eq!(bits(plain.pump_load()), bits(split.pump_load()));
}

#[test]
fn upstroke_and_downstroke_damping_act_on_their_own_half_of_the_card() {
    let (mut w, traj) = well("paper-example");
    let opts = CycleOptions::from_well(&w);
    let base = run_to_periodic(&w, &traj, &opts).unwrap();
    w.fluid.damping_up = Some(0.3);
    let up = run_to_periodic(&w, &traj, &opts).unwrap();
    // The polished rod moves up in the second half of the cycle (t in (T/2, T)): more
    // upstroke damping raises the upstroke load there; the downstroke half changes less.
    let n = base.len();
    let rms = |a: &[f64], b: &[f64], r: std::ops::Range<usize>| {
        let m = r.len() as f64;
        (r.map(|k| (a[k] - b[k]).powi(2)).sum::<f64>() / m).sqrt()
    };
    let d_down = rms(base.polished_rod_load(), up.polished_rod_load(), 0..n / 2);
    let d_up = rms(base.polished_rod_load(), up.polished_rod_load(), n / 2..n);
    println!(
        "damping_up 0.05 -> 0.3: load change RMS downstroke {d_down:.0} N, upstroke {d_up:.0} N"
    );
    assert!(d_up > 2.0 * d_down, "{d_up} vs {d_down}");
    let mean_up_change: f64 = (n / 2 + n / 10..n - n / 10)
        .map(|k| up.polished_rod_load()[k] - base.polished_rod_load()[k])
        .sum::<f64>();
    assert!(
        mean_up_change > 0.0,
        "upstroke damping must raise the upstroke load"
    );
}

#[test]
fn surface_only_run_gives_the_full_runs_loads_and_warm_starts() {
    let (mut w, traj) = well("s-shaped");
    w.fluid.damping_up = Some(0.08);
    w.fluid.damping_down = Some(0.03);
    let opts = CycleOptions::from_well(&w);
    let mut full_model = LongitudinalModel::new(&w, &traj).unwrap();
    let full = run_model_to_periodic_mut(&mut full_model, &opts).unwrap();
    let mut model = LongitudinalModel::new(&w, &traj).unwrap();
    let surface = run_model_to_periodic_surface(&mut model, &opts).unwrap();
    assert_eq!(full.cycles_run, surface.cycles_run);
    assert_eq!(
        bits(full.polished_rod_load()),
        bits(&surface.polished_rod_load)
    );
    let pos: Vec<f64> = full.surface_card().iter().map(|p| p.0).collect();
    assert_eq!(bits(&pos), bits(&surface.polished_rod_position));
    // Warm start: the kept model is periodic already, so the next run converges in the
    // fewest cycles the criterion allows (two) and gives the same card within the tolerance.
    let again = run_model_to_periodic_surface(&mut model, &opts).unwrap();
    assert!(again.converged);
    assert_eq!(again.cycles_run, 2);
    let scale = surface
        .polished_rod_load
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    for (a, b) in again
        .polished_rod_load
        .iter()
        .zip(&surface.polished_rod_load)
    {
        assert!((a - b).abs() < 2.0 * opts.tolerance * scale);
    }
    // Changing the dissipation in place is what a fresh model with those values does.
    model.set_dissipation(0.05, 0.05, 0.1);
    let warm = run_model_to_periodic_surface(&mut model, &opts).unwrap();
    w.fluid.damping_up = Some(0.05);
    w.fluid.damping_down = Some(0.05);
    w.longitudinal.friction_coefficient = 0.1;
    let cold = run_to_periodic(&w, &traj, &opts).unwrap();
    assert!(warm.converged && cold.converged);
    assert!(warm.cycles_run <= cold.cycles_run);
    let worst = warm
        .polished_rod_load
        .iter()
        .zip(cold.polished_rod_load())
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    println!(
        "warm start: {} cycles (cold {}), largest difference {worst:.1} N",
        warm.cycles_run, cold.cycles_run
    );
    assert!(worst < 5.0 * opts.tolerance * scale, "{worst}");
}
