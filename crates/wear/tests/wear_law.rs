//! Scenario tests of the wear accumulator against closed forms.

#![allow(clippy::unwrap_used, clippy::too_many_arguments)]

use std::f64::consts::PI;

use rodwear_wear::life::SECONDS_PER_YEAR;
use rodwear_wear::{
    ContactBody, ContactFrame, ContactNode, TubingGrid, WearAccumulator, WearError,
};
use rodwear_well::units::{parse_quantity, Dimension, PSI};
use rodwear_well::{Tubing, WearSettings};

fn tubing() -> Tubing {
    Tubing {
        inner_diameter: 0.062,
        outer_diameter: 0.073,
        yield_strength: 55e3 * PSI,
        wellhead_pressure: 0.5e6,
    }
}

fn settings() -> WearSettings {
    let wf = parse_quantity("2e-10 1/psi", Dimension::InversePressure).unwrap();
    WearSettings {
        tubing_wear_factor: wf,
        rod_body_wear_factor: wf,
        coupling_wear_factor: parse_quantity("1e-10 1/psi", Dimension::InversePressure).unwrap(),
        runtime_fraction: 0.95,
        allowed_wall_loss: 0.5,
        guide_threshold: 890.0,
    }
}

fn coupling(x: f64, wf: f64) -> ContactNode {
    ContactNode {
        x,
        body: ContactBody::Coupling,
        length: 0.1,
        body_length: 0.1,
        radius: 0.023,
        tubing_wear_factor: wf,
    }
}

/// Textbook circle-circle intersection, used to build an independent groove area.
fn independent_groove_area(r: f64, big_r: f64, d: f64) -> f64 {
    let e = big_r - r + d;
    let t1 = r * r * ((e * e + r * r - big_r * big_r) / (2.0 * e * r)).acos();
    let t2 = big_r * big_r * ((e * e + big_r * big_r - r * r) / (2.0 * e * big_r)).acos();
    let t3 = 0.5 * ((-e + r + big_r) * (e + r - big_r) * (e - r + big_r) * (e + r + big_r)).sqrt();
    PI * r * r - (t1 + t2 - t3)
}

fn independent_depth(r: f64, big_r: f64, area: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 2.0 * r);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if independent_groove_area(r, big_r, mid) < area {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Drive one coupling harmonically over a stroke S from md0 with a constant contact force per
/// length q at a fixed angle; returns the accumulator and the simulated time.
fn run_stroke(
    nodes: Vec<ContactNode>,
    settings: &WearSettings,
    md0: f64,
    stroke: f64,
    period: f64,
    q: f64,
    angle: impl Fn(usize) -> f64,
    cycles: usize,
    dt: f64,
) -> (WearAccumulator, f64) {
    let grid = TubingGrid::new(1000.0, 0.5, 36).unwrap();
    let n = nodes.len();
    let mut acc = WearAccumulator::new(nodes, &tubing(), settings, grid).unwrap();
    let omega = 2.0 * PI / period;
    let steps = (cycles as f64 * period / dt).round() as usize;
    let mut md = vec![0.0; n];
    let mut v = vec![0.0; n];
    let mut ang = vec![0.0; n];
    let force = vec![q; n];
    for k in 1..=steps {
        let t = k as f64 * dt;
        for i in 0..n {
            md[i] = md0 + i as f64 * 9.0 + 0.5 * stroke * (1.0 - (omega * t).cos());
            v[i] = 0.5 * stroke * omega * (omega * t).sin();
            ang[i] = angle(k);
        }
        acc.observe(&ContactFrame {
            time: t,
            dt,
            md: &md,
            force_per_length: &force,
            angle_from_high_side: &ang,
            axial_velocity: &v,
        });
    }
    (acc, steps as f64 * dt)
}

#[test]
fn wear_factor_conversion_1e_minus_10_per_psi() {
    let v = parse_quantity("1e-10 1/psi", Dimension::InversePressure).unwrap();
    assert!((v - 1.4504e-14).abs() / 1.4504e-14 < 1e-4, "{v}");
}

#[test]
fn constant_side_load_over_known_stroke_matches_closed_form_depth_and_life() {
    let s = settings();
    let (stroke, period, q, length) = (6.0, 10.0, 1000.0, 0.1);
    let (acc, time) = run_stroke(
        vec![coupling(500.0, s.tubing_wear_factor)],
        &s,
        500.0,
        stroke,
        period,
        q,
        |_| PI,
        2,
        1e-3,
    );
    let res = acc.finish(time);
    // The cheap live query agrees with the full result.
    for years in [0.5, 1.0, 3.0] {
        let (d, md) = acc.deepest_groove_after(years, time);
        let (k, best) = res
            .depths_after(years)
            .into_iter()
            .enumerate()
            .fold((0, 0.0), |b, (k, d)| if d > b.1 { (k, d) } else { b });
        assert!(
            (d - best).abs() <= 1e-15 && (md - res.bins[k].md).abs() < 1e-12,
            "{years}: {d} at {md} vs {best}"
        );
    }
    // Each pass of the coupling deposits F = q L per metre of tubing: 2 F per metre per cycle,
    // whatever the speed profile. Area per year = WF x 2F x cycles per year.
    let cycles_per_year = SECONDS_PER_YEAR * s.runtime_fraction / period;
    let rate = s.tubing_wear_factor * 2.0 * q * length * cycles_per_year;
    let (r, big_r) = (0.023, 0.031);
    let depth1 = independent_depth(r, big_r, rate);
    let allowed = 0.5 * 0.5 * (0.073 - 0.062);
    let life = independent_groove_area(r, big_r, allowed) / rate;
    let mut worst = 0.0_f64;
    for k in 1001..=1010 {
        let b = &res.bins[k];
        let e = (b.area_per_year - rate).abs() / rate;
        worst = worst.max(e);
        assert!(
            e < 1e-4,
            "bin {k} md {}: area/yr {} vs {rate} (rel {e:e})",
            b.md,
            b.area_per_year
        );
        assert!((b.depth_after_one_year - depth1).abs() / depth1 < 1e-4);
        let l = b.life_years.unwrap();
        assert!((l - life).abs() / life < 1e-4, "life {l} vs {life}");
        assert!((b.angle_from_high_side - PI).abs() < PI / 36.0 + 1e-12);
        assert_eq!(b.dominant_body, Some(ContactBody::Coupling));
    }
    // Nothing outside the swept interval but the O(dt^2) overshoot of the step's swept
    // interval [md - v dt, md] at the turning points.
    assert!(
        res.bins[999].area_per_year < 1e-6 * rate && res.bins[1012].area_per_year < 1e-6 * rate
    );
    assert!(
        res.bins[998].area_per_year.abs() < 1e-300 && res.bins[1013].area_per_year.abs() < 1e-300
    );
    // Time-mean MD of a harmonic stroke: its middle.
    assert!(
        (res.nodes[0].mean_md - 503.0).abs() < 1e-6,
        "{}",
        res.nodes[0].mean_md
    );
    let crit = res.critical.as_ref().unwrap();
    assert!(crit.md > 500.0 && crit.md < 506.0);
    assert!(
        (crit.life_years - life).abs() / life < 2e-3,
        "critical life {} vs {life}",
        crit.life_years
    );
    // Barlow at end of life: 2 Y (t - d_allowed) / OD.
    let y = tubing().yield_strength;
    let p_end = 2.0 * y * (2.0 * allowed - allowed) / 0.073;
    assert!((crit.burst_pressure_end_of_life - p_end).abs() / p_end < 1e-12);
    assert!(crit.burst_pressure_after_one_year < crit.burst_pressure_new);
    eprintln!("closed-form stroke case: depth/yr {depth1:.4e} m, life {life:.4} yr, worst rel error {worst:.2e}");
}

#[test]
fn wear_is_linear_in_factor_force_and_sliding_distance() {
    let s = settings();
    let total_area = |wf: f64, q: f64, stroke: f64| {
        let (acc, time) = run_stroke(
            vec![coupling(300.0, wf)],
            &s,
            300.0,
            stroke,
            10.0,
            q,
            |_| 0.3,
            1,
            2e-3,
        );
        let res = acc.finish(time);
        let area: f64 = res.cell_area_per_year.iter().sum();
        let energy: f64 = res.cell_energy_per_year.iter().sum();
        (area, energy)
    };
    let wf = s.tubing_wear_factor;
    let (a0, e0) = total_area(wf, 500.0, 3.0);
    let (a_wf, _) = total_area(2.0 * wf, 500.0, 3.0);
    let (a_q, e_q) = total_area(wf, 1500.0, 3.0);
    let (a_s, e_s) = total_area(wf, 500.0, 6.0);
    assert!((a_wf / a0 - 2.0).abs() < 1e-12, "factor: {}", a_wf / a0);
    assert!((a_q / a0 - 3.0).abs() < 1e-12, "force: {}", a_q / a0);
    assert!((e_q / e0 - 3.0).abs() < 1e-12);
    assert!(
        (a_s / a0 - 2.0).abs() < 1e-6,
        "sliding distance: {}",
        a_s / a0
    );
    assert!((e_s / e0 - 2.0).abs() < 1e-6);
    // Energy = force x sliding distance (2 S per cycle), scaled to the year.
    let cycles_per_year = SECONDS_PER_YEAR * s.runtime_fraction / 10.0;
    let expected = 500.0 * 0.1 * 2.0 * 3.0 * cycles_per_year;
    assert!(
        (e0 - expected).abs() / expected < 1e-5,
        "{e0} vs {expected}"
    );
}

#[test]
fn energy_is_conserved_between_nodes_and_tubing() {
    let s = settings();
    let nodes = vec![
        coupling(0.0, s.tubing_wear_factor),
        ContactNode {
            x: 9.0,
            body: ContactBody::Rod,
            length: 0.5,
            body_length: 0.5,
            radius: 0.011,
            tubing_wear_factor: s.rod_body_wear_factor,
        },
    ];
    // The first node starts at md -1 (above the wellhead) part of the time: that work is
    // outside the grid.
    let (acc, time) = run_stroke(
        nodes,
        &s,
        -1.0,
        6.0,
        8.0,
        700.0,
        |k| (k % 7) as f64,
        1,
        1e-3,
    );
    let res = acc.finish(time);
    let cells: f64 = res.cell_energy_per_year.iter().sum();
    let nodes: f64 = res.nodes.iter().map(|n| n.work_per_year).sum();
    assert!(res.work_outside_grid_per_year > 0.0);
    let rel = (cells + res.work_outside_grid_per_year - nodes).abs() / nodes;
    assert!(rel < 1e-12, "{rel}");
    // Mean side force: constant force in contact all the time.
    assert!((res.nodes[0].mean_side_force - 70.0).abs() < 1e-9);
    assert!((res.nodes[1].mean_side_force - 350.0).abs() < 1e-9);
    assert!((res.nodes[0].contact_fraction - 1.0).abs() < 1e-9);
    // Coupling wear: coupling factor x its energy; nothing for the rod body.
    let c = &res.nodes[0];
    assert!(
        (c.coupling_wear_volume_per_year - s.coupling_wear_factor * c.work_per_year).abs() < 1e-20
    );
    assert!(res.nodes[1].coupling_wear_volume_per_year.abs() < 1e-300);
}

/// The coupling's own wear is spread over its own lateral surface pi D L_c, L_c the coupling
/// length, even when the mesh gives the coupling node a longer tributary length (0.5 m nodes
/// against a 0.1 m coupling): radial loss = coupling WF x energy / (pi D L_c).
#[test]
fn coupling_radial_loss_uses_the_coupling_length_not_the_tributary_length() {
    let s = settings();
    let node = ContactNode {
        length: 0.5,
        body_length: 0.1,
        ..coupling(500.0, s.tubing_wear_factor)
    };
    let (acc, time) = run_stroke(vec![node], &s, 500.0, 6.0, 8.0, 300.0, |_| 0.0, 1, 1e-3);
    let res = acc.finish(time);
    let c = &res.nodes[0];
    assert!(c.work_per_year > 0.0);
    let expected = s.coupling_wear_factor * c.work_per_year / (PI * 0.046 * 0.1);
    let rel = (c.coupling_radial_loss_per_year - expected).abs() / expected;
    eprintln!(
        "coupling radial loss {:.4e} m/year, expected {:.4e} (rel {rel:.1e})",
        c.coupling_radial_loss_per_year, expected
    );
    assert!(
        rel < 1e-12,
        "{} vs {}",
        c.coupling_radial_loss_per_year,
        expected
    );
}

#[test]
fn a_groove_wider_than_a_sector_collects_neighbouring_sectors() {
    let s = settings();
    let steady = run_stroke(
        vec![coupling(500.0, s.tubing_wear_factor)],
        &s,
        500.0,
        6.0,
        10.0,
        1000.0,
        |_| PI,
        1,
        2e-3,
    );
    // Angle flickering between two neighbouring 10-degree sectors: same groove.
    let flicker = run_stroke(
        vec![coupling(500.0, s.tubing_wear_factor)],
        &s,
        500.0,
        6.0,
        10.0,
        1000.0,
        |k| if k % 2 == 0 { PI - 0.08 } else { PI + 0.08 },
        1,
        2e-3,
    );
    // Contact on opposite sides: two grooves of half the area each.
    let opposite = run_stroke(
        vec![coupling(500.0, s.tubing_wear_factor)],
        &s,
        500.0,
        6.0,
        10.0,
        1000.0,
        |k| if k % 2 == 0 { 0.1 } else { PI },
        1,
        2e-3,
    );
    let a = steady.0.finish(steady.1).bins[1005].area_per_year;
    let b = flicker.0.finish(flicker.1).bins[1005].area_per_year;
    let c = opposite.0.finish(opposite.1).bins[1005].area_per_year;
    assert!((a - b).abs() / a < 1e-12, "{a} vs {b}");
    assert!((c / a - 0.5).abs() < 0.01, "{}", c / a);
}

#[test]
fn bad_inputs_are_rejected_with_the_facts() {
    let mut s = settings();
    let grid = TubingGrid::new(100.0, 0.5, 36).unwrap();
    s.runtime_fraction = 1.2;
    assert!(matches!(
        WearAccumulator::new(vec![], &tubing(), &s, grid),
        Err(WearError::Invalid(e)) if e.field.as_deref() == Some("wear.runtime_fraction")
    ));
    let mut s = settings();
    s.allowed_wall_loss = 0.0;
    assert!(matches!(
        WearAccumulator::new(vec![], &tubing(), &s, grid),
        Err(WearError::Invalid(e)) if e.field.as_deref() == Some("wear.allowed_wall_loss")
    ));
    let mut s = settings();
    s.tubing_wear_factor = -1e-14;
    assert!(WearAccumulator::new(vec![], &tubing(), &s, grid).is_err());
    let s = settings();
    let big = ContactNode {
        x: 3.0,
        body: ContactBody::Guide,
        length: 0.1,
        body_length: 0.1,
        radius: 0.0315,
        tubing_wear_factor: 1e-15,
    };
    let e = WearAccumulator::new(vec![big], &tubing(), &s, grid).unwrap_err();
    assert!(e.to_string().contains("guide at x = 3 m"), "{e}");
    assert!(TubingGrid::new(100.0, 0.0, 36).is_err());
    assert!(TubingGrid::new(100.0, 0.5, 0).is_err());
}

#[test]
fn non_finite_samples_are_skipped_not_accumulated() {
    let s = settings();
    let grid = TubingGrid::new(100.0, 0.5, 36).unwrap();
    let mut acc = WearAccumulator::new(
        vec![coupling(0.0, s.tubing_wear_factor)],
        &tubing(),
        &s,
        grid,
    )
    .unwrap();
    acc.observe(&ContactFrame {
        time: 0.1,
        dt: 0.1,
        md: &[50.0],
        force_per_length: &[f64::NAN],
        angle_from_high_side: &[0.0],
        axial_velocity: &[1.0],
    });
    let res = acc.finish(0.1);
    assert_eq!(res.skipped_samples, 1);
    assert!(res
        .cell_energy_per_year
        .iter()
        .all(|e| e.is_finite() && *e == 0.0));
    assert!(res.tubing_life_years.is_none());
}
