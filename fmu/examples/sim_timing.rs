//! Times rodwear_sim::Simulation stepping on a well (development aid).
use std::time::Instant;
fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or("wells/paper-example".into());
    let spacing: f64 = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.5);
    let dt: f64 = std::env::args()
        .nth(3)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.01);
    let steps: usize = std::env::args()
        .nth(4)
        .and_then(|s| s.parse().ok())
        .unwrap_or(10);
    let mut well = rodwear_well::load_well(std::path::Path::new(&path)).expect("well");
    well.transverse.node_spacing = spacing;
    let t = Instant::now();
    let mut sim =
        rodwear_sim::Simulation::new(&well, &rodwear_sim::SimOptions::default()).expect("sim");
    println!("new {:?}", t.elapsed());
    let t = Instant::now();
    for _ in 0..steps {
        sim.step(dt, rodwear_sim::Drive::Internal).expect("step");
    }
    let o = sim.outputs();
    println!(
        "{steps} steps of {dt}: {:?}; t={} prl={} maxf={}",
        t.elapsed(),
        o.time_s,
        o.polished_rod_load_n,
        o.max_contact_force_n_per_m
    );
}
