//! [`Simulation::step`] under variable steps: the models advance on their own grid, so the
//! caller's way of cutting time changes nothing but where it reads the outputs.

#![allow(clippy::unwrap_used)] // tests may unwrap

use rodwear_sim::{Drive, Outputs, SimOptions, Simulation, MAX_INTERNAL_STEPS_PER_STEP};
use rodwear_well::load_well;

/// One output of [`Outputs`].
type Field = fn(&Outputs) -> f64;

fn paper() -> Simulation {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../wells/paper-example");
    Simulation::new(&load_well(&dir).unwrap(), &SimOptions::default()).unwrap()
}

/// Outputs after each step of `steps` whose end is a whole number of milliseconds.
fn on_whole_ms(sim: &mut Simulation, steps: &[f64]) -> Vec<(i64, Outputs)> {
    let mut t = 0.0;
    let mut out = Vec::new();
    for &h in steps {
        sim.step(h, Drive::Internal).unwrap();
        t += h;
        let ms = (t * 1e3).round();
        if (t - ms * 1e-3).abs() < 1e-9 {
            out.push((ms as i64, sim.outputs_without_wear()));
        }
    }
    out
}

#[test]
fn any_cutting_of_time_gives_the_constant_step_outputs_at_shared_times() {
    let mut reference = paper();
    let h_grid = reference.internal_time_step();
    println!("internal step {h_grid:.3e} s");
    assert!(h_grid > 1e-4 && h_grid < 0.01, "{h_grid}");
    let span_ms = 3000;
    let ref_out = on_whole_ms(&mut reference, &vec![1e-3; span_ms]);
    // 7, 11, 1 ms; tiny steps (a hundredth of a millisecond); 0.4 s at once.
    let mut steps = Vec::new();
    let mut ms = 0;
    let pattern = [7, 11, 1, 23];
    let mut k = 0;
    while ms < span_ms - 400 {
        if k == 40 {
            steps.extend(std::iter::repeat_n(1e-5, 100));
            ms += 1;
        } else if k == 80 {
            steps.push(0.4);
            ms += 400;
        } else {
            let s = pattern[k % 4].min(span_ms - ms);
            steps.push(s as f64 * 1e-3);
            ms += s;
        }
        k += 1;
    }
    let mut cut = paper();
    let got = on_whole_ms(&mut cut, &steps);
    assert!(got.len() > 100);
    let range = |f: Field| {
        let v: Vec<f64> = ref_out.iter().map(|(_, o)| f(o)).collect();
        v.iter().copied().fold(f64::MIN, f64::max) - v.iter().copied().fold(f64::MAX, f64::min)
    };
    let fields: [(&str, Field); 4] = [
        ("polished-rod load", |o| o.polished_rod_load_n),
        ("pump load", |o| o.pump_load_n),
        ("position", |o| o.polished_rod_position_m),
        ("max contact force", |o| o.max_contact_force_n_per_m),
    ];
    for (name, f) in fields {
        let scale = range(f).max(1e-30);
        let worst = got
            .iter()
            .map(|(ms, o)| (f(o) - f(&ref_out[*ms as usize - 1].1)).abs())
            .fold(0.0, f64::max);
        println!(
            "{name}: max |diff| {worst:.3e} ({:.1e} of its range)",
            worst / scale
        );
        assert!(worst <= 1e-9 * scale, "{name}: {worst} of {scale}");
    }
}

#[test]
fn a_step_beyond_the_limit_is_refused_before_any_work() {
    let mut sim = paper();
    let h = sim.internal_time_step();
    let too_long = (MAX_INTERNAL_STEPS_PER_STEP as f64 + 10.0) * h;
    let before = sim.outputs_without_wear();
    let err = sim.step(too_long, Drive::Internal).unwrap_err().to_string();
    assert!(err.contains("at most") && err.contains("split it"), "{err}");
    assert_eq!(sim.time().to_bits(), 0.0_f64.to_bits());
    assert_eq!(sim.outputs_without_wear(), before);
    sim.step(1e9_f64.min(0.5), Drive::Internal).unwrap();
    assert!((sim.time() - 0.5).abs() < 1e-15);
}
