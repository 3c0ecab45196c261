//! Diagnostic of one paper-example card (the predictive model's surface card resampled to
//! 200 points, as a field card). Run: `cargo bench -p rodwear-card --bench diagnostic --
//! --warm-up-time 1 --measurement-time 3`.

use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use rodwear_card::{diagnose, DiagnosticOptions, SurfaceCard, TimePlacement};
use rodwear_longitudinal::{run_to_periodic, CycleOptions};
use rodwear_well::{load_well, Trajectory};

fn paper_card(c: &mut Criterion) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../wells/paper-example");
    let well = load_well(&dir).expect("wells/paper-example");
    let traj = Trajectory::from_survey(&well.survey).expect("survey");
    let cycle = run_to_periodic(&well, &traj, &CycleOptions::from_well(&well)).expect("cycle");
    let n = 200;
    let step = cycle.len() / n;
    let stroke = cycle.stroke();
    let mut card = SurfaceCard {
        source: dir.join("card.csv"),
        time: Vec::new(),
        period: cycle.period(),
        position: Vec::new(),
        load: Vec::new(),
        lines: Vec::new(),
        placement: TimePlacement::FromFile,
    };
    for k in (0..cycle.len()).step_by(step).take(n) {
        let (u, prl, _, _) = cycle.snapshot_scalars(k);
        card.time.push(cycle.times()[k]);
        card.position.push(stroke - u);
        card.load.push(prl);
        card.lines.push(0);
    }
    let mut group = c.benchmark_group("card");
    group.sample_size(20);
    group.bench_function("paper_example_diagnostic", |b| {
        b.iter(|| diagnose(&well, &traj, &card, DiagnosticOptions::default()).expect("diagnose"))
    });
    group.finish();
}

criterion_group!(benches, paper_card);
criterion_main!(benches);
