//! The seed's findings on its example well (physics.md section 4), on our reconstruction.
//! The vibration of the compressed bottom section is not asserted: our reconstruction's
//! compression is below the Euler load of one rod span (see reports/paper-comparison.md).

#![allow(clippy::unwrap_used)] // tests may unwrap

use std::path::PathBuf;

use rodwear_longitudinal::{run_to_periodic, CycleOptions};
use rodwear_sim::{geometry_table, run_with, ContactBody, SimOptions, TransverseModel};
use rodwear_well::{load_well, Trajectory};

#[test]
fn paper_example_shows_the_seeds_findings() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../wells/paper-example");
    let well = load_well(&dir).unwrap();
    let trajectory = Trajectory::from_survey(&well.survey).unwrap();
    let cycle = run_to_periodic(&well, &trajectory, &CycleOptions::from_well(&well)).unwrap();
    let run = |model| {
        let opts = SimOptions {
            model: Some(model),
            cycles: 2,
            wear: false,
            map_samples_per_cycle: 100,
            ..SimOptions::default()
        };
        run_with(
            &well,
            &opts,
            geometry_table(&well, &trajectory).unwrap(),
            &cycle,
            &mut |_| {},
        )
        .unwrap()
    };
    let r1 = run(TransverseModel::One);
    let r3 = run(TransverseModel::Three);
    let t1 = &r1.cycle_table;
    let t3 = &r3.cycle_table;
    println!(
        "model 1: mean {:.2} N/m, max {:.1} N/m at {:.1} m ({}); model 3: mean {:.2}, max {:.1} at {:.1} m",
        t1.mean_force_n_per_m,
        t1.max_force_n_per_m,
        t1.max_x_m,
        t1.max_body.as_str(),
        t3.mean_force_n_per_m,
        t3.max_force_n_per_m,
        t3.max_x_m
    );
    // Largest contact force in the first deviation section (the build from 350 m to 470 m
    // of the reconstruction), at a coupling.
    assert!((340.0..=480.0).contains(&t1.max_x_m), "{}", t1.max_x_m);
    assert_eq!(t1.max_body, ContactBody::Coupling);
    // Couplings carry far more than rod bodies.
    let mean_of = |body: ContactBody| {
        let v: Vec<f64> = r1
            .node_stats
            .iter()
            .filter(|s| s.body == body)
            .map(|s| s.mean_force_n_per_m)
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let (c, r) = (mean_of(ContactBody::Coupling), mean_of(ContactBody::Rod));
    println!(
        "coupling mean {c:.2} N/m, rod-body mean {r:.3} N/m, ratio {:.1}",
        c / r
    );
    assert!(c > 10.0 * r);
    // Model 3's maximum well below model 1's, means close.
    let ratio = t3.max_force_n_per_m / t1.max_force_n_per_m;
    let mean_diff = (t3.mean_force_n_per_m - t1.mean_force_n_per_m).abs() / t1.mean_force_n_per_m;
    println!(
        "model 3 / model 1 max {ratio:.3}; means differ by {:.1} %",
        100.0 * mean_diff
    );
    assert!(ratio < 0.6);
    assert!(mean_diff < 0.15);
}
