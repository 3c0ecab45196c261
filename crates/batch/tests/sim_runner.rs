//! The real runner: overrides go through the well parser (units, validation), results are
//! deterministic, and errors point at what the user wrote.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use rodwear_batch::{Manifest, RunError, Runner, SimRunner};

fn well() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/wells/short-build")
}

fn manifest(runs: &str) -> Manifest {
    let text = format!("cycles = 1\n{runs}");
    Manifest::parse_toml(&text, Path::new("m.toml"), &well()).unwrap()
}

fn metrics(m: &Manifest, i: usize) -> rodwear_batch::RunMetrics {
    let r = SimRunner::new();
    let p = r.prepare(&m.runs[i]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    r.execute(&m.runs[i], p.payload, dir.path()).unwrap()
}

#[test]
fn an_override_equal_to_the_wells_value_in_any_unit_changes_nothing() {
    // The well says stroke = "2 m"; "2000 mm" and "78.74015748031496 in" are the same length
    // to the parser. Speed "12 spm" = "0.2 Hz".
    let m = manifest(
        "[[run]]\nwell = \".\"\n\
         [[run]]\nid = \"mm\"\nwell = \".\"\nunit.stroke = \"2000 mm\"\nunit.speed = \"0.2 Hz\"\n\
         [[run]]\nid = \"longer\"\nwell = \".\"\nunit.stroke = \"3 m\"\n",
    );
    let base = metrics(&m, 0);
    let same = metrics(&m, 1);
    assert_eq!(
        base, same,
        "bit-identical: the override only respells the well's values"
    );
    let longer = metrics(&m, 2);
    assert_ne!(base, longer);
    // A longer stroke at the same speed slides more per year: the tubing wears out sooner.
    assert!(
        longer.tubing_life_years < base.tubing_life_years,
        "{longer:?} vs {base:?}"
    );
    // Fingerprint text: the resolved well.toml and the survey it read.
    let p = SimRunner::new().prepare(&m.runs[1]).unwrap();
    assert!(p.inputs.contains("stroke = \"2000 mm\""), "{}", p.inputs);
    assert!(
        p.inputs
            .contains("--- survey.csv ---\nmd_m,inc_deg,azi_deg"),
        "{}",
        p.inputs
    );
}

#[test]
fn override_errors_name_the_manifest_line_and_well_errors_the_well() {
    let m = manifest(
        "[[run]]\nid = \"bare\"\nwell = \".\"\nunit.stroke = 2\n\
         [[run]]\nid = \"taper\"\nwell = \".\"\nrods.1.diameter = \"19 mm\"\n\
         [[run]]\nid = \"gone\"\nwell = \"no-such-well\"\n",
    );
    let r = SimRunner::new();
    let err = |i: usize| match r.prepare(&m.runs[i]) {
        Err(RunError::Input(e)) => e,
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("run {i} should fail"),
    };
    let e = err(0);
    assert_eq!(
        (e.file.as_path(), e.line),
        (Path::new("m.toml"), Some(5)),
        "{e}"
    );
    assert_eq!(e.field.as_deref(), Some("unit.stroke"));
    // One taper only: rods.1 does not exist (0-based, as the parser's messages).
    let e = err(1);
    assert_eq!(e.line, Some(9), "{e}");
    assert!(e.message.contains("out of range"), "{e}");
    let e = err(2);
    assert!(
        e.to_string().contains("no-such-well") && e.to_string().contains("m.toml:10"),
        "{e}"
    );
}

#[test]
fn a_key_no_well_has_is_a_manifest_error() {
    let m = manifest("[[run]]\nwell = \".\"\n[run.sweep]\n\"transverse.modle\" = [1, 2]\n");
    let e = SimRunner::new().check(&m).unwrap_err();
    assert_eq!(e.line, Some(5), "{e}");
    assert!(e.message.starts_with("unknown key"), "{e}");
    let ok = manifest("[[run]]\nwell = \".\"\n[run.sweep]\n\"transverse.model\" = [1, 3]\n");
    SimRunner::new().check(&ok).unwrap();
}

#[test]
fn doubling_the_wear_factors_halves_the_life_and_changes_nothing_else() {
    // Archard / White-Dawson: groove area grows linearly with the wear factor, and the
    // allowed groove is fixed, so the life is inversely proportional to it. The dynamics do
    // not depend on wear: loads must be bit-identical. (Defaults: 2e-10 1/psi.)
    let m = manifest(
        "[[run]]\nwell = \".\"\n\
         [[run]]\nid = \"soft\"\nwell = \".\"\n\
         wear.tubing_wear_factor = \"4e-10 1/psi\"\nwear.rod_body_wear_factor = \"4e-10 1/psi\"\n",
    );
    let base = metrics(&m, 0);
    let soft = metrics(&m, 1);
    assert!(base.tubing_life_years.is_finite() && base.tubing_life_years > 0.0);
    let ratio = base.tubing_life_years / soft.tubing_life_years;
    assert!((ratio - 2.0).abs() < 1e-9, "life ratio {ratio}");
    assert_eq!(base.critical_md_m, soft.critical_md_m);
    assert_eq!(
        base.peak_polished_rod_load_n.to_bits(),
        soft.peak_polished_rod_load_n.to_bits()
    );
    assert_eq!(
        base.max_side_load_n.to_bits(),
        soft.max_side_load_n.to_bits()
    );
}

#[test]
fn an_override_that_makes_the_well_invalid_is_an_error_naming_the_override() {
    // Valid TOML and a valid length, but longer than a rod: the checks of Well::validate
    // (run by the parser on the overridden text) refuse it, at the manifest line.
    let m =
        manifest("[[run]]\nid = \"coarse\"\nwell = \".\"\ntransverse.node_spacing = \"100 m\"\n");
    let e = match SimRunner::new().prepare(&m.runs[0]) {
        Err(RunError::Input(e)) => e,
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("a node spacing of 100 m was accepted"),
    };
    assert_eq!(
        (e.file.as_path(), e.line, e.field.as_deref()),
        (
            Path::new("m.toml"),
            Some(5),
            Some("transverse.node_spacing")
        ),
        "{e}"
    );
    assert!(
        e.message.starts_with("\"100 m\" is longer than a rod") && e.message.contains("overriding"),
        "{e}"
    );
}

#[test]
fn overrides_past_the_limits_are_refused_at_once_naming_the_override() {
    // A 1e-300 m node spacing once got the process OOM-killed; a stroke longer than the string
    // (274 m) ran with exit 0. Both are refused by the parser's checks at the manifest line.
    let m = manifest(
        "[[run]]\nid = \"fine\"\nwell = \".\"\ntransverse.node_spacing = \"1e-300 m\"\n\
         [[run]]\nid = \"seg\"\nwell = \".\"\nlongitudinal.segment_length = \"1 mm\"\n\
         [[run]]\nid = \"long\"\nwell = \".\"\nunit.stroke = \"2000 m\"\n\
         [[run]]\nid = \"wide\"\nwell = \".\"\npump.plunger_diameter = \"3 in\"\n",
    );
    let cases = [
        (
            5,
            "transverse.node_spacing",
            "\"1e-300 m\" is finer than 0.05 m",
        ),
        (
            9,
            "longitudinal.segment_length",
            "\"1 mm\" is shorter than 0.5 m",
        ),
        (
            13,
            "unit.stroke",
            "\"2000 m\" is longer than the rod string",
        ),
        (
            17,
            "pump.plunger_diameter",
            "\"3 in\" does not fit in the tubing",
        ),
    ];
    for (i, (line, field, words)) in cases.into_iter().enumerate() {
        let t0 = std::time::Instant::now();
        let e = match SimRunner::new().prepare(&m.runs[i]) {
            Err(RunError::Input(e)) => e,
            Err(e) => panic!("{e}"),
            Ok(_) => panic!("run {i} ({field}) was accepted"),
        };
        assert!(t0.elapsed().as_secs() < 5, "{field}: {:?}", t0.elapsed());
        assert_eq!(
            (e.file.as_path(), e.line, e.field.as_deref()),
            (Path::new("m.toml"), Some(line), Some(field)),
            "{e}"
        );
        assert!(e.message.starts_with(words), "{e}");
    }
}

/// A run folder of an older marker format (no `ran_with` in run.json) gives its settings
/// back from its summary.json: what the run ran with, the model of the override included.
#[test]
fn the_settings_of_a_run_folder_are_read_back_from_its_summary() {
    let m = manifest("[[run]]\nwell = \".\"\n\"transverse.model\" = 2\n");
    let r = SimRunner::new();
    let p = r.prepare(&m.runs[0]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let metrics = r.execute(&m.runs[0], p.payload, dir.path()).unwrap();
    assert_eq!(metrics.settings.model, 2);
    assert_eq!(metrics.settings.cycles_run, 1);
    assert!(metrics.settings.time_step_s > 0.0 && metrics.settings.period_s > 0.0);
    assert_eq!(r.settings_in(dir.path()), Some(metrics.settings));
    std::fs::write(dir.path().join("summary.json"), "{\"model\": 2}").unwrap();
    assert_eq!(r.settings_in(dir.path()), None);
}
