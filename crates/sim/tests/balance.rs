//! End to end through rodwear-sim (longitudinal periodic cycle -> transverse model 1): in a
//! straight hole inclined 30 degrees from the surface, 22 mm rods in 9 m joints with 46 mm
//! couplings chatter on the low side, and the time-mean side load of whole joints far from
//! both ends equals the normal component of their buoyant weight (couplings' excess mass
//! included): momentum balance of the periodic state (erratum 7). Tolerance 1e-3: the mean
//! shear carried across the ends of the stretch and the change of its radial momentum between
//! the start and end of the recorded cycle are each well below it (see
//! crates/transverse/tests/contact_balance.rs, which measures 3e-5 on the same string).

#![allow(clippy::unwrap_used)] // tests may unwrap

#[test]
fn side_loads_balance_the_buoyant_weight_in_a_straight_inclined_hole() {
    let well = rodwear_well::examples::straight_inclined_30().unwrap();
    let run = rodwear_sim::run(
        &well,
        &rodwear_sim::SimOptions {
            cycles: 2,
            wear: false,
            ..Default::default()
        },
        &mut |_| {},
    )
    .unwrap();
    let a = 30_f64.to_radians();
    // Whole joints from coupling 5 (45 m) to coupling 27 (243 m), half of each end coupling.
    let (x0, x1) = (45.0, 243.0);
    let (mut side, mut load) = (0.0, 0.0);
    for (s, p) in run.node_stats.iter().zip(&run.nodes) {
        if p.x < x0 - 0.1 || p.x > x1 + 0.1 {
            continue;
        }
        let share = if (p.x - x0).abs() < 0.1 || (p.x - x1).abs() < 0.1 {
            0.5
        } else {
            1.0
        };
        side += share * s.mean_side_load_n;
        load += share * p.buoyant_weight * a.sin();
    }
    let err = side / load - 1.0;
    println!(
        "straight 30 deg, pumping: time-mean side load {side:.3} N vs buoyant weight normal \
         component {load:.3} N, rel err {err:+.2e}; impacts in the cycle {}",
        run.impacts
    );
    assert!(run.impacts > 100, "the case must exercise chatter");
    assert!(err.abs() < 1e-3, "{err}");

    // The weight bears on the low side (erratum 2): every node that carries a load there
    // bears, force-weighted over the cycle, at 180 deg from the high side.
    let (mut worst, mut bearing): (f64, usize) = (0.0, 0);
    for (s, p) in run.node_stats.iter().zip(&run.nodes) {
        if p.x < x0 || p.x > x1 || s.mean_side_load_n < 0.01 * p.buoyant_weight * a.sin() {
            continue;
        }
        let angle = s
            .mean_contact_angle_rad
            .expect("a node with a side load touched the wall");
        worst = worst.max((angle.to_degrees() - 180.0).abs());
        bearing += 1;
    }
    println!(
        "largest departure of the mean bearing angle from the low side over {bearing} nodes: \
         {worst:.2e} deg"
    );
    assert!(bearing > 100, "{bearing}");
    assert!(worst < 1.0, "{worst}");
}
