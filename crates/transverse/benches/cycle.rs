//! One 10-s pumping cycle of model 1 on the paper-example well at 0.5 m nodes (2611 nodes),
//! played back from the longitudinal model's periodic cycle (computed once, outside the
//! measurement). Target: <= 0.5 s on one core (20x real time).
//!
//! `cargo bench -p rodwear-transverse --bench cycle -- --warm-up-time 1 --measurement-time 5`

use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use rodwear_longitudinal::{run_to_periodic, CycleOptions};
use rodwear_transverse::{GeometryTable, Mesh, NodalAxial, TransverseParams, TransverseSolver};
use rodwear_well::{load_well, Trajectory, TransverseModel};

fn peak_memory_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse().ok())
}

fn bench(c: &mut Criterion) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../wells/paper-example");
    let well = load_well(&dir).expect("paper-example well");
    let trajectory = Trajectory::from_survey(&well.survey).expect("trajectory");
    let cycle =
        run_to_periodic(&well, &trajectory, &CycleOptions::from_well(&well)).expect("cycle");
    let mesh = Mesh::build(
        &well.rods,
        &well.guides,
        well.tubing.inner_diameter,
        well.fluid.density,
        well.transverse.node_spacing,
    )
    .expect("mesh");
    let geometry =
        GeometryTable::from_trajectory(&trajectory, well.rod_string_length(), 0.05).expect("table");
    let period = cycle.period();
    let samples = 1000;
    let table: Vec<NodalAxial> = (0..=samples)
        .map(|k| {
            let t = period * k as f64 / samples as f64;
            let mut a = NodalAxial::zeros(mesh.len(), t);
            a.fill_from_snapshot(&cycle.at(t), &mesh);
            a.time = t;
            a
        })
        .collect();
    let max_tension = table
        .iter()
        .flat_map(|a| a.force.iter().copied())
        .fold(0.0, f64::max);
    let mut params = TransverseParams::from_well(&well);
    params.model = TransverseModel::One;
    let mut solver = TransverseSolver::new(mesh, geometry, params, &table[0]).expect("solver");
    let dt = solver.stable_time_step(max_tension);
    let run_cycle = |solver: &mut TransverseSolver| -> usize {
        let mut steps = 0usize;
        solver.reset(&table[0]);
        for a in &table[1..] {
            solver
                .advance(a, dt, &mut |_| steps += 1)
                .expect("no divergence");
        }
        steps
    };
    let steps = run_cycle(&mut solver);
    eprintln!(
        "paper-example model 1: {} nodes, dt {:.3e} s, {} steps per cycle; peak memory {:?} KiB",
        solver.mesh().len(),
        dt,
        steps,
        peak_memory_kib()
    );
    c.bench_function("model1_paper_example_one_cycle", |b| {
        b.iter(|| run_cycle(&mut solver))
    });
    eprintln!("peak memory after benchmark: {:?} KiB", peak_memory_kib());
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
