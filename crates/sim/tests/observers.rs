//! The recording phase of `run_with` is a set of step observers: every RK4 step of the
//! recorded cycle reaches them (the wear observer counts its frames), and the run without a
//! progress callback gives the same numbers as the one with it.

#![allow(clippy::unwrap_used)] // tests may unwrap

use std::path::PathBuf;

use rodwear_longitudinal::{run_to_periodic, CycleOptions};
use rodwear_sim::{geometry_table, run_with, SimOptions};
use rodwear_well::{load_well, Trajectory};

#[test]
fn every_step_of_the_recorded_cycle_reaches_the_observers() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../batch/tests/wells/short-build");
    let well = load_well(&dir).unwrap();
    let trajectory = Trajectory::from_survey(&well.survey).unwrap();
    let cycle = run_to_periodic(&well, &trajectory, &CycleOptions::from_well(&well)).unwrap();
    let opts = SimOptions {
        map_samples_per_cycle: 50,
        ..SimOptions::default()
    };
    let mut reports = 0usize;
    let geometry = geometry_table(&well, &trajectory).unwrap();
    let r = run_with(&well, &opts, geometry, &cycle, &mut |_| reports += 1).unwrap();
    assert!(reports > 0);

    // Whole number of steps per cycle, each seen once by the wear observer.
    let steps = r.period_s / r.time_step_s;
    assert!((steps - steps.round()).abs() < 1e-6, "{steps}");
    let wear = r.wear.as_ref().unwrap();
    assert_eq!(wear.steps, steps.round() as u64);
    assert!((wear.simulated_time - r.period_s).abs() < 1e-9);

    // The contact map took its samples, the side loads saw contact where the nodes did.
    assert_eq!(r.contact_map.times_s.len(), 50);
    let touching = r.node_stats.iter().any(|s| s.contact_fraction > 0.0);
    let loaded = r
        .coupling_side_loads
        .iter()
        .chain(&r.rod_side_loads)
        .any(|s| s.contact_fraction > 0.0);
    assert_eq!(touching, loaded);

    // The same run without progress reports: the same numbers, to the bit.
    let geometry = geometry_table(&well, &trajectory).unwrap();
    let quiet = run_with(&well, &opts, geometry, &cycle, &mut |_| {}).unwrap();
    let bits = |r: &rodwear_sim::RunResult| -> Vec<u64> {
        r.node_stats
            .iter()
            .flat_map(|s| [s.mean_force_n_per_m, s.max_force_n_per_m, s.contact_work_j])
            .chain(r.rod_side_loads.iter().map(|s| s.max_n))
            .map(f64::to_bits)
            .collect()
    };
    assert_eq!(bits(&r), bits(&quiet));
}
