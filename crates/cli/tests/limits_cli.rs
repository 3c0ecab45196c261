//! Issue 11: bounded work and no partial output. Each case: exit status 2, a message naming
//! the reason (and the limit or path), and nothing written.

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn well(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../wells")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn rodwear(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rodwear"))
        .args(args)
        .output()
        .unwrap()
}

/// Exit 2, one `error: ` message with every word of `needles`, no panic.
fn assert_refused(o: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.starts_with("error: "), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "expected {n:?} in {err}");
    }
}

fn files(dir: &Path) -> Vec<PathBuf> {
    match std::fs::read_dir(dir) {
        Ok(rd) => rd.map(|e| e.unwrap().path()).collect(),
        Err(_) => Vec::new(),
    }
}

#[test]
fn cycles_above_1000_are_refused_by_simulate_and_report() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("out");
    let o = out.to_str().unwrap();
    let w = well("s-shaped");
    for cmd in ["simulate", "report"] {
        for n in ["1001", "4000000000"] {
            let r = rodwear(&[cmd, &w, "--cycles", n, "--out", o]);
            assert_refused(&r, &["--cycles", n, "1000"]);
            assert!(!out.exists(), "{cmd} --cycles {n} wrote {}", out.display());
        }
    }
}

/// `rodwear simulate s-shaped ARGS --out DIR` is refused (exit 2, every word in the message)
/// and writes nothing.
fn simulate_is_refused(args: &[&str], words: &[&str]) {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("out");
    let w = well("s-shaped");
    let mut all = vec!["simulate", &w];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", out.to_str().unwrap()]);
    let r = rodwear(&all);
    assert_refused(&r, words);
    assert!(!out.exists(), "{args:?} wrote {}", out.display());
}

#[test]
fn time_step_below_the_automatic_floor_is_refused() {
    simulate_is_refused(
        &["--time-step", "1e-9"],
        &["--time-step", "smallest step", "0.00001 s"],
    );
}

#[test]
fn cycles_with_until_periodic_is_refused() {
    simulate_is_refused(
        &["--cycles", "3", "--until-periodic", "0.01"],
        &["--cycles", "--until-periodic", "cannot be used with"],
    );
}

#[test]
fn paper_comparison_naming_a_directory_is_refused_before_any_output() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("out");
    let dir = t.path().join("cmp");
    std::fs::create_dir(&dir).unwrap();
    let w = well("paper-example");
    let r = rodwear(&[
        "simulate",
        &w,
        "--model",
        "all",
        "--paper-comparison",
        dir.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_refused(
        &r,
        &["--paper-comparison", dir.to_str().unwrap(), "directory"],
    );
    assert!(!out.exists(), "wrote {:?}", files(&out));
    assert!(files(&dir).is_empty());
}

#[test]
fn batch_merge_into_one_of_its_input_shards_is_refused() {
    let t = tempfile::tempdir().unwrap();
    let a = t.path().join("a");
    let b = t.path().join("b");
    std::fs::create_dir(&a).unwrap();
    std::fs::create_dir(&b).unwrap();
    std::fs::write(a.join("batch.csv"), "shard a\n").unwrap();
    let (a_s, b_s) = (a.to_str().unwrap(), b.to_str().unwrap());
    let r = rodwear(&["batch", "merge", a_s, b_s, "--out", a_s]);
    assert_refused(&r, &["input shard", a_s]);
    assert_eq!(
        std::fs::read_to_string(a.join("batch.csv")).unwrap(),
        "shard a\n"
    );
    assert_eq!(files(&a).len(), 1);
    assert!(files(&b).is_empty());
}
