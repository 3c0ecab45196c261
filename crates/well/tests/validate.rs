//! Well::validate: a well built or changed in code is checked like a file, and its errors name
//! the field path; every bundled well and every shared example passes.

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use rodwear_well::examples::{j_shaped, straight_inclined_30};
use rodwear_well::{load_well, GuideSpec, InputError, RodTaper, Well};

fn refused(w: &Well) -> InputError {
    match w.validate() {
        Ok(()) => panic!("accepted: {w:?}"),
        Err(e) => e,
    }
}

/// The error has no file or line, names `field`, and reads `field: message`.
fn assert_field(e: &InputError, field: &str, message: &str) {
    assert_eq!(e.file, Path::new(""), "{e}");
    assert_eq!(e.line, None, "{e}");
    assert_eq!(e.field.as_deref(), Some(field), "{e}");
    assert_eq!(e.to_string(), format!("{field}: {message}"));
}

/// j_shaped with its string in two tapers of 450 m.
fn two_tapers() -> Well {
    let mut w = j_shaped();
    let top = RodTaper {
        length: 450.0,
        ..w.rods[0].clone()
    };
    w.rods = vec![top.clone(), top];
    w
}

#[test]
fn a_bad_value_set_in_code_is_named_by_its_field_path() {
    let mut w = two_tapers();
    w.validate().unwrap();
    w.rods[1].rod_length = -1.0;
    assert_field(
        &refused(&w),
        "rods[1].rod_length",
        "-1 m must be greater than zero",
    );

    let mut w = two_tapers();
    w.rods[1].rod_length = 0.05;
    assert_field(
        &refused(&w),
        "rods[1].coupling_length",
        "0.1 m must be shorter than the rod (0.05 m)",
    );

    let mut w = j_shaped();
    w.rods[0].coupling_diameter = 0.07;
    assert_field(
        &refused(&w),
        "rods[0].coupling_diameter",
        "0.07 m does not fit in the tubing: it must be smaller than tubing.inner_diameter (0.062 m)",
    );

    let mut w = j_shaped();
    w.tubing.outer_diameter = f64::NAN;
    assert_field(
        &refused(&w),
        "tubing.outer_diameter",
        "NaN m must be larger than tubing.inner_diameter (0.062 m)",
    );

    let mut w = j_shaped();
    w.pump.plunger_diameter = f64::INFINITY;
    assert_field(
        &refused(&w),
        "pump.plunger_diameter",
        "inf m is not a finite number",
    );

    let mut w = j_shaped();
    w.wear.runtime_fraction = 1.5;
    assert_field(
        &refused(&w),
        "wear.runtime_fraction",
        "1.5 is outside (0, 1]",
    );

    let mut w = j_shaped();
    w.longitudinal.max_cycles = 0;
    assert_field(
        &refused(&w),
        "longitudinal.max_cycles",
        "0 is outside [1, 100000]",
    );
}

#[test]
fn consistency_between_tables_is_checked_in_code_too() {
    // The node spacing against the rods (the FMU sets it on a loaded well).
    let mut w = j_shaped();
    w.transverse.node_spacing = 10.0;
    assert_field(
        &refused(&w),
        "transverse.node_spacing",
        "10 m is longer than a rod (9 m): couplings must fall on nodes",
    );
    // The string against the survey.
    let mut w = j_shaped();
    w.rods[0].length = 950.0;
    let e = refused(&w);
    assert_eq!(e.field.as_deref(), Some("rods[0].length"), "{e}");
    assert!(e.message.contains("950.00 m long"), "{e}");
    // The fluid against the rods.
    let mut w = j_shaped();
    w.fluid.density = 8000.0;
    assert_field(
        &refused(&w),
        "fluid.density",
        "8000 kg/m3 is not lighter than the rods (7800 kg/m3): the string would float",
    );
    // A guide thinner than its rod, and one in no string.
    let guide = GuideSpec {
        from_md: 100.0,
        to_md: 200.0,
        per_rod: 4,
        outer_diameter: 0.02,
        length: 0.1,
        wear_factor: 0.0,
    };
    let mut w = j_shaped();
    w.guides = vec![guide.clone()];
    assert_field(
        &refused(&w),
        "guides[0].outer_diameter",
        "20.0 mm is not larger than the rod (22.0 mm) it is fitted to",
    );
    w.guides[0].per_rod = 0;
    assert_field(
        &refused(&w),
        "guides[0].per_rod",
        "0 is outside [1, 100] guides per rod",
    );
    // No rods at all.
    let mut w = j_shaped();
    w.rods.clear();
    assert_field(
        &refused(&w),
        "rods",
        "no rod taper: add at least one [[rods]] table",
    );
}

#[test]
fn every_bundled_well_and_every_example_passes() {
    let wells = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../wells");
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&wells)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("well.toml").is_file())
        .collect();
    dirs.sort();
    assert!(dirs.len() >= 4, "{dirs:?}");
    for d in &dirs {
        let w = load_well(d).unwrap();
        w.validate()
            .unwrap_or_else(|e| panic!("{}: {e}", d.display()));
    }
    j_shaped().validate().unwrap();
    straight_inclined_30().unwrap().validate().unwrap();
}

#[test]
fn a_loaded_well_changed_in_code_is_checked_again() {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../wells/paper-example");
    let mut w = load_well(&d).unwrap();
    w.transverse.node_spacing = -0.5;
    assert_field(
        &refused(&w),
        "transverse.node_spacing",
        "-0.5 m must be greater than zero",
    );
}

#[test]
fn physical_limits_are_checked_in_code() {
    // A stroke longer than the rod string it moves (j_shaped: 900 m of rods).
    let mut w = j_shaped();
    w.unit.stroke = 2000.0;
    assert_field(
        &refused(&w),
        "unit.stroke",
        "2000 m is longer than the rod string (900.00 m): the stroke must not exceed the string it moves",
    );
    // A stroke as long as the string is the limit, accepted.
    w.unit.stroke = 900.0;
    w.validate().unwrap();
    // A plunger not smaller than the tubing's inner diameter (62 mm).
    let mut w = j_shaped();
    w.pump.plunger_diameter = 0.062;
    assert_field(
        &refused(&w),
        "pump.plunger_diameter",
        "0.062 m does not fit in the tubing: the plunger must be smaller than tubing.inner_diameter (0.062 m)",
    );
    w.pump.plunger_diameter = 0.0619;
    w.validate().unwrap();
}

#[test]
fn grid_spacings_have_a_floor_in_code() {
    let mut w = j_shaped();
    w.transverse.node_spacing = 0.001;
    let e = refused(&w);
    assert_eq!(e.field.as_deref(), Some("transverse.node_spacing"), "{e}");
    assert!(
        e.to_string().starts_with(
            "transverse.node_spacing: 0.001 m is finer than 0.05 m, the smallest node spacing accepted"
        ),
        "{e}"
    );
    assert_eq!(e.line, None, "{e}");
    w.transverse.node_spacing = rodwear_well::validate::MIN_NODE_SPACING;
    w.validate().unwrap();

    let mut w = j_shaped();
    w.longitudinal.segment_length = 0.001;
    let e = refused(&w);
    assert_eq!(
        e.field.as_deref(),
        Some("longitudinal.segment_length"),
        "{e}"
    );
    assert!(
        e.to_string().starts_with(
            "longitudinal.segment_length: 0.001 m is shorter than 0.5 m, the smallest segment length accepted"
        ),
        "{e}"
    );
    assert_eq!(e.line, None, "{e}");
    w.longitudinal.segment_length = rodwear_well::validate::MIN_SEGMENT_LENGTH;
    w.validate().unwrap();
}
