//! The bundled example wells load, and their smooth trajectories stay close to minimum curvature.

#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use rodwear_well::{load_well, Trajectory};

fn wells_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../wells")
}

fn bundled() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(wells_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("well.toml").exists())
        .collect();
    v.sort();
    v
}

#[test]
fn every_bundled_well_loads() {
    let wells = bundled();
    assert!(wells.len() >= 4, "{wells:?}");
    for w in wells {
        let well = load_well(&w).unwrap_or_else(|e| panic!("{e}"));
        assert!(well.rod_string_length() <= well.survey.stations.last().unwrap().md);
        assert!(!well.rods.is_empty());
    }
}

#[test]
fn smooth_trajectory_within_5_cm_of_minimum_curvature_at_every_station() {
    for w in bundled() {
        let well = load_well(&w).unwrap();
        let traj = Trajectory::from_survey(&well.survey).unwrap();
        let mc = traj.minimum_curvature_positions();
        let mut worst = (0.0f64, 0.0f64);
        for (st, p) in well.survey.stations.iter().zip(&mc) {
            let d = (traj.at(st.md).position - p).norm();
            if d > worst.0 {
                worst = (d, st.md);
            }
        }
        println!(
            "{}: max |smooth - minimum curvature| = {:.2} mm at MD {:.1} m",
            w.file_name().unwrap().to_string_lossy(),
            worst.0 * 1e3,
            worst.1
        );
        assert!(
            worst.0 < 0.05,
            "{}: {} m at {}",
            w.display(),
            worst.0,
            worst.1
        );
    }
}
