//! `rodwear batch` end to end with the real simulation, on a short deviated test well
//! (crates/batch/tests/wells/short-build, ~0.1 s a run).
#![allow(clippy::unwrap_used)]

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rodwear"))
}

fn test_well() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../batch/tests/wells/short-build")
        .canonicalize()
        .unwrap()
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().unwrap()
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// A manifest of `n_speeds` x 2 models on the test well.
fn manifest(dir: &Path, name: &str, extra: &str, speeds: &[&str]) -> PathBuf {
    let list: Vec<String> = speeds.iter().map(|s| format!("\"{s}\"")).collect();
    let m = dir.join(name);
    fs::write(
        &m,
        format!(
            "cycles = 1\n[defaults]\ntransverse.node_spacing = \"1 m\"\n{extra}\n\
             [[run]]\nid = \"design\"\nwell = \"{}\"\n[run.sweep]\ntransverse.model = [1, 3]\n\
             unit.speed = [{}]\n",
            test_well().display(),
            list.join(", ")
        ),
    )
    .unwrap();
    m
}

/// batch.csv as rows without `wall_time_s`; `skipped` read as `ok` when asked.
fn table(path: &Path, skipped_as_ok: bool) -> Vec<Vec<String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let h = r.headers().unwrap().clone();
    let wall = h.iter().position(|c| c == "wall_time_s").unwrap();
    let mut rows = vec![h
        .iter()
        .filter(|c| *c != "wall_time_s")
        .map(String::from)
        .collect::<Vec<_>>()];
    for rec in r.records() {
        let rec = rec.unwrap();
        rows.push(
            rec.iter()
                .enumerate()
                .filter(|(i, _)| *i != wall)
                .map(|(_, c)| {
                    if skipped_as_ok && c == "skipped" {
                        "ok".into()
                    } else {
                        c.to_string()
                    }
                })
                .collect(),
        );
    }
    rows
}

fn col(rows: &[Vec<String>], name: &str) -> usize {
    rows[0].iter().position(|c| c == name).unwrap()
}

/// The files of every run folder, byte for byte (run.json holds the wall time: left out).
fn run_files(out: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files = Vec::new();
    let mut dirs: Vec<PathBuf> = fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    dirs.sort();
    for d in dirs {
        let mut names: Vec<String> = fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n != "run.json")
            .collect();
        names.sort();
        for n in names {
            files.push((
                format!("{}/{n}", d.file_name().unwrap().to_string_lossy()),
                fs::read(d.join(&n)).unwrap(),
            ));
        }
    }
    files
}

#[test]
fn jobs_1_and_2_and_three_shards_give_the_same_table() {
    let t = tempfile::tempdir().unwrap();
    let m = manifest(t.path(), "m.toml", "", &["8 spm", "12 spm", "16 spm"]);
    let m = m.to_str().unwrap();
    let o1 = t.path().join("j1");
    let o2 = t.path().join("j2");
    let r1 = run(&["batch", m, "--jobs", "1", "--out", o1.to_str().unwrap()]);
    assert!(r1.status.success(), "{}", text(&r1));
    let r2 = run(&["batch", m, "--jobs", "2", "--out", o2.to_str().unwrap()]);
    assert!(r2.status.success(), "{}", text(&r2));
    let a = table(&o1.join("batch.csv"), false);
    assert_eq!(a, table(&o2.join("batch.csv"), false));
    assert_eq!(run_files(&o1), run_files(&o2), "run folders byte-identical");
    // 6 runs, inputs that differ as columns, physical results present.
    assert_eq!(a.len(), 7);
    assert_eq!(a[0][3..5], ["transverse.model", "unit.speed"]);
    let life = col(&a, "tubing_life_years");
    let prl = col(&a, "peak_polished_rod_load_n");
    for row in &a[1..] {
        assert_eq!(row[col(&a, "status")], "ok");
        let l: f64 = row[life].parse().unwrap();
        assert!(l > 0.0, "{row:?}");
        // Peak polished-rod load above the buoyant string weight (~274 m of 22 mm rod).
        let p: f64 = row[prl].parse().unwrap();
        assert!(p > 274.0 * 2.97 * 9.81 * (1.0 - 1000.0 / 7850.0), "{row:?}");
    }
    // Faster pumping at the same stroke: more sliding per year, shorter life (model 1 rows).
    let l = |i: usize| a[i][life].parse::<f64>().unwrap();
    assert!(l(1) > l(3), "8 spm {} vs 16 spm {}", l(1), l(3));
    // Stderr shows progress and a summary.
    let err = String::from_utf8_lossy(&r1.stderr);
    assert!(
        err.contains("[6/6]") && err.contains("6 ok, 0 failed"),
        "{err}"
    );

    let mut dirs = Vec::new();
    for k in 1..=3 {
        let d = t.path().join(format!("s{k}"));
        let shard = format!("{k}/3");
        let r = run(&["batch", m, "--shard", &shard, "--out", d.to_str().unwrap()]);
        assert!(r.status.success(), "{}", text(&r));
        assert_eq!(
            table(&d.join("batch.csv"), false).len(),
            3,
            "2 runs per shard"
        );
        dirs.push(d.to_str().unwrap().to_string());
    }
    let merged = t.path().join("merged");
    let mut args = vec!["batch", "merge"];
    args.extend(dirs.iter().map(String::as_str));
    args.extend(["--out", merged.to_str().unwrap()]);
    let r = run(&args);
    assert!(r.status.success(), "{}", text(&r));
    assert_eq!(table(&merged.join("batch.csv"), false), a);
    // A missing shard is refused (exit 2).
    let r = run(&[
        "batch",
        "merge",
        &dirs[0],
        &dirs[2],
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(2), "{}", text(&r));
    assert!(text(&r).contains("2 of 6 runs"), "{}", text(&r));
}

fn count_done(out: &Path) -> usize {
    fs::read_dir(out.join("runs")).map_or(0, |d| d.count())
}

/// Start a batch, wait until `at_least` runs are complete, interrupt it with `signal`.
fn interrupt(m: &str, out: &Path, at_least: usize, signal: &str) {
    let mut child = bin()
        .args(["batch", m, "--jobs", "1", "--out", out.to_str().unwrap()])
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while count_done(out) < at_least {
        assert!(Instant::now() < deadline, "no progress");
        assert!(
            child.try_wait().unwrap().is_none(),
            "batch ended before the kill"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    if signal == "KILL" {
        child.kill().unwrap();
    } else {
        let s = Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(s.success());
    }
    let status = child.wait().unwrap();
    assert!(!status.success(), "the batch was interrupted");
}

#[test]
fn sigint_and_sigkill_part_way_then_rerun_completes_cleanly() {
    let t = tempfile::tempdir().unwrap();
    // 16 slower runs (2 cycles, 0.5 m nodes): the batch is caught part way.
    let speeds = [
        "6 spm", "7 spm", "8 spm", "9 spm", "10 spm", "11 spm", "12 spm", "13 spm",
    ];
    let m = manifest(
        t.path(),
        "m.toml",
        "transverse.node_spacing = \"0.5 m\"",
        &speeds,
    );
    let text_m = fs::read_to_string(&m).unwrap().replace(
        "cycles = 1\n[defaults]\ntransverse.node_spacing = \"1 m\"\n",
        "cycles = 2\n[defaults]\n",
    );
    fs::write(&m, text_m).unwrap();
    let m = m.to_str().unwrap();
    let out = t.path().join("out");

    interrupt(m, &out, 2, "INT");
    let after_int = count_done(&out);
    assert!(!out.join("batch.csv").exists());
    interrupt(m, &out, after_int + 2, "KILL");
    let after_kill = count_done(&out);
    assert!(after_kill < 16, "part way: {after_kill}");

    let r = run(&["batch", m, "--jobs", "2", "--out", out.to_str().unwrap()]);
    assert!(r.status.success(), "{}", text(&r));
    let resumed = table(&out.join("batch.csv"), false);
    let status = col(&resumed, "status");
    let skipped = resumed[1..]
        .iter()
        .filter(|r| r[status] == "skipped")
        .count();
    assert_eq!(
        skipped, after_kill,
        "every complete run reused, none recomputed"
    );
    assert!(!out.join(".staging").exists() && !out.join(".lock").exists());

    let clean = t.path().join("clean");
    let r = run(&["batch", m, "--jobs", "2", "--out", clean.to_str().unwrap()]);
    assert!(r.status.success(), "{}", text(&r));
    assert_eq!(
        table(&out.join("batch.csv"), true),
        table(&clean.join("batch.csv"), false)
    );
    assert_eq!(run_files(&out), run_files(&clean), "no corrupt run folder");
    assert_eq!(resumed.len(), 17, "16 runs, none twice");
}

#[test]
fn a_broken_well_fails_alone_and_is_reported() {
    let t = tempfile::tempdir().unwrap();
    // A copy of the test well whose survey goes back up.
    let broken = t.path().join("broken");
    fs::create_dir_all(&broken).unwrap();
    fs::copy(test_well().join("well.toml"), broken.join("well.toml")).unwrap();
    fs::write(
        broken.join("survey.csv"),
        "md_m,inc_deg,azi_deg\n0,0,0\n100,0,0\n90,5,0\n300,10,0\n",
    )
    .unwrap();
    let m = t.path().join("m.toml");
    fs::write(
        &m,
        format!(
            "cycles = 1\n[defaults]\ntransverse.node_spacing = \"1 m\"\n\
             [[run]]\nwell = \"{w}\"\n\
             [[run]]\nwell = \"broken\"\n\
             [[run]]\nid = \"no-unit\"\nwell = \"{w}\"\nunit.stroke = 5\n\
             [[run]]\nid = \"slow\"\nwell = \"{w}\"\nunit.speed = \"8 spm\"\n",
            w = test_well().display()
        ),
    )
    .unwrap();
    let out = t.path().join("out");
    let r = run(&["batch", m.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(1), "{}", text(&r));
    let rows = table(&out.join("batch.csv"), false);
    let (st, err) = (col(&rows, "status"), col(&rows, "error"));
    let statuses: Vec<&str> = rows[1..].iter().map(|r| r[st].as_str()).collect();
    assert_eq!(statuses, ["ok", "failed", "failed", "ok"]);
    // The survey's own file and line; the override's manifest line.
    assert!(rows[2][err].contains("survey.csv:4"), "{}", rows[2][err]);
    assert!(
        rows[3][err].contains("m.toml:11") && rows[3][err].contains("unit.stroke"),
        "{}",
        rows[3][err]
    );
    let all = text(&r);
    assert!(all.contains("2 of 4 runs failed"), "{all}");
    assert!(all.contains("failed: run 2 broken"), "{all}");
    assert_eq!(count_done(&out), 2);
}

#[test]
fn manifest_errors_stop_the_batch_with_file_and_line() {
    let t = tempfile::tempdir().unwrap();
    let w = test_well();
    let cases = [
        // syntax
        (
            format!(
                "[[run]]\nwell = \"{}\"\nunit.speed == 1\n[[run]]\n",
                w.display()
            ),
            "m.toml:3",
        ),
        // a sweep over a key that no well.toml has
        (
            format!(
                "[[run]]\nwell = \"{}\"\n[run.sweep]\ntransverse.modle = [1, 2]\n",
                w.display()
            ),
            "m.toml:4",
        ),
        // an empty sweep
        (
            format!(
                "[[run]]\nwell = \"{}\"\nsweep.unit.speed = []\n",
                w.display()
            ),
            "m.toml:3",
        ),
    ];
    for (manifest, expect) in cases {
        let m = t.path().join("m.toml");
        fs::write(&m, &manifest).unwrap();
        let out = t.path().join("out");
        let r = run(&["batch", m.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(r.status.code(), Some(2), "{manifest}\n{}", text(&r));
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(err.contains(expect), "{manifest}\n{err}");
        assert!(!out.exists(), "a bad manifest writes nothing");
    }
    let r = run(&["batch", "x.toml", "--shard", "4/3"]);
    assert_eq!(r.status.code(), Some(2));
    let r = run(&["batch", "x.toml", "--jobs", "0"]);
    assert_eq!(r.status.code(), Some(2));
}
