//! `rodwear longitudinal`: outputs, determinism, and bad input (exit status 2, one clear
//! message, no partial output).
#![allow(clippy::unwrap_used)] // tests may unwrap

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_rodwear")
}

fn wells() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../wells")
}

fn run(args: &[&str]) -> Output {
    Command::new(bin()).args(args).output().unwrap()
}

/// A copy of the paper example in a temp folder with `edit` applied to well.toml.
fn edited_well(tmp: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    let dir = tmp.join("well");
    fs::create_dir_all(&dir).unwrap();
    let src = wells().join("paper-example");
    fs::copy(src.join("survey.csv"), dir.join("survey.csv")).unwrap();
    let toml = fs::read_to_string(src.join("well.toml")).unwrap();
    fs::write(dir.join("well.toml"), edit(toml)).unwrap();
    dir
}

#[test]
fn writes_cards_envelope_summary_and_plots() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let well = wells().join("paper-example");
    let o = run(&[
        "longitudinal",
        well.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--cycles",
        "3",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "cards.csv",
        "axial.csv",
        "summary.json",
        "surface_card.svg",
        "pump_card.svg",
        "axial_force.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let cards = fs::read_to_string(out.join("cards.csv")).unwrap();
    let mut lines = cards.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,polished_rod_position_m,polished_rod_load_n,pump_position_m,pump_load_n"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse::<f64>().unwrap()).collect())
        .collect();
    assert!(rows.len() >= 2000, "one period of 10 s at <= 5 ms");
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["cycles_run"], 3);
    let peak = summary["peak_polished_rod_load_n"].as_f64().unwrap();
    let min = summary["min_polished_rod_load_n"].as_f64().unwrap();
    let card_peak = rows.iter().map(|r| r[2]).fold(f64::NEG_INFINITY, f64::max);
    assert!(
        (peak - card_peak).abs() < 1e-2,
        "summary peak {peak} vs cards {card_peak}"
    );
    assert!(min < peak && min > 0.0);
    // Polished-rod positions span the 6 m stroke; the plunger stroke is shorter (stretch).
    let span = rows.iter().map(|r| r[1]).fold(0.0, f64::max);
    assert!((span - 6.0).abs() < 1e-3);
    let pump_stroke = summary["pump_stroke_m"].as_f64().unwrap();
    assert!(pump_stroke > 4.0 && pump_stroke < 6.0);
    // Energy balance reported and closed.
    assert!(
        summary["energy"]["relative_residual"]
            .as_f64()
            .unwrap()
            .abs()
            < 1e-3
    );
    // The bottom goes into effective compression (seed Fig. 4c).
    assert!(
        summary["effective_compression"]["bottom_md_m"]
            .as_f64()
            .unwrap()
            > 1300.0
    );
    let axial = fs::read_to_string(out.join("axial.csv")).unwrap();
    assert!(axial.starts_with("md_m,min_axial_force_n,max_axial_force_n,mean_axial_force_n,min_effective_force_n,max_effective_force_n,mean_effective_force_n\n"));
    let svg = fs::read_to_string(out.join("surface_card.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("Polished-rod load (kN)"));
}

#[test]
fn same_input_same_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let well = wells().join("paper-example");
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    for out in [&a, &b] {
        let o = run(&[
            "longitudinal",
            well.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--cycles",
            "2",
        ]);
        assert!(o.status.success());
    }
    for f in ["cards.csv", "axial.csv", "summary.json", "axial_force.svg"] {
        assert_eq!(
            fs::read(a.join(f)).unwrap(),
            fs::read(b.join(f)).unwrap(),
            "{f} differs"
        );
    }
}

/// Run on an edited well: expect exit status 2, a message containing each of `needles`, and
/// no output folder content.
fn expect_input_error(edit: impl Fn(String) -> String, extra: &[(&str, &str)], needles: &[&str]) {
    let tmp = tempfile::tempdir().unwrap();
    let well = edited_well(tmp.path(), edit);
    for (name, text) in extra {
        fs::write(well.join(name), text).unwrap();
    }
    let out = tmp.path().join("out");
    let o = run(&[
        "longitudinal",
        well.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    println!("{}", stderr.trim());
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    for n in needles {
        assert!(stderr.contains(n), "message should contain {n:?}: {stderr}");
    }
    let leftovers = fs::read_dir(&out).map(|d| d.count()).unwrap_or(0);
    assert_eq!(leftovers, 0, "no partial output");
}

#[test]
fn fillage_outside_zero_one_is_bad_input() {
    expect_input_error(
        |t| t.replace("fillage = 1.0", "fillage = 1.5"),
        &[],
        &["well.toml", "fillage"],
    );
    expect_input_error(
        |t| t.replace("fillage = 1.0", "fillage = 0"),
        &[],
        &["fillage"],
    );
}

#[test]
fn zero_speed_is_bad_input() {
    expect_input_error(
        |t| t.replace("speed = \"6 spm\"", "speed = \"0 spm\""),
        &[],
        &["speed"],
    );
}

fn measured(t: String) -> String {
    t.replace(
        "kind = \"harmonic\"\nstroke = \"6 m\"\nspeed = \"6 spm\"",
        "kind = \"measured\"\nposition_file = \"pr.csv\"",
    )
}

#[test]
fn measured_file_with_one_row_is_bad_input() {
    expect_input_error(
        measured,
        &[("pr.csv", "time_s,position_m\n0,0\n")],
        &["pr.csv"],
    );
}

#[test]
fn measured_motion_that_does_not_repeat_is_bad_input() {
    // Validated by the longitudinal crate: the cycle does not close.
    let csv = "time_s,position_m\n0,0\n2,2\n4,5\n5,6\n6,5.5\n8,4\n10,2.5\n";
    expect_input_error(measured, &[("pr.csv", csv)], &["pr.csv", "does not repeat"]);
}

#[test]
fn measured_motion_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let well = edited_well(tmp.path(), measured);
    let mut csv = String::from("time_s,position_m\n");
    for k in 0..=40 {
        let t = 0.25 * k as f64;
        csv.push_str(&format!(
            "{t},{}\n",
            3.0 * (1.0 - (std::f64::consts::PI * t / 5.0).cos())
        ));
    }
    fs::write(well.join("pr.csv"), csv).unwrap();
    let out = tmp.path().join("out");
    let o = run(&[
        "longitudinal",
        well.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--cycles",
        "2",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!((s["period_s"].as_f64().unwrap() - 10.0).abs() < 1e-9);
    assert!((s["polished_rod_stroke_m"].as_f64().unwrap() - 6.0).abs() < 1e-9);
}

#[test]
fn zero_cycles_and_missing_well_are_bad_input() {
    let tmp = tempfile::tempdir().unwrap();
    let well = wells().join("paper-example");
    let o = run(&[
        "longitudinal",
        well.to_str().unwrap(),
        "--out",
        tmp.path().to_str().unwrap(),
        "--cycles",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let o = run(&[
        "longitudinal",
        tmp.path().join("nope").to_str().unwrap(),
        "--out",
        tmp.path().to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn conventional_unit_well_runs() {
    // wells/3d-build-turn: a conventional unit (API 11E geometry), two tapers, a 3-D well.
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let well = wells().join("3d-build-turn");
    let o = run(&[
        "longitudinal",
        well.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--cycles",
        "3",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let stroke = s["polished_rod_stroke_m"].as_f64().unwrap();
    let cards = fs::read_to_string(out.join("cards.csv")).unwrap();
    let positions: Vec<f64> = cards
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    let max = positions.iter().copied().fold(0.0, f64::max);
    assert!(
        (max - stroke).abs() < 1e-3 * stroke,
        "card spans the geometric stroke"
    );
    // A four-bar unit is not harmonic: the bottom of the stroke is not at half the period.
    let k_bottom = (0..positions.len())
        .max_by(|&a, &b| positions[a].total_cmp(&positions[b]))
        .unwrap();
    let half = positions.len() / 2;
    assert!((k_bottom as i64 - half as i64).abs() > 10);
}
