//! Batch throughput on the bundled wells (batches/throughput.toml: 4 wells x models 1 and 3,
//! coarse settings), with 1 and 2 worker threads. Runs per hour = 3600 x 8 / median time;
//! speed-up = median(jobs 1) / median(jobs 2).
//!
//! `cargo bench -p rodwear-batch --bench throughput -- --warm-up-time 1 --measurement-time 10`
//!
//! The machine is shared (2 cores, other builds and tests running), so the bench also times a
//! reference: the same 8-task shape of pure arithmetic on 1 and 2 rayon threads. Its speed-up
//! is what the machine offers at that moment; the batch's speed-up is judged against it.

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rodwear_batch::{run_batch, BatchOptions, Manifest, Quiet, RunStatus, Shard, SimRunner};

fn throughput(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../batches/throughput.toml");
    let manifest = match Manifest::load(&path) {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    };
    let runs = manifest.runs.len();
    let out = match tempfile::tempdir() {
        Ok(d) => d,
        Err(e) => panic!("{e}"),
    };
    let mut group = c.benchmark_group(format!("batch_{runs}_runs"));
    group.sample_size(10);
    // Criterion then prints runs per second ("elem/s"); x 3600 = runs per hour.
    group.throughput(Throughput::Elements(runs as u64));
    for jobs in [1usize, 2] {
        let options = BatchOptions {
            jobs,
            shard: Shard::ALL,
            force: true,
        };
        let dir = out.path().join(format!("jobs-{jobs}"));
        group.bench_function(format!("jobs_{jobs}"), |b| {
            b.iter(
                || match run_batch(&manifest, &SimRunner::new(), &dir, &options, &Quiet) {
                    Ok(o) => assert_eq!(o.count(RunStatus::Ok), runs, "every run ok"),
                    Err(e) => panic!("{e}"),
                },
            )
        });
    }
    group.finish();

    // Reference: 8 independent CPU-bound tasks (no I/O, no allocation) on 1 and 2 threads.
    let mut group = c.benchmark_group("reference_8_tasks");
    group.sample_size(10);
    for jobs in [1usize, 2] {
        let pool = match rayon::ThreadPoolBuilder::new().num_threads(jobs).build() {
            Ok(p) => p,
            Err(e) => panic!("{e}"),
        };
        group.bench_function(format!("jobs_{jobs}"), |b| {
            b.iter(|| {
                pool.install(|| {
                    use rayon::prelude::*;
                    let tasks: Vec<u64> = (0..8).collect();
                    tasks
                        .par_iter()
                        .with_max_len(1)
                        .map(|k| spin(20_000_000 + k))
                        .sum::<f64>()
                })
            })
        });
    }
    group.finish();
}

/// A fixed amount of dependent floating-point work (~0.1 s).
fn spin(n: u64) -> f64 {
    let mut x = 0.0f64;
    for i in 0..n {
        x = criterion::black_box((x + i as f64).sqrt());
    }
    x
}

criterion_group!(benches, throughput);
criterion_main!(benches);
