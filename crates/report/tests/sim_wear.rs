//! The whole chain (well files -> rodwear-sim -> wear accumulator -> report) on a case with a
//! known answer: a straight hole inclined 30 degrees from the surface. There the rods rest on
//! the low side with a time-mean contact force equal to the normal component of their buoyant
//! weight, w sin(a) per metre (docs/physics.md, errata 2 and 7), and every metre of tubing under the
//! string is rubbed twice per cycle over the local stroke, so the frictional energy per metre of
//! tubing per cycle is w sin(a) x 2 S. Nothing in the report's numbers is taken from a run.

#![allow(clippy::unwrap_used)]

use std::f64::consts::PI;

#[test]
fn straight_inclined_hole_wears_the_low_side_by_contact_force_times_sliding_distance() {
    let well = rodwear_well::examples::straight_inclined_30().unwrap();
    let opts = rodwear_report::PipelineOptions {
        cycles: 2,
        compare_guides: false,
        ..Default::default()
    };
    let input = rodwear_report::prepare(&well, &opts, &mut |_| {}).unwrap();
    let wear = &input.run.wear;

    // 1. The per-length contract between sim and wear: the accumulator's time-mean side force
    //    of every node equals the simulation's own statistic.
    let run = rodwear_sim::run(
        &well,
        &rodwear_sim::SimOptions {
            cycles: 2,
            ..Default::default()
        },
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(run.node_stats.len(), wear.nodes.len());
    for (a, b) in wear.nodes.iter().zip(&run.node_stats) {
        let scale = b.mean_side_load_n.abs().max(1e-9);
        assert!(
            (a.mean_side_force - b.mean_side_load_n).abs() <= 1e-9 * scale,
            "node x {}: {} vs {}",
            a.x,
            a.mean_side_force,
            b.mean_side_load_n
        );
    }

    // 2. Energy per metre of tubing = contact force per metre x 2 S per cycle. Tubing always
    //    under the string, away from the top (the rod top moves over 0-3 m) and the compressed
    //    bottom: MD 30-240 m; the nodes that rub it: rod coordinate 33-240 m on average.
    let interior: Vec<_> = wear
        .nodes
        .iter()
        .filter(|n| n.mean_md > 30.0 && n.mean_md < 240.0)
        .collect();
    let force_per_metre = interior.iter().map(|n| n.mean_side_force).sum::<f64>() / 210.0;
    let period = well.unit.period();
    let cycles_per_year = wear.operating_seconds_per_year / period;
    let expected = force_per_metre * 2.0 * well.unit.stroke * cycles_per_year; // J/m/yr
    let bins: Vec<_> = wear
        .bins
        .iter()
        .filter(|b| b.md > 30.0 && b.md < 240.0)
        .collect();
    let per_metre = bins.iter().map(|b| b.energy_per_year).sum::<f64>()
        / (bins.len() as f64 * wear.grid.bin_length);
    let rel = (per_metre - expected) / expected;

    // The physical balance, for the record (a transverse-model property, tested there): the
    // time-mean contact force per metre against the normal component of the buoyant weight.
    let taper = &well.rods[0];
    let dens = taper.density - well.fluid.density;
    let g = 9.806_65;
    let w = dens * g * taper.area()
        + dens * g * taper.coupling_extra_mass() / taper.density / taper.rod_length;
    let normal = w * (30f64).to_radians().sin();
    eprintln!(
        "straight 30 deg hole: tubing energy {per_metre:.4e} J/m/yr vs contact force x 2 S x N = {expected:.4e} (rel {rel:+.2e}); \
         contact force {force_per_metre:.3} N/m vs w sin(a) = {normal:.3} N/m (rel {:+.2e})",
        force_per_metre / normal - 1.0
    );
    // Force and speed are uncorrelated in a straight hole; what is left is the ends of the
    // MD window (bins vs mean node positions): 2 %.
    assert!(
        rel.abs() < 0.02,
        "energy per metre {per_metre:.4e} vs {expected:.4e} ({rel:+.3e})"
    );

    // 3. The wear is on the low side (180 deg from the high side), and the report says so.
    let worn: Vec<_> = bins.iter().filter(|b| b.area_per_year > 0.0).collect();
    assert!(
        worn.len() * 2 > bins.len(),
        "only {} of {} bins worn",
        worn.len(),
        bins.len()
    );
    for b in &worn {
        assert!(
            (b.angle_from_high_side - PI).abs() < 20f64.to_radians(),
            "md {} angle {}",
            b.md,
            b.angle_from_high_side.to_degrees()
        );
    }
    let files = rodwear_report::build(&input).unwrap();
    let s = &files.summary;
    let crit_angle = s.critical_angle_from_high_side_deg.unwrap();
    assert!((crit_angle - 180.0).abs() < 20.0, "{crit_angle}");
    assert!(
        s.deviation_sections.is_empty(),
        "a straight hole has no deviation section"
    );
    assert_eq!(s.critical_deviation_section, None);
}
