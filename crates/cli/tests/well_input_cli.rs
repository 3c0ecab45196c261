//! Well files a user can get wrong that the parsers or the simulation must turn into exit
//! status 2 with one message naming the file, line and field, writing nothing.

#![allow(clippy::unwrap_used)] // tests may unwrap

use std::path::{Path, PathBuf};
use std::process::Command;

/// A copy of the paper-example well in `dir` with `edit` applied to its well.toml.
fn edited_well(dir: &Path, edit: impl Fn(&str) -> String) -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../wells/paper-example");
    let w = dir.join("w");
    std::fs::create_dir_all(&w).unwrap();
    std::fs::copy(src.join("survey.csv"), w.join("survey.csv")).unwrap();
    let toml = std::fs::read_to_string(src.join("well.toml")).unwrap();
    let edited = edit(&toml);
    assert_ne!(edited, toml, "the edit changed nothing");
    std::fs::write(w.join("well.toml"), edited).unwrap();
    w
}

/// 1-based line of the first line of well.toml starting with `key`.
fn line_of(well: &Path, key: &str) -> usize {
    let t = std::fs::read_to_string(well.join("well.toml")).unwrap();
    t.lines().position(|l| l.starts_with(key)).unwrap() + 1
}

fn run(cmd: &str, well: &Path, out: &Path) -> (Option<i32>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_rodwear"))
        .args([cmd, well.to_str().unwrap(), "--cycles", "1", "--out"])
        .arg(out)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn rod_joint_longer_than_its_taper_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let w = edited_well(dir.path(), |t| {
        t.replacen("rod_length = \"9 m\"", "rod_length = \"2000 m\"", 1)
    });
    let line = line_of(&w, "rod_length");
    for cmd in ["longitudinal", "simulate"] {
        let out = dir.path().join(cmd);
        let (code, err) = run(cmd, &w, &out);
        assert_eq!(code, Some(2), "{cmd}: {err}");
        assert!(
            err.starts_with("error: ")
                && err.contains(&format!("well.toml:{line}: rods[0].rod_length")),
            "{cmd}: {err}"
        );
        assert!(err.contains("longer than the taper"), "{cmd}: {err}");
        assert!(!out.exists(), "{cmd} wrote output");
    }
}

#[test]
fn node_spacing_too_fine_for_the_explicit_step_is_bad_input() {
    // 1 cm nodes: the RK4 limit (proportional to spacing squared) falls far below the
    // accepted minimum step. That is the user's choice of node_spacing, not a failed run.
    let dir = tempfile::tempdir().unwrap();
    let w = edited_well(dir.path(), |t| {
        t.replacen("node_spacing = \"0.5 m\"", "node_spacing = \"1 cm\"", 1)
    });
    for cmd in ["simulate", "report"] {
        let out = dir.path().join(cmd);
        let (code, err) = run(cmd, &w, &out);
        assert_eq!(code, Some(2), "{cmd}: {err}");
        let last = err.lines().last().unwrap();
        assert!(
            last.starts_with("error: ") && last.contains("node_spacing"),
            "{cmd}: {err}"
        );
        assert!(!err.contains("panicked"), "{cmd}: {err}");
        assert!(!out.exists(), "{cmd} wrote output");
    }
}

#[test]
fn a_short_taper_without_a_joint_length_is_one_joint() {
    // A 2 m pony-rod taper that leaves rod_length at its default (7.62 m) is accepted: the
    // check above is for a joint length written longer than its taper.
    let dir = tempfile::tempdir().unwrap();
    let w = edited_well(dir.path(), |t| {
        t.replacen(
            "[pump]",
            "[[rods]]\ndiameter = \"22 mm\"\nlength = \"2 m\"\ncoupling_diameter = \"46 mm\"\n\n[pump]",
            1,
        )
    });
    let out = dir.path().join("traj");
    let o = Command::new(env!("CARGO_BIN_EXE_rodwear"))
        .args(["trajectory", w.to_str().unwrap(), "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("trajectory.csv").exists());
}

/// `simulate` and `report` refuse the well at once: exit 2, one message naming well.toml, the
/// line of `key` and `field`, containing `words`, and no output written.
fn refused_at_once(w: &Path, dir: &Path, key: &str, field: &str, words: &[&str]) {
    let line = line_of(w, key);
    for cmd in ["simulate", "report"] {
        let out = dir.join(cmd);
        let t0 = std::time::Instant::now();
        let (code, err) = run(cmd, w, &out);
        assert_eq!(code, Some(2), "{cmd}: {err}");
        let last = err.lines().last().unwrap();
        assert!(
            last.starts_with("error: ") && last.contains(&format!("well.toml:{line}: {field}: ")),
            "{cmd}: {err}"
        );
        for word in words {
            assert!(last.contains(word), "{cmd}: {word:?} not in {err}");
        }
        assert!(!out.exists(), "{cmd} wrote output");
        assert!(t0.elapsed().as_secs() < 10, "{cmd} took {:?}", t0.elapsed());
    }
}

#[test]
fn a_stroke_longer_than_the_rod_string_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let w = edited_well(dir.path(), |t| {
        t.replacen("stroke = \"6 m\"", "stroke = \"2000 m\"", 1)
    });
    refused_at_once(
        &w,
        dir.path(),
        "stroke",
        "unit.stroke",
        &["\"2000 m\"", "longer than the rod string (1305.00 m)"],
    );
}

#[test]
fn a_plunger_wider_than_the_tubing_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let w = edited_well(dir.path(), |t| {
        t.replacen(
            "plunger_diameter = \"38.1 mm\"",
            "plunger_diameter = \"70 mm\"",
            1,
        )
    });
    refused_at_once(
        &w,
        dir.path(),
        "plunger_diameter",
        "pump.plunger_diameter",
        &[
            "\"70 mm\"",
            "does not fit in the tubing",
            "tubing.inner_diameter (\"62 mm\")",
        ],
    );
}

#[test]
fn a_node_spacing_below_the_floor_is_refused_at_once() {
    // 1 mm took ~17 s to fail and 1e-300 m exhausted memory: both are refused before any work.
    for spacing in ["1 mm", "1e-300 m", "4.9 cm"] {
        let dir = tempfile::tempdir().unwrap();
        let w = edited_well(dir.path(), |t| {
            t.replacen(
                "node_spacing = \"0.5 m\"",
                &format!("node_spacing = \"{spacing}\""),
                1,
            )
        });
        refused_at_once(
            &w,
            dir.path(),
            "node_spacing",
            "transverse.node_spacing",
            &[
                &format!("\"{spacing}\" is finer than 0.05 m"),
                "smallest node spacing accepted",
            ],
        );
    }
}

#[test]
fn a_segment_length_below_the_floor_is_refused_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let w = edited_well(dir.path(), |t| {
        t.replacen(
            "[transverse]",
            "[longitudinal]\nsegment_length = \"1 mm\"\n\n[transverse]",
            1,
        )
    });
    refused_at_once(
        &w,
        dir.path(),
        "segment_length",
        "longitudinal.segment_length",
        &[
            "\"1 mm\" is shorter than 0.5 m",
            "smallest segment length accepted",
        ],
    );
}
