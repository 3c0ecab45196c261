//! Issue 11: run.json writes an infinite life as `null` (as summary.json), format `/2` markers
//! (text metrics) are still reused; manifest `cycles` is bounded; a merge into one of its own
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
    assert_eq!(idle["format"], "rodwear-batch-run/3");
    assert!(idle["tubing_life_years"].is_null(), "{idle}");
    let worn = marker(&out, "worn");
    assert_eq!(worn["tubing_life_years"].as_f64(), Some(100.0 / 24.0));
    assert_eq!(worn["critical_md_m"].as_f64(), Some(500.0));
    for v in [&idle, &worn] {
        assert!(!v.to_string().contains("\"inf\""), "{v}");
    }

    // A marker of format /2 (metrics as text, "inf" for an infinite life) is reused, not
    // recomputed; an empty text is read as no value.
    for (id, life, md) in [("idle", "inf", "400"), ("worn", "4.166666666666667", "500")] {
        let mut v = marker(&out, id);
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
