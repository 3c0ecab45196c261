//! Batch throughput on the bundled wells (batches/throughput.toml: 4 wells x models 1 and 3,
//! coarse settings), with 1 and 2 worker threads. Runs per hour = 3600 x 8 / median time;
//! speed-up = median(jobs 1) / median(jobs 2).
//!
//! `cargo bench -p rodwear-batch --bench throughput -- --warm-up-time 1 --measurement-time 10`

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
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
}

criterion_group!(benches, throughput);
criterion_main!(benches);
