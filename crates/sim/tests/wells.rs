//! The bundled wells run without NaN or blow-up for all three models over 3 cycles, and the
//! stepping driver (FMU path) agrees with itself after a reset.

#![allow(clippy::unwrap_used)] // tests may unwrap

use std::path::PathBuf;

use rodwear_longitudinal::{run_to_periodic, CycleOptions};
use rodwear_sim::{geometry_table, run_with, Drive, SimOptions, Simulation, TransverseModel};
use rodwear_well::{load_well, Trajectory};

fn well_dir(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../wells")
        .join(name)
}

fn three_models_three_cycles(name: &str) {
    let well = load_well(&well_dir(name)).unwrap();
    let trajectory = Trajectory::from_survey(&well.survey).unwrap();
    let cycle = run_to_periodic(&well, &trajectory, &CycleOptions::from_well(&well)).unwrap();
    for model in [
        TransverseModel::One,
        TransverseModel::Two,
        TransverseModel::Three,
    ] {
        let opts = SimOptions {
            model: Some(model),
            cycles: 3,
            wear: false,
            map_samples_per_cycle: 50,
            ..SimOptions::default()
        };
        let geometry = geometry_table(&well, &trajectory).unwrap();
        let r = run_with(&well, &opts, geometry, &cycle, &mut |_| {})
            .unwrap_or_else(|e| panic!("{name} model {}: {e}", model.number()));
        println!(
            "{name} model {}: {} nodes, dt {:.2e} s, mean {:.2} N/m, max {:.1} N/m at {:.1} m ({}), {:.2} s transverse",
            model.number(),
            r.nodes.len(),
            r.time_step_s,
            r.cycle_table.mean_force_n_per_m,
            r.cycle_table.max_force_n_per_m,
            r.cycle_table.max_x_m,
            r.cycle_table.max_body.as_str(),
            r.transverse_seconds
        );
        for (s, n) in r.node_stats.iter().zip(&r.nodes) {
            assert!(s.mean_force_n_per_m.is_finite() && s.max_force_n_per_m.is_finite());
            assert!(s.max_distance_m.is_finite());
            // Nobody leaves the tubing.
            assert!(s.max_distance_m <= n.clearance * (1.0 + 1e-9));
        }
        assert!(r.cycle_table.mean_force_n_per_m >= 0.0);
    }
}

#[test]
fn paper_example_runs_all_models() {
    three_models_three_cycles("paper-example");
}

#[test]
fn vertical_runs_all_models() {
    three_models_three_cycles("vertical");
}

#[test]
fn s_shaped_runs_all_models() {
    three_models_three_cycles("s-shaped");
}

#[test]
fn build_and_turn_runs_all_models() {
    three_models_three_cycles("3d-build-turn");
}

#[test]
fn stepping_driver_is_finite_and_repeats_after_reset() {
    let well = load_well(&well_dir("paper-example")).unwrap();
    let mut sim = Simulation::new(&well, &SimOptions::default()).unwrap();
    let mut first = Vec::new();
    for _ in 0..100 {
        sim.step(0.02, Drive::Internal).unwrap();
        first.push(sim.outputs());
    }
    let last = first.last().unwrap();
    println!(
        "after 2 s: polished-rod load {:.0} N, max contact {:.1} N/m at {:.1} m, {} couplings in contact",
        last.polished_rod_load_n, last.max_contact_force_n_per_m, last.max_contact_md_m, last.couplings_in_contact
    );
    assert!((last.time_s - 2.0).abs() < 1e-9);
    assert!(last.polished_rod_load_n.is_finite() && last.polished_rod_load_n > 0.0);
    assert!(last.couplings_in_contact > 0);
    sim.reset().unwrap();
    assert!(sim.time().abs() < 1e-15);
    for o in &first {
        sim.step(0.02, Drive::Internal).unwrap();
        assert_eq!(&sim.outputs(), o, "same outputs after reset");
    }
    // Driving the polished rod from outside with the unit's own motion gives the same run
    // to the longitudinal model's interpolation error.
    let mut ext = Simulation::new(&well, &SimOptions::default()).unwrap();
    let period = well.unit.period();
    for k in 1..=100 {
        let t = 0.02 * k as f64;
        let w = 2.0 * std::f64::consts::PI / period;
        let x = 0.5 * well.unit.stroke * (1.0 - (w * t).cos());
        let v = 0.5 * well.unit.stroke * w * (w * t).sin();
        ext.step(
            0.02,
            Drive::PolishedRod {
                position_m: x,
                speed_m_per_s: v,
            },
        )
        .unwrap();
    }
    let a = ext.outputs();
    let rel = (a.polished_rod_load_n - last.polished_rod_load_n).abs() / last.polished_rod_load_n;
    println!("external drive vs internal: polished-rod load rel diff {rel:.2e}");
    assert!(rel < 0.05);
}
