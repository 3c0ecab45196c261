//! Issue 11: run.json writes an infinite life as `null` (as summary.json), format `/2` and
//! `/3` markers (text metrics, no settings) are still reused where the runner can read the
//! settings back; manifest `cycles` is bounded; a merge into one of its own
//! input shards is refused.
#![allow(clippy::unwrap_used)]

mod common;

use std::fs;
use std::path::Path;

use common::{write_well, FakeRunner};
use rodwear_batch::{
    merge, run_batch, BatchError, BatchOptions, Manifest, Quiet, RunStatus, Shard,
};

fn opts() -> BatchOptions {
    BatchOptions {
        jobs: 1,
        shard: Shard::ALL,
        force: false,
    }
}

/// Two runs: "worn" (finite life) and "idle" (stroke 0: nothing wears, infinite life).
fn two_runs(dir: &Path) -> Manifest {
    write_well(dir, "w", 4.0, 6.0, 1000.0);
    write_well(dir, "z", 0.0, 6.0, 800.0);
    let m = dir.join("m.toml");
    fs::write(
        &m,
        "cycles = 1\n[[run]]\nid = \"worn\"\nwell = \"w\"\n[[run]]\nid = \"idle\"\nwell = \"z\"\n",
    )
    .unwrap();
    Manifest::load(&m).unwrap()
}

fn marker(out: &Path, id: &str) -> serde_json::Value {
    let text = fs::read_to_string(out.join("runs").join(id).join("run.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn run_json_writes_an_infinite_life_as_null_and_reads_format_2_markers() {
    let t = tempfile::tempdir().unwrap();
    let m = two_runs(t.path());
    let out = t.path().join("out");
    let o = run_batch(&m, &FakeRunner::new(0), &out, &opts(), &Quiet).unwrap();
    assert!(o.records.iter().all(|r| r.status == RunStatus::Ok));
    let idle = marker(&out, "idle");
    assert_eq!(idle["format"], "rodwear-batch-run/4");
    assert!(idle["tubing_life_years"].is_null(), "{idle}");
    let worn = marker(&out, "worn");
    assert_eq!(worn["tubing_life_years"].as_f64(), Some(100.0 / 24.0));
    assert_eq!(worn["critical_md_m"].as_f64(), Some(500.0));
    for v in [&idle, &worn] {
        assert!(!v.to_string().contains("\"inf\""), "{v}");
    }

    // A marker of format /2 (metrics as text, "inf" for an infinite life, no `ran_with`) is
    // reused, not recomputed, its settings read back by the runner; an empty text is read as
    // no value.
    for (id, life, md) in [("idle", "inf", "400"), ("worn", "4.166666666666667", "500")] {
        let mut v = marker(&out, id);
        assert!(v["ran_with"].is_object(), "{v}");
        v.as_object_mut().unwrap().remove("ran_with");
        v["format"] = "rodwear-batch-run/2".into();
        v["tubing_life_years"] = life.into();
        v["critical_md_m"] = md.into();
        let peak = v["peak_polished_rod_load_n"].as_f64().unwrap();
        v["peak_polished_rod_load_n"] = format!("{peak}").into();
        let side = v["max_side_load_n"].as_f64().unwrap();
        v["max_side_load_n"] = format!("{side}").into();
        let p = out.join("runs").join(id).join("run.json");
        fs::write(p, serde_json::to_vec_pretty(&v).unwrap()).unwrap();
    }
    let runner = FakeRunner::new(0);
    let again = run_batch(&m, &runner, &out, &opts(), &Quiet).unwrap();
    assert_eq!(runner.executed(), 0);
    assert!(again.records.iter().all(|r| r.status == RunStatus::Skipped));
    let metrics = |rs: &[rodwear_batch::RunRecord]| -> Vec<_> {
        rs.iter().map(|r| r.metrics.unwrap()).collect()
    };
    assert_eq!(metrics(&again.records), metrics(&o.records));
    assert!(again.records[1]
        .metrics
        .as_ref()
        .unwrap()
        .tubing_life_years
        .is_infinite());
}

#[test]
fn manifest_cycles_above_1000_are_refused_with_the_limit() {
    let t = tempfile::tempdir().unwrap();
    write_well(t.path(), "w", 4.0, 6.0, 1000.0);
    let p = t.path().join("m.toml");
    let ok = Manifest::parse_toml("cycles = 1000\n[[run]]\nwell = \"w\"\n", &p, t.path());
    assert!(ok.is_ok());
    for text in [
        "cycles = 1001\n[[run]]\nwell = \"w\"\n",
        "[[run]]\nwell = \"w\"\ncycles = 4000000000\n",
    ] {
        let e = Manifest::parse_toml(text, &p, t.path()).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("cycles") && msg.contains("1000"), "{msg}");
    }
    let csv = t.path().join("m.csv");
    fs::write(&csv, "well,cycles\nw,5000\n").unwrap();
    let msg = Manifest::load(&csv).unwrap_err().to_string();
    assert!(msg.contains("m.csv:2") && msg.contains("1000"), "{msg}");
}

#[test]
fn merge_into_one_of_its_own_shards_is_refused_and_leaves_it_untouched() {
    let t = tempfile::tempdir().unwrap();
    let m = two_runs(t.path());
    let mut dirs = Vec::new();
    for k in 1..=2 {
        let d = t.path().join(format!("shard-{k}"));
        let o = BatchOptions {
            shard: Shard { part: k, count: 2 },
            ..opts()
        };
        run_batch(&m, &FakeRunner::new(0), &d, &o, &Quiet).unwrap();
        dirs.push(d);
    }
    let before = fs::read(dirs[0].join("batch.csv")).unwrap();
    // Also through another spelling of the same folder.
    for out in [dirs[0].clone(), t.path().join("shard-2/../shard-1")] {
        let e = merge(&dirs, &out, false).unwrap_err();
        assert!(
            matches!(&e, BatchError::Input(i) if i.message.contains("input shard")),
            "{e}"
        );
        assert!(e.to_string().contains("shard-1"), "{e}");
    }
    assert_eq!(fs::read(dirs[0].join("batch.csv")).unwrap(), before);
    merge(&dirs, &t.path().join("merged"), false).unwrap();
}

/// A `/3` marker has no `ran_with`: the run is reused where the runner reads its settings
/// back from the folder, recomputed where it cannot, and batch.csv has the settings of every
/// run either way.
#[test]
fn a_format_3_marker_without_settings_is_reused_or_recomputed_never_left_blank() {
    let t = tempfile::tempdir().unwrap();
    let m = two_runs(t.path());
    let out = t.path().join("out");
    let first = run_batch(&m, &FakeRunner::new(0), &out, &opts(), &Quiet).unwrap();
    for id in ["worn", "idle"] {
        let mut v = marker(&out, id);
        v.as_object_mut().unwrap().remove("ran_with");
        v["format"] = "rodwear-batch-run/3".into();
        let dir = out.join("runs").join(id);
        if id == "idle" {
            // Nothing to read the settings back from: this run must be recomputed.
            fs::remove_file(dir.join("settings.json")).unwrap();
            let files = v["files"].as_array_mut().unwrap();
            files.retain(|f| f["path"] != "settings.json");
        }
        fs::write(dir.join("run.json"), serde_json::to_vec_pretty(&v).unwrap()).unwrap();
    }
    let runner = FakeRunner::new(0);
    let again = run_batch(&m, &runner, &out, &opts(), &Quiet).unwrap();
    assert_eq!(runner.executed(), 1);
    assert_eq!(again.records[0].status, RunStatus::Skipped);
    assert_eq!(again.records[1].status, RunStatus::Ok);
    for (a, b) in again.records.iter().zip(&first.records) {
        assert_eq!(a.metrics, b.metrics);
    }
    // The recomputed run's marker is of today's format, with its settings.
    let idle = marker(&out, "idle");
    assert_eq!(idle["format"], "rodwear-batch-run/4");
    assert_eq!(idle["ran_with"]["model"], 1);
    let csv = fs::read_to_string(out.join("batch.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|c| *c == name).unwrap();
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells[col("model")], "1", "{line}");
        assert_eq!(cells[col("cycles_run")], "1", "{line}");
        assert_eq!(cells[col("period_s")], "10", "{line}");
    }
}
