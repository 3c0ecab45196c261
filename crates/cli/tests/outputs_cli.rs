//! Issue 11, output folders: a `--out` that is a file is bad input for every command; a rerun
//! into the same folder replaces rodwear's own earlier files and nothing else; leftover
//! staging folders of any name are removed once a day old; an absurd pumping speed is refused
//! at once, naming the file, line and key.

#![allow(clippy::unwrap_used)] // tests may unwrap

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, SystemTime};

fn well(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../wells")
        .join(name)
}

fn rodwear(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rodwear"))
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Every entry of `dir`, sorted (hidden ones included).
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    v.sort();
    v
}

/// Every command that takes `--out`, with the arguments before it (all valid).
fn commands(tmp: &Path) -> Vec<Vec<String>> {
    let w = well("paper-example").display().to_string();
    let manifest = tmp.join("m.toml");
    fs::write(
        &manifest,
        format!("cycles = 1\n[[run]]\nwell = \"{}\"\n", w.replace('\\', "/")),
    )
    .unwrap();
    let m = manifest.display().to_string();
    let shard = tmp.join("shard").display().to_string();
    [
        vec!["trajectory", &w],
        vec!["longitudinal", &w, "--cycles", "1"],
        vec!["simulate", &w, "--cycles", "1"],
        vec!["report", &w, "--cycles", "1"],
        vec!["batch", &m],
        vec!["batch", "merge", &shard],
    ]
    .into_iter()
    .map(|a| a.into_iter().map(String::from).collect())
    .collect()
}

#[test]
fn an_out_that_is_a_file_is_bad_input_for_every_command() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("results");
    fs::write(&file, "not a folder").unwrap();
    for (target, words) in [
        (
            file.clone(),
            format!("--out {}: is a file, not a folder", file.display()),
        ),
        (
            file.join("deeper"),
            format!("{} is a file, not a folder", file.display()),
        ),
    ] {
        for mut args in commands(tmp.path()) {
            args.extend(["--out".to_string(), target.display().to_string()]);
            let refs: Vec<&str> = args.iter().map(String::as_str).collect();
            let o = rodwear(&refs);
            let err = stderr(&o);
            assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
            assert!(err.contains(&words), "{args:?}: {err}");
            assert_eq!(err.lines().count(), 1, "{args:?}: one message: {err}");
            assert!(o.stdout.is_empty(), "{args:?}");
            assert_eq!(fs::read_to_string(&file).unwrap(), "not a folder");
        }
    }
    // Nothing was written beside the file either (no shard, no staging folder).
    assert_eq!(names(tmp.path()), ["m.toml", "results"]);
}

#[test]
fn a_paper_comparison_under_a_file_is_refused_before_anything_is_written() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("docs");
    fs::write(&file, "x").unwrap();
    let out = tmp.path().join("out");
    let cmp = file.join("cmp.md");
    let w = well("paper-example");
    let o = rodwear(&[
        "simulate",
        w.to_str().unwrap(),
        "--model",
        "all",
        "--cycles",
        "1",
        "--paper-comparison",
        cmp.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--paper-comparison"), "{}", stderr(&o));
    assert!(!out.exists());
}

fn simulate(out: &Path, extra: &[&str]) -> Output {
    let w = well("paper-example");
    let mut args = vec!["simulate", w.to_str().unwrap(), "--cycles", "1"];
    args.extend_from_slice(extra);
    args.extend(["--out", out.to_str().unwrap()]);
    let o = rodwear(&args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    o
}

fn wrote(o: &Output) -> Vec<String> {
    let mut v: Vec<String> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .filter_map(|l| l.strip_prefix("wrote "))
        .map(|p| {
            let name = Path::new(p).file_name().unwrap();
            name.to_str().unwrap().to_string()
        })
        .collect();
    v.sort();
    v
}

#[test]
fn a_rerun_replaces_rodwears_own_files_and_keeps_the_users() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    fs::create_dir(&out).unwrap();
    // The user's own files, one named like a snapshot output: rodwear never wrote them here.
    fs::write(out.join("notes.txt"), "my notes").unwrap();
    fs::write(out.join("snapshot_9s.csv"), "my own table").unwrap();
    let first = simulate(&out, &["--snapshot", "1", "--snapshot", "2.5"]);
    assert!(wrote(&first).contains(&"snapshot_2p5s.csv".to_string()));
    let second = simulate(&out, &["--snapshot", "3"]);
    let second_files = wrote(&second);
    assert!(second_files.contains(&"snapshot_3s.csv".to_string()));
    // The first run's snapshots are gone (they do not look current beside the new
    // summary.json); the user's files are untouched; nothing else is there.
    let mut expected = second_files.clone();
    expected.extend([
        ".rodwear-outputs".to_string(),
        "notes.txt".to_string(),
        "snapshot_9s.csv".to_string(),
    ]);
    expected.sort();
    assert_eq!(names(&out), expected);
    assert_eq!(
        fs::read_to_string(out.join("notes.txt")).unwrap(),
        "my notes"
    );
    assert_eq!(
        fs::read_to_string(out.join("snapshot_9s.csv")).unwrap(),
        "my own table"
    );
    // The record lists exactly the second run's files.
    let record = fs::read_to_string(out.join(".rodwear-outputs")).unwrap();
    let mut listed: Vec<&str> = record
        .lines()
        .skip(1)
        .map(|l| l.strip_prefix("simulate\t").unwrap())
        .collect();
    listed.sort_unstable();
    assert_eq!(record.lines().next(), Some("rodwear-outputs/1"));
    assert_eq!(listed, second_files);
    // Another command into the same folder leaves simulate's files (the default `--out` is
    // the same folder for every command) ...
    let w = well("paper-example");
    let o = rodwear(&[
        "trajectory",
        w.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("trajectory.csv").exists());
    assert!(out.join("snapshot_3s.csv").exists() && out.join("nodes.csv").exists());
    // ... and simulate's rerun removes only its own.
    simulate(&out, &[]);
    assert!(!out.join("snapshot_3s.csv").exists());
    assert!(out.join("trajectory.csv").exists());
    assert!(out.join("notes.txt").exists() && out.join("snapshot_9s.csv").exists());
}

/// Set the modification time of folder `dir` to `age` ago.
fn age_folder(dir: &Path, age: Duration) {
    let f = fs::File::open(dir).unwrap();
    f.set_modified(SystemTime::now() - age).unwrap();
}

#[test]
fn staging_folders_without_a_pid_are_removed_once_a_day_old() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let old = out.join(".rodwear-staging-Ab3xYz"); // the format before the pid
    let odd = out.join(".rodwear-staging-not-a-pid");
    let fresh = out.join(".rodwear-staging-Qw9rTy");
    for d in [&old, &odd, &fresh] {
        fs::create_dir_all(d).unwrap();
        fs::write(d.join("nodes.csv"), "half written").unwrap();
    }
    let day = Duration::from_secs(25 * 3600);
    age_folder(&old, day);
    age_folder(&odd, day);
    let w = well("paper-example");
    let o = rodwear(&[
        "trajectory",
        w.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!old.exists(), "{:?}", names(&out));
    assert!(!odd.exists(), "{:?}", names(&out));
    // Touched within the day: perhaps a live writer's; kept.
    assert!(fresh.join("nodes.csv").exists());
}

#[test]
fn an_absurd_pumping_speed_is_refused_at_once_naming_file_line_and_key() {
    let tmp = tempfile::tempdir().unwrap();
    let w = tmp.path().join("w");
    fs::create_dir(&w).unwrap();
    let src = well("paper-example");
    for f in ["well.toml", "survey.csv"] {
        fs::copy(src.join(f), w.join(f)).unwrap();
    }
    let text = fs::read_to_string(w.join("well.toml")).unwrap();
    let line = text.lines().position(|l| l == "speed = \"6 spm\"").unwrap() + 1;
    fs::write(
        w.join("well.toml"),
        text.replace("speed = \"6 spm\"", "speed = \"1e6 spm\""),
    )
    .unwrap();
    let out = tmp.path().join("out");
    for cmd in ["longitudinal", "simulate"] {
        let o = rodwear(&[cmd, w.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {err}");
        assert!(
            err.contains(&format!("well.toml:{line}: unit.speed")),
            "{cmd}: {err}"
        );
        assert!(
            err.contains("40 spm") && !err.contains("diverged"),
            "{cmd}: {err}"
        );
        assert!(!out.exists(), "{cmd}: no output");
    }
}
