//! The bundled wells run without NaN or blow-up for all three models over 3 cycles.

use std::path::PathBuf;

use rodwear_sim::{run, SimOptions, TransverseModel};

fn wells() -> Vec<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../wells");
    let mut out: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("well.toml").exists())
        .collect();
    out.sort();
    out
}

#[test]
fn bundled_wells_run_three_cycles_for_every_model() {
    for path in wells() {
        let well = rodwear_well::load_well(&path).unwrap();
        for model in [TransverseModel::One, TransverseModel::Two, TransverseModel::Three] {
            let opts = SimOptions {
                model: Some(model),
                cycles: 3,
                wear: false,
                ..SimOptions::default()
            };
            let t0 = std::time::Instant::now();
            let r = run(&well, &opts, &mut |_| {}).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let finite = r.node_stats.iter().all(|s| {
                s.mean_force_n_per_m.is_finite() && s.max_force_n_per_m.is_finite() && s.max_distance_m.is_finite()
            });
            println!(
                "{} model {}: {} nodes, dt {:.2e} s, mean {:.2} N/m, max {:.1} N/m at {:.1} m ({:?}) t {:.3} s, {:.2} s wall ({:.2} s transverse)",
                well.name,
                model.number(),
                r.nodes.len(),
                r.time_step_s,
                r.cycle_table.mean_force_n_per_m,
                r.cycle_table.max_force_n_per_m,
                r.cycle_table.max_x_m,
                r.cycle_table.max_body,
                r.cycle_table.max_time_s,
                t0.elapsed().as_secs_f64(),
                r.transverse_seconds
            );
            assert!(finite);
            // No node further from the axis than its clearance.
            for (s, n) in r.node_stats.iter().zip(&r.nodes) {
                assert!(s.max_distance_m <= n.clearance * (1.0 + 1e-9));
            }
        }
    }
}
