//! Building the trajectory of the paper well and sampling it every 0.5 m (the transverse
//! model's node spacing), and one `at()` call.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use rodwear_well::{load_well, Trajectory};

fn paper_well_survey() -> rodwear_well::Survey {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../wells/paper-example");
    match load_well(&dir) {
        Ok(w) => w.survey,
        Err(e) => panic!("{e}"),
    }
}

fn bench(c: &mut Criterion) {
    let survey = paper_well_survey();
    let build = || match Trajectory::from_survey(&survey) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    };
    c.bench_function("build paper-example trajectory", |b| {
        b.iter(|| black_box(build()))
    });
    let traj = build();
    let n = ((traj.total_md() - traj.start_md()) / 0.5) as usize;
    c.bench_function("sample paper-example every 0.5 m", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..=n {
                let p = traj.at(i as f64 * 0.5);
                acc += p.k1 + p.k2 + p.d2k1;
            }
            black_box(acc)
        })
    });
    let mut md = 0.0;
    c.bench_function("one at() call", |b| {
        b.iter(|| {
            md = (md + 0.731) % 1400.0;
            black_box(traj.at(black_box(md)))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
