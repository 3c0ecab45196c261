//! One pumping cycle (10 s) of the paper example well at the default resolution (5 m grid,
//! Courant 0.9, snapshots every 5 ms). Run: `cargo bench -p rodwear-longitudinal --bench
//! cycle -- --warm-up-time 1 --measurement-time 3`.

use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use rodwear_longitudinal::{run_to_periodic, CycleOptions};
use rodwear_well::{load_well, Trajectory};

fn one_cycle(c: &mut Criterion) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../wells/paper-example");
    let well = load_well(&dir).expect("wells/paper-example");
    let traj = Trajectory::from_survey(&well.survey).expect("survey");
    let mut opts = CycleOptions::from_well(&well);
    opts.fixed_cycles = Some(1);
    let mut group = c.benchmark_group("longitudinal");
    group.sample_size(10);
    group.bench_function("paper_example_one_cycle", |b| {
        b.iter(|| run_to_periodic(&well, &traj, &opts).expect("cycle"))
    });
    group.finish();
}

criterion_group!(benches, one_cycle);
criterion_main!(benches);
