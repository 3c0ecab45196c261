//! Cost of one WearAccumulator::observe for a paper-example-sized string (2611 nodes, every
//! node in contact, the worst case): `cargo bench -p rodwear-wear -- --warm-up-time 1 --measurement-time 3`.

use std::f64::consts::PI;

use criterion::{criterion_group, criterion_main, Criterion};
use rodwear_wear::{ContactBody, ContactFrame, ContactNode, TubingGrid, WearAccumulator};
use rodwear_well::{Tubing, WearSettings};

fn bench(c: &mut Criterion) {
    let n = 2611;
    let nodes: Vec<ContactNode> = (0..n)
        .map(|i| ContactNode {
            x: i as f64 * 0.5,
            body: if i % 18 == 0 {
                ContactBody::Coupling
            } else {
                ContactBody::Rod
            },
            length: 0.5,
            body_length: if i % 18 == 0 { 0.1 } else { 0.5 },
            radius: if i % 18 == 0 { 0.023 } else { 0.011 },
            tubing_wear_factor: 2.9e-14,
        })
        .collect();
    let tubing = Tubing {
        inner_diameter: 0.062,
        outer_diameter: 0.073,
        yield_strength: 379e6,
        wellhead_pressure: 0.5e6,
    };
    let settings = WearSettings {
        tubing_wear_factor: 2.9e-14,
        rod_body_wear_factor: 2.9e-14,
        coupling_wear_factor: 1.45e-14,
        runtime_fraction: 0.95,
        allowed_wall_loss: 0.5,
        guide_threshold: 890.0,
    };
    let grid = TubingGrid::standard(1310.0).expect("grid");
    let mut acc = WearAccumulator::new(nodes, &tubing, &settings, grid).expect("accumulator");
    let md: Vec<f64> = (0..n).map(|i| i as f64 * 0.5 - 3.0).collect();
    let force = vec![20.0; n];
    let angle: Vec<f64> = (0..n).map(|i| (i as f64 * 0.01) % (2.0 * PI)).collect();
    let vel = vec![1.2; n];
    let mut t = 0.0;
    c.bench_function("observe 2611 nodes in contact", |b| {
        b.iter(|| {
            t += 1e-3;
            acc.observe(&ContactFrame {
                time: t,
                dt: 1e-3,
                md: &md,
                force_per_length: &force,
                angle_from_high_side: &angle,
                axial_velocity: &vel,
            });
        })
    });
    c.bench_function("finish", |b| b.iter(|| acc.finish(10.0)));
    c.bench_function("deepest_groove_after", |b| {
        b.iter(|| acc.deepest_groove_after(1.0, 10.0))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
