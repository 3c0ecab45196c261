//! `rodwear trajectory` end to end: outputs, and every kind of bad input exits 2 with one
//! message naming file, line and field, writing nothing.

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn rodwear(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rodwear"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const SURVEY: &str = "md_m,inc_deg,azi_deg\n0,0,0\n300,0,0\n400,10,45\n800,10,45\n1000,12,50\n";

/// The minimal well.toml of `rodwear_well::examples`, named "t" (its lines one below).
static WELL: std::sync::LazyLock<String> = std::sync::LazyLock::new(|| {
    format!(
        "name = \"t\"\n{}",
        rodwear_well::examples::MINIMAL_WELL_TOML
    )
});

/// A temporary well folder with the given well.toml and survey.csv (None: no file).
fn well(toml: Option<&str>, survey: Option<&str>) -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    if let Some(t) = toml {
        std::fs::write(d.path().join("well.toml"), t).unwrap();
    }
    if let Some(s) = survey {
        std::fs::write(d.path().join("survey.csv"), s).unwrap();
    }
    d
}

/// Run `rodwear trajectory` on a bad well: exit status 2, one `error:` line naming the file
/// (and line and field where given), no output folder.
fn bad(dir: &Path, file: &str, line: Option<usize>, field: Option<&str>, words: &str) {
    let out = dir.join("out");
    let (code, stdout, stderr) = rodwear(&[
        "trajectory",
        dir.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "stderr: {stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "one message expected: {stderr}");
    let msg = lines[0];
    let mut expect = format!("error: {}", dir.join(file).display());
    if let Some(l) = line {
        expect.push_str(&format!(":{l}"));
    }
    expect.push_str(": ");
    if let Some(f) = field {
        expect.push_str(&format!("{f}: "));
    }
    assert!(msg.starts_with(&expect), "\n got: {msg}\nwant: {expect}...");
    assert!(msg.contains(words), "{msg} should say {words:?}");
    assert!(stdout.is_empty());
    assert!(
        !out.exists() || std::fs::read_dir(&out).unwrap().next().is_none(),
        "output written"
    );
}

#[test]
fn writes_the_trajectory_of_the_paper_well() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("o");
    let w = repo().join("wells/paper-example");
    let (code, _, stderr) = rodwear(&[
        "trajectory",
        w.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "md_m,north_m,east_m,tvd_m,inc_deg,azi_deg,dls_deg_per_30m,curvature_per_m,torsion_per_m"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    // 0 to 1400 m every 1 m.
    assert_eq!(rows.len(), 1401);
    assert!(rows
        .iter()
        .all(|r| r.len() == 9 && r.iter().all(|x| x.is_finite())));
    // Vertical top; 6 deg/30 m build between 350 and 470 m.
    assert!(rows[100][1].abs() < 1e-9 && (rows[100][3] - 100.0).abs() < 1e-9);
    assert!((rows[400][6] - 6.0).abs() < 1e-6, "{:?}", rows[400]);
    assert!((rows[400][7] - 6f64.to_radians() / 30.0).abs() < 1e-6);
    for f in ["stations.csv", "plan_view.svg", "vertical_section.svg"] {
        let t = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(!t.is_empty(), "{f}");
    }
    // Deterministic: a second run writes the same bytes.
    let out2 = d.path().join("o2");
    rodwear(&[
        "trajectory",
        w.to_str().unwrap(),
        "--out",
        out2.to_str().unwrap(),
    ]);
    for f in [
        "trajectory.csv",
        "stations.csv",
        "plan_view.svg",
        "vertical_section.svg",
    ] {
        assert_eq!(
            std::fs::read(out.join(f)).unwrap(),
            std::fs::read(out2.join(f)).unwrap(),
            "{f}"
        );
    }
}

#[test]
fn spacing_takes_a_unit_and_the_well_toml_path_works() {
    let d = well(Some(WELL.as_str()), Some(SURVEY));
    let out = d.path().join("o");
    let toml = d.path().join("well.toml");
    let (code, _, stderr) = rodwear(&[
        "trajectory",
        toml.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--spacing",
        "100 ft",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let mds: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    // 0, 30.48, ..., 975.36, then the last station at 1000 m.
    assert_eq!(mds.len(), 34);
    assert!((mds[1] - 30.48).abs() < 1e-9 && (mds[33] - 1000.0).abs() < 1e-9);
    let (code, _, stderr) = rodwear(&[
        "trajectory",
        toml.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--spacing",
        "5",
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("--spacing") && stderr.contains("no unit"),
        "{stderr}"
    );
}

#[test]
fn azimuth_360_and_minus_10_are_normalised() {
    let d = well(
        Some(WELL.as_str()),
        Some("md_m,inc_deg,azi_deg\n0,0,0\n300,5,360\n600,10,-10\n1000,10,-10\n"),
    );
    let out = d.path().join("o");
    let (code, _, stderr) = rodwear(&[
        "trajectory",
        d.path().to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let st = std::fs::read_to_string(out.join("stations.csv")).unwrap();
    let azi: Vec<f64> = st
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
        .collect();
    assert!(
        azi[1].abs() < 1e-9 && (azi[2] - 350.0).abs() < 1e-9,
        "{azi:?}"
    );
    let tr = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    for l in tr.lines().skip(1) {
        let a: f64 = l.split(',').nth(5).unwrap().parse().unwrap();
        assert!((0.0..360.0).contains(&a), "{l}");
    }
}

#[test]
fn missing_well_toml() {
    let d = well(None, Some(SURVEY));
    bad(d.path(), "well.toml", None, None, "not found");
}

#[test]
fn missing_survey_file() {
    let d = well(Some(WELL.as_str()), None);
    bad(d.path(), "survey.csv", None, None, "not found");
}

#[test]
fn missing_column() {
    let d = well(Some(WELL.as_str()), Some("md_m,inc_deg\n0,0\n1000,0\n"));
    bad(
        d.path(),
        "survey.csv",
        Some(1),
        Some("azi"),
        "missing column",
    );
}

#[test]
fn unknown_column() {
    let d = well(
        Some(WELL.as_str()),
        Some("md_m,inc_deg,azimuth\n0,0,0\n1000,0,0\n"),
    );
    bad(
        d.path(),
        "survey.csv",
        Some(1),
        Some("azimuth"),
        "unknown column",
    );
}

#[test]
fn non_numeric_cell() {
    let d = well(
        Some(WELL.as_str()),
        Some("md_m,inc_deg,azi_deg\n0,0,0\n\n# comment\n500,five,0\n1000,0,0\n"),
    );
    bad(
        d.path(),
        "survey.csv",
        Some(5),
        Some("inc_deg"),
        "not a number",
    );
}

#[test]
fn nan_cell() {
    let d = well(
        Some(WELL.as_str()),
        Some("md_m,inc_deg,azi_deg\n0,0,0\n500,0,NaN\n1000,0,0\n"),
    );
    bad(
        d.path(),
        "survey.csv",
        Some(3),
        Some("azi_deg"),
        "not a finite number",
    );
}

#[test]
fn md_not_increasing() {
    let d = well(
        Some(WELL.as_str()),
        Some("md_m,inc_deg,azi_deg\n0,0,0\n350,0,0\n350,1,0\n1000,1,0\n"),
    );
    bad(
        d.path(),
        "survey.csv",
        Some(4),
        Some("md_m"),
        "350 m is not greater than the previous station (350 m)",
    );
}

#[test]
fn inclination_outside_0_180() {
    let d = well(
        Some(WELL.as_str()),
        Some("md_m,inc_deg,azi_deg\n0,0,0\n500,-2,0\n1000,0,0\n"),
    );
    bad(
        d.path(),
        "survey.csv",
        Some(3),
        Some("inc_deg"),
        "outside [0, 180]",
    );
    let d = well(
        Some(WELL.as_str()),
        Some("md_ft,inc_rad,azi_deg\n0,0,0\n2000,3.2,0\n4000,3.2,0\n"),
    );
    bad(
        d.path(),
        "survey.csv",
        Some(3),
        Some("inc_rad"),
        "outside [0, 180]",
    );
}

#[test]
fn quantity_without_unit() {
    let d = well(
        Some(&WELL.replace("diameter = \"22 mm\"", "diameter = \"22\"")),
        Some(SURVEY),
    );
    bad(
        d.path(),
        "well.toml",
        Some(7),
        Some("rods[0].diameter"),
        "\"22\" has no unit",
    );
    let d = well(
        Some(&WELL.replace("diameter = \"22 mm\"", "diameter = 22")),
        Some(SURVEY),
    );
    bad(
        d.path(),
        "well.toml",
        Some(7),
        Some("rods[0].diameter"),
        "has no unit",
    );
}

#[test]
fn quantity_with_unknown_unit() {
    let d = well(
        Some(&WELL.replace("stroke = \"3 m\"", "stroke = \"3 furlong\"")),
        Some(SURVEY),
    );
    bad(
        d.path(),
        "well.toml",
        Some(16),
        Some("unit.stroke"),
        "unknown unit",
    );
    let d = well(
        Some(&WELL.replace("stroke = \"3 m\"", "stroke = \"3 psi\"")),
        Some(SURVEY),
    );
    bad(
        d.path(),
        "well.toml",
        Some(16),
        Some("unit.stroke"),
        "is a unit of pressure",
    );
}

#[test]
fn unknown_key() {
    let d = well(
        Some(&WELL.replace("rod_length = \"9 m\"", "rod_lenght = \"9 m\"")),
        Some(SURVEY),
    );
    bad(
        d.path(),
        "well.toml",
        Some(9),
        Some("rods[0].rod_lenght"),
        "unknown key",
    );
}

#[test]
fn rod_string_longer_than_survey() {
    let d = well(
        Some(&WELL.replace("length = \"900 m\"", "length = \"1200 m\"")),
        Some(SURVEY),
    );
    bad(
        d.path(),
        "well.toml",
        Some(8),
        Some("rods[0].length"),
        "the survey",
    );
}

#[test]
fn physically_impossible_geometry() {
    // Coupling larger than the tubing bore.
    let d = well(
        Some(&WELL.replace(
            "coupling_diameter = \"46 mm\"",
            "coupling_diameter = \"64 mm\"",
        )),
        Some(SURVEY),
    );
    bad(
        d.path(),
        "well.toml",
        Some(10),
        Some("rods[0].coupling_diameter"),
        "does not fit in the tubing",
    );
    // Negative wear factor.
    let t = format!("{}\n[wear]\ntubing_wear_factor = \"-1e-10 1/psi\"\n", *WELL);
    let d = well(Some(&t), Some(SURVEY));
    bad(
        d.path(),
        "well.toml",
        Some(20),
        Some("wear.tubing_wear_factor"),
        "must not be negative",
    );
}
