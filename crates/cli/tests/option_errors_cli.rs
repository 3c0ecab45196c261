//! Bad command-line values: exit status 2, one message naming the option, nothing written.
//! Negative values must reach rodwear's own checks (not clap's "unexpected argument").

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::Command;

fn well(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../wells")
        .join(name)
}

fn rodwear(args: &[&str], out: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rodwear"))
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

/// Exit 2, a single `error: ` line containing `needle`, no Rust panic, and no --out folder.
fn assert_input_error(args: &[&str], needle: &str) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = rodwear(args, &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.starts_with("error: "), "{args:?}: {err}");
    assert!(
        err.contains(needle),
        "{args:?}: expected {needle:?} in {err}"
    );
    assert!(!err.contains("unexpected argument"), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(!out.exists(), "{args:?}: wrote {}", out.display());
}

#[test]
fn monitor_below_the_pump_is_rejected() {
    // The s-shaped string is 2400 + 3100 + 500 ft = 1676.4 m long.
    let w = well("s-shaped");
    assert_input_error(
        &["simulate", w.to_str().unwrap(), "--monitor", "5000"],
        "--monitor 5000: below the pump",
    );
}

#[test]
fn unstable_time_step_is_bad_input() {
    let w = well("s-shaped");
    assert_input_error(
        &[
            "simulate",
            w.to_str().unwrap(),
            "--time-step",
            "1",
            "--cycles",
            "1",
        ],
        "stability limit",
    );
}

#[test]
fn negative_values_reach_rodwears_checks() {
    let w = well("s-shaped");
    let w = w.to_str().unwrap();
    assert_input_error(&["simulate", w, "--snapshot", "-1"], "--snapshot -1");
    assert_input_error(&["simulate", w, "--monitor", "-5"], "--monitor -5");
    assert_input_error(&["simulate", w, "--time-step", "-0.001"], "--time-step");
    assert_input_error(&["report", w, "--year", "-1"], "--year -1");
    assert_input_error(
        &["report", w, "--guide-threshold", "-200 lbf"],
        "--guide-threshold",
    );
    assert_input_error(&["trajectory", w, "--spacing", "-1 m"], "--spacing");
    assert_input_error(&["longitudinal", w, "--cycles", "-1"], "--cycles");
    let m = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../batches/throughput.toml");
    let m = m.to_str().unwrap();
    assert_input_error(&["batch", m, "--shard", "-1/3"], "--shard -1/3");
    assert_input_error(&["batch", m, "--jobs", "-1"], "--jobs");
}

#[test]
fn paper_comparison_is_only_for_the_paper_example_well() {
    // The seed's Tables 1 and 3 belong to its example well; beside any other well's
    // numbers they would mislead.
    let w = well("s-shaped");
    let dir = tempfile::tempdir().unwrap();
    let md = dir.path().join("cmp.md");
    assert_input_error(
        &[
            "simulate",
            w.to_str().unwrap(),
            "--model",
            "all",
            "--paper-comparison",
            md.to_str().unwrap(),
        ],
        "--paper-comparison",
    );
    assert!(!md.exists());
}
