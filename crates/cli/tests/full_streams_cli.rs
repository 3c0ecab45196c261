//! stdout and stderr that cannot be written (`>/dev/full 2>/dev/full`, a closed pipe) do not
//! make a command panic (exit status 101): its files are written and its exit status is the
//! one it would have had.

#![allow(clippy::unwrap_used)]

use std::fs::{self, File};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Run rodwear with stdout and stderr on /dev/full; its exit status.
fn on_dev_full(args: &[&str]) -> Option<i32> {
    let full = || Stdio::from(File::options().write(true).open("/dev/full").unwrap());
    Command::new(env!("CARGO_BIN_EXE_rodwear"))
        .args(args)
        .stdout(full())
        .stderr(full())
        .status()
        .unwrap()
        .code()
}

#[test]
fn commands_on_dev_full_do_not_panic() {
    if !Path::new("/dev/full").exists() {
        eprintln!("no /dev/full here: skipped");
        return;
    }
    let t = tempfile::tempdir().unwrap();
    let well = repo().join("wells/vertical");
    let well = well.to_str().unwrap();

    let out = t.path().join("trajectory");
    let code = on_dev_full(&["trajectory", well, "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "trajectory");
    assert!(out.join("trajectory.csv").is_file());

    let missing = t.path().join("no-such-well");
    let code = on_dev_full(&[
        "trajectory",
        missing.to_str().unwrap(),
        "--out",
        t.path().join("x").to_str().unwrap(),
    ]);
    assert_eq!(code, Some(2), "a bad well still exits 2");

    let manifest = t.path().join("m.toml");
    fs::write(
        &manifest,
        format!(
            "cycles = 1\n[defaults]\ntransverse.node_spacing = \"2 m\"\n\
             longitudinal.segment_length = \"10 m\"\n[[run]]\nwell = {well:?}\n"
        ),
    )
    .unwrap();
    let out = t.path().join("batch");
    let code = on_dev_full(&[
        "batch",
        manifest.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "batch");
    assert!(out.join("batch.csv").is_file());

    let merged = t.path().join("merged");
    let code = on_dev_full(&[
        "batch",
        "merge",
        out.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "batch merge");
    assert!(merged.join("batch.csv").is_file());
}
