//! Properties of the mesh for arbitrary strings: no tiny intervals, couplings at the joints,
//! mass kept, guides carrying their spec (issue: a duplicate node once made dt ~ 0).

#![allow(clippy::unwrap_used)] // tests may unwrap

use proptest::prelude::*;
use rodwear_transverse::{GeometrySample, GeometryTable};
use rodwear_transverse::{Mesh, NodalAxial, TransverseError, TransverseParams, TransverseSolver};
use rodwear_well::{ContactBody, GuideSpec, RodKind, RodTaper};

fn taper(length: f64, rod_length: f64, d: f64) -> RodTaper {
    RodTaper {
        kind: RodKind::Rod,
        diameter: d,
        length,
        rod_length,
        coupling_diameter: d + 0.02,
        coupling_length: 0.1,
        density: 7800.0,
        elastic_modulus: 210e9,
        grade: rodwear_well::RodGrade::D,
    }
}

/// Nominal joints of the string: every rod end except the bottom of the string, with the
/// shortest distance to the next joint (or the string end) below it.
fn joints(tapers: &[RodTaper]) -> Vec<(f64, f64, usize)> {
    let mut out = Vec::new();
    let mut top = 0.0;
    let total: f64 = tapers.iter().map(|t| t.length).sum();
    for (ti, t) in tapers.iter().enumerate() {
        let lr = t.rod_length.min(t.length);
        let mut k = 1;
        loop {
            let x = top + k as f64 * lr;
            if x > top + t.length - 1e-9 * t.length.max(1.0) {
                break;
            }
            out.push((x, top + t.length - x, ti));
            k += 1;
        }
        if top + t.length < total - 1e-9 {
            out.push((top + t.length, f64::INFINITY, ti));
        }
        top += t.length;
    }
    out
}

fn check(tapers: &[RodTaper], spacing: f64) -> Result<(), TestCaseError> {
    let mesh = Mesh::build(tapers, &[], 0.0889, 900.0, spacing).unwrap();
    let nodes = mesh.nodes();
    let total: f64 = tapers.iter().map(|t| t.length).sum();
    prop_assert!((mesh.length() - total).abs() < 1e-9 * total);
    // 1. No interval shorter than half of min(spacing, rod length, taper length) of its taper.
    for (i, &h) in mesh.intervals().iter().enumerate() {
        let t = &tapers[nodes[i + 1].taper];
        let bound = 0.5 * spacing.min(t.rod_length).min(t.length);
        prop_assert!(
            h.is_finite() && h >= bound * (1.0 - 1e-9),
            "interval {i} at x = {} m: {h} m < {bound} m",
            nodes[i].x
        );
    }
    // 2. A coupling node at every joint, except a joint less than half a spacing above the
    //    next one (a pony remainder), whose coupling is merged into the node there.
    let couplings: Vec<f64> = nodes
        .iter()
        .filter(|p| p.body == ContactBody::Coupling)
        .map(|p| p.x)
        .collect();
    let mut merged = 0usize;
    for &(x, gap, ti) in &joints(tapers) {
        let t = &tapers[ti];
        let at_joint = couplings
            .iter()
            .any(|&c| (c - x).abs() < 1e-9 * total.max(1.0));
        if !at_joint {
            prop_assert!(
                gap < 0.5 * spacing.min(t.rod_length.min(t.length)) + 1e-9,
                "no coupling at joint {x} m (next joint {gap} m below)"
            );
            merged += 1;
        }
    }
    // 3. Every coupling node sits at a joint.
    let js = joints(tapers);
    for &c in &couplings {
        prop_assert!(js
            .iter()
            .any(|&(x, _, _)| (c - x).abs() < 1e-9 * total.max(1.0)));
    }
    prop_assert_eq!(couplings.len() + merged, js.len());
    // 4. Mass: rod bodies plus one coupling excess mass per joint.
    let mut exact = 0.0;
    let mut jt = vec![0usize; tapers.len()];
    for &(_, _, ti) in &js {
        jt[ti] += 1;
    }
    for (ti, t) in tapers.iter().enumerate() {
        exact += t.density * t.area() * t.length + jt[ti] as f64 * t.coupling_extra_mass();
    }
    let mass: f64 = nodes.iter().map(|p| p.mass).sum();
    prop_assert!((mass - exact).abs() < 1e-9 * exact, "{mass} vs {exact}");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn meshes_of_random_strings_have_no_tiny_intervals_and_couplings_at_joints(
        lengths in prop::collection::vec(0.3f64..700.0, 1..5),
        rod_lengths in prop::collection::vec(prop_oneof![
            Just(7.62), Just(8.0), Just(9.0), Just(9.144), 0.5f64..12.0
        ], 4),
        spacing in prop_oneof![Just(0.5), 0.05f64..3.0],
    ) {
        let diam = [0.0254, 0.0222, 0.0191, 0.0159];
        let tapers: Vec<RodTaper> = lengths
            .iter()
            .enumerate()
            .map(|(i, &l)| taper(l, rod_lengths[i], diam[i]))
            .collect();
        check(&tapers, spacing)?;
    }

    #[test]
    fn guide_nodes_carry_their_spec_and_sit_on_guided_rods(
        total in 30.0f64..400.0,
        from in 0.0f64..200.0,
        span in 1.0f64..200.0,
        per_rod in 1u32..4,
        spacing in 0.25f64..1.5,
    ) {
        let guides = [
            GuideSpec { from_md: from, to_md: from + span, per_rod, outer_diameter: 0.056,
                        length: 0.15, wear_factor: 1e-15 },
            GuideSpec { from_md: from + span + 20.0, to_md: from + span + 60.0, per_rod: 1,
                        outer_diameter: 0.058, length: 0.15, wear_factor: 2e-15 },
        ];
        let tapers = [taper(total, 9.0, 0.022)];
        let bare = Mesh::build(&tapers, &[], 0.062, 900.0, spacing).unwrap();
        let mesh = Mesh::build(&tapers, &guides, 0.062, 900.0, spacing).unwrap();
        prop_assert_eq!(bare.len(), mesh.len());
        let nodes = mesh.nodes();
        for (i, p) in nodes.iter().enumerate() {
            prop_assert!((p.x - bare.nodes()[i].x).abs() < 1e-12);
            prop_assert_eq!(p.body == ContactBody::Guide, p.guide.is_some());
            if let Some(g) = p.guide {
                let spec = &guides[g];
                // The rod's middle (its couplings or string ends around the node) is in the
                // spec's interval.
                let above = nodes[..i].iter().rposition(|q| q.coupling.is_some()).map_or(0.0, |j| nodes[j].x);
                let below = nodes[i..].iter().position(|q| q.coupling.is_some()).map_or(mesh.length(), |j| nodes[i + j].x);
                let mid = 0.5 * (above + below);
                prop_assert!(mid >= spec.from_md && mid <= spec.to_md, "guide at {} m, rod middle {mid}", p.x);
                prop_assert!((p.radius - spec.outer_diameter / 2.0).abs() < 1e-15);
            }
        }
    }
}

#[test]
fn a_guide_outside_its_interval_on_a_rod_centred_inside_keeps_its_spec() {
    // Rod 27-36 m (middle 31.5 m) is guided by [31, 60]; its upper guide sits at 30 m.
    let guides = [GuideSpec {
        from_md: 31.0,
        to_md: 60.0,
        per_rod: 2,
        outer_diameter: 0.056,
        length: 0.15,
        wear_factor: 1e-15,
    }];
    let mesh = Mesh::build(&[taper(90.0, 9.0, 0.022)], &guides, 0.062, 900.0, 0.5).unwrap();
    let g = mesh
        .nodes()
        .iter()
        .find(|p| p.body == ContactBody::Guide && p.x < 31.0)
        .unwrap();
    assert!((g.x - 30.0).abs() < 1e-9);
    assert_eq!(g.guide, Some(0));
}

#[test]
fn a_tiny_taper_is_an_error_naming_its_interval_not_a_run_that_never_ends() {
    // A 1 mm taper between two long ones: its interval is 1 mm, dt would be ~ 1e-8 s.
    let tapers = [
        taper(100.0, 9.0, 0.0222),
        taper(0.001, 9.0, 0.0191),
        taper(100.0, 9.0, 0.0191),
    ];
    let mesh = Mesh::build(&tapers, &[], 0.062, 900.0, 0.5).unwrap();
    let n = mesh.len();
    let geometry = GeometryTable::constant(201.0, GeometrySample::default());
    let s = TransverseSolver::new(
        mesh,
        geometry,
        TransverseParams::default(),
        &NodalAxial::uniform(n, 0.0, 0.0, 1e4),
    )
    .unwrap();
    match s.checked_time_step(1e4) {
        Err(TransverseError::TimeStepTooSmall {
            interval_m, x_m, ..
        }) => {
            println!("tiny taper: interval {interval_m} m at x = {x_m} m");
            assert!((interval_m - 0.001).abs() < 1e-9);
            assert!((x_m - 100.0).abs() < 1e-6);
        }
        other => panic!("expected TimeStepTooSmall, got {other:?}"),
    }
}
