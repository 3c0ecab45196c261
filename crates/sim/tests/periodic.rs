//! Transverse cycles until the cycle repeats ([`PeriodicCriterion`]): the criterion stops the
//! warm-up, the recorded cycle is the one a fixed count would record, and an unreachable
//! tolerance is reported rather than hidden.

#![allow(clippy::unwrap_used)] // tests may unwrap

use std::path::PathBuf;

use rodwear_longitudinal::{run_to_periodic, CycleOptions, PeriodicCycle};
use rodwear_sim::{geometry_table, run_with, PeriodicCriterion, RunResult, SimOptions};
use rodwear_well::{load_well, Trajectory, Well};

fn setup() -> (Well, Trajectory, PeriodicCycle) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../batch/tests/wells/short-build");
    let well = load_well(&dir).unwrap();
    let trajectory = Trajectory::from_survey(&well.survey).unwrap();
    let cycle = run_to_periodic(&well, &trajectory, &CycleOptions::from_well(&well)).unwrap();
    (well, trajectory, cycle)
}

fn run(setup: &(Well, Trajectory, PeriodicCycle), opts: &SimOptions) -> RunResult {
    let (well, trajectory, cycle) = setup;
    let geometry = geometry_table(well, trajectory).unwrap();
    run_with(well, opts, geometry, cycle, &mut |_| {}).unwrap()
}

fn mean_forces(r: &RunResult) -> Vec<f64> {
    r.node_stats.iter().map(|s| s.mean_force_n_per_m).collect()
}

#[test]
fn until_periodic_records_the_cycle_a_fixed_count_records() {
    let s = setup();
    let criterion = PeriodicCriterion {
        tolerance: 0.02,
        max_cycles: 12,
    };
    let periodic = run(
        &s,
        &SimOptions {
            until_periodic: Some(criterion),
            wear: false,
            map_samples_per_cycle: 20,
            ..SimOptions::default()
        },
    );
    let state = periodic.periodic;
    println!(
        "repeated after {} cycles (last change {:?}, tolerance {})",
        periodic.cycles, state.last_change, criterion.tolerance
    );
    assert!(state.required && state.reached, "{state:?}");
    assert!(periodic.cycles >= 3 && periodic.cycles <= criterion.max_cycles);
    let change = state.last_change.unwrap();
    assert!(change < criterion.tolerance);

    // The same number of cycles as a fixed count: the same recorded cycle, to the bit.
    let fixed = run(
        &s,
        &SimOptions {
            cycles: periodic.cycles,
            wear: false,
            map_samples_per_cycle: 20,
            ..SimOptions::default()
        },
    );
    assert!(!fixed.periodic.required);
    assert_eq!(fixed.cycles, periodic.cycles);
    assert_eq!(mean_forces(&fixed), mean_forces(&periodic));

    // The recorded cycle continues the repeat: its mean forces differ from the cycle before
    // by about the last measured change, not by the start-up transient.
    let before = run(
        &s,
        &SimOptions {
            cycles: periodic.cycles - 1,
            wear: false,
            map_samples_per_cycle: 20,
            ..SimOptions::default()
        },
    );
    let (a, b) = (mean_forces(&periodic), mean_forces(&before));
    let diff: f64 = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).sum();
    let norm: f64 = a.iter().map(|x| x.abs()).sum();
    println!(
        "recorded cycle vs the one before: relative change {:.3e}",
        diff / norm
    );
    assert!(diff / norm < 2.0 * criterion.tolerance);
}

#[test]
fn an_unreachable_tolerance_runs_max_cycles_and_says_so() {
    let s = setup();
    let r = run(
        &s,
        &SimOptions {
            until_periodic: Some(PeriodicCriterion {
                tolerance: 1e-300,
                max_cycles: 3,
            }),
            wear: false,
            map_samples_per_cycle: 20,
            ..SimOptions::default()
        },
    );
    assert_eq!(r.cycles, 3);
    assert!(r.periodic.required && !r.periodic.reached);
    assert!(r.periodic.last_change.is_some_and(|c| c > 0.0));
}
