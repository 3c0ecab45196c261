//! The seed's findings on its example well (docs/physics.md, section 7; seed section 5), on our reconstruction:
//! the largest contact force in the first deviation section, couplings carrying far more than
//! rod bodies, model 3's maximum well below model 1's with close means, and the strongest
//! vibration in the compressed bottom section on the downstroke.

#![allow(clippy::unwrap_used)] // tests may unwrap

use std::path::PathBuf;

use rodwear_longitudinal::{run_to_periodic, CycleOptions};
use rodwear_sim::{geometry_table, run_with, ContactBody, SimOptions, Stroke, TransverseModel};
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

    // Strongest vibration in the compressed bottom section, on the downstroke (the seed's
    // 9 s): more than the same section on the upstroke, and more than the rest of the string
    // on either stroke. The reconstruction's plunger friction puts the bottom into
    // compression beyond one span's Euler load (wells/paper-example/README.md).
    let (top, bottom) = r1
        .compressed_bottom_section()
        .expect("the bottom of the paper well goes into compression");
    let v = |a: f64, b: f64, s: Stroke| r1.vibration(a, b, s).unwrap();
    let (cd, cu) = (v(top, bottom, Stroke::Down), v(top, bottom, Stroke::Up));
    let (rd, ru) = (v(0.0, top, Stroke::Down), v(0.0, top, Stroke::Up));
    println!(
        "vibration (rms distance from the axis): compressed section {top:.0}-{bottom:.0} m \
         {:.3} mm down / {:.3} mm up; rest {:.3} mm down / {:.3} mm up",
        1e3 * cd,
        1e3 * cu,
        1e3 * rd,
        1e3 * ru
    );
    assert!(cd > cu && cd > rd && cd > ru);
}
