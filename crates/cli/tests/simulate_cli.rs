//! `rodwear simulate` end to end: outputs, determinism, bad input.

#![allow(clippy::unwrap_used)] // tests may unwrap

use std::path::{Path, PathBuf};
use std::process::Command;

fn well(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../wells")
        .join(name)
}

fn simulate(args: &[&str], out: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rodwear"))
        .arg("simulate")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn nodes_csv_is_byte_identical_on_repeated_runs() {
    let dir = tempfile::tempdir().unwrap();
    let w = well("s-shaped");
    let args = [
        w.to_str().unwrap(),
        "--cycles",
        "1",
        "--snapshot",
        "2",
        "--monitor",
        "300",
    ];
    let a = simulate(&args, &dir.path().join("a"));
    let b = simulate(&args, &dir.path().join("b"));
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    assert!(b.status.success());
    let na = std::fs::read(dir.path().join("a/nodes.csv")).unwrap();
    let nb = std::fs::read(dir.path().join("b/nodes.csv")).unwrap();
    assert_eq!(na, nb);
    let text = String::from_utf8(na).unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.starts_with("node,md_m,kind,mean_contact_force_n_per_m,max_contact_force_n_per_m,time_of_max_s,contact_fraction,contact_work_j_per_cycle"));
    assert!(!text.contains("NaN") && !text.contains("inf"));
    for f in [
        "summary.json",
        "couplings.csv",
        "rods.csv",
        "snapshot_2s.csv",
        "monitor_300m.csv",
        "contact_force.svg",
        "contact_map.svg",
    ] {
        assert!(dir.path().join("a").join(f).exists(), "{f}");
    }
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("a/summary.json")).unwrap()).unwrap();
    let t1 = &summary["models"][0]["table1"];
    assert!(t1["mean_force_n_per_m"].as_f64().unwrap() >= 0.0);
    assert!(
        t1["max_force_n_per_m"].as_f64().unwrap() >= t1["mean_force_n_per_m"].as_f64().unwrap()
    );
}

#[test]
fn model_all_writes_every_model_and_the_comparison() {
    let dir = tempfile::tempdir().unwrap();
    let w = well("s-shaped");
    let out = dir.path().join("all");
    let o = simulate(
        &[
            w.to_str().unwrap(),
            "--model",
            "all",
            "--cycles",
            "1",
            "--snapshot",
            "3",
        ],
        &out,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for m in 1..=3 {
        assert!(out.join(format!("nodes_model{m}.csv")).exists());
    }
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["models"].as_array().unwrap().len(), 3);
    assert_eq!(
        summary["comparison"]["differences"]
            .as_array()
            .unwrap()
            .len(),
        2
    );
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let w = well("s-shaped");
    let out = dir.path().join("bad");
    for args in [
        vec![w.to_str().unwrap(), "--model", "7"],
        vec![w.to_str().unwrap(), "--cycles", "0"],
        vec![w.to_str().unwrap(), "--snapshot", "99"],
        vec![w.to_str().unwrap(), "--until-periodic", "0"],
        vec![w.to_str().unwrap(), "--until-periodic", "-0.1"],
        vec!["/nonexistent/well"],
    ] {
        let o = simulate(&args, &out);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(String::from_utf8_lossy(&o.stderr).starts_with("error: "));
        assert!(!out.join("nodes.csv").exists());
    }
}

#[test]
fn a_rerun_into_the_same_folder_leaves_only_its_own_outputs() {
    // --model all with a snapshot, then model 1 alone: the per-model files and the snapshot
    // of the first run must not linger beside the second run's summary.json.
    let dir = tempfile::tempdir().unwrap();
    let w = well("s-shaped");
    let out = dir.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let w = w.to_str().unwrap();
    let o = simulate(
        &[w, "--model", "all", "--cycles", "1", "--snapshot", "1"],
        &out,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("nodes_model2.csv").exists());
    assert!(out.join("snapshot_1s_model3.svg").exists());
    let o = simulate(&[w, "--model", "1", "--cycles", "1"], &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n != ".rodwear-outputs")
        .collect();
    names.sort();
    let wrote: Vec<String> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .filter_map(|l| l.strip_prefix("wrote "))
        .map(|p| {
            Path::new(p)
                .file_name()
                .unwrap()
                .to_str()
                .unwrap()
                .to_string()
        })
        .collect();
    let mut expected = wrote.clone();
    expected.push("notes.txt".into());
    expected.sort();
    assert_eq!(names, expected);
    assert!(wrote.contains(&"nodes.csv".to_string()));
}

#[test]
fn until_periodic_runs_until_the_cycle_repeats_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let w = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../batch/tests/wells/short-build");
    let out = dir.path().join("p");
    let o = simulate(
        &[
            w.to_str().unwrap(),
            "--model",
            "1",
            "--until-periodic",
            "0.02",
        ],
        &out,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let text = summary.to_string();
    // The run says it was asked to repeat, that it did, and how close the last two cycles were.
    let find = |key: &str| -> serde_json::Value {
        fn walk(v: &serde_json::Value, key: &str) -> Option<serde_json::Value> {
            match v {
                serde_json::Value::Object(m) => m
                    .get(key)
                    .cloned()
                    .or_else(|| m.values().find_map(|x| walk(x, key))),
                serde_json::Value::Array(a) => a.iter().find_map(|x| walk(x, key)),
                _ => None,
            }
        }
        walk(&summary, key).unwrap_or_else(|| panic!("{key} not in {text}"))
    };
    assert_eq!(find("until_periodic"), serde_json::Value::Bool(true));
    assert_eq!(find("periodic_reached"), serde_json::Value::Bool(true));
    assert!(find("periodic_last_change").as_f64().unwrap() < 0.02);
    assert!(find("cycles").as_u64().unwrap() >= 3);
}

#[test]
fn repeated_snapshot_or_monitor_naming_the_same_file_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let w = well("s-shaped");
    for args in [
        ["--snapshot", "1", "--snapshot", "1.0001"],
        ["--monitor", "300", "--monitor", "300"],
    ] {
        let out = dir.path().join("out");
        let mut all = vec![w.to_str().unwrap(), "--cycles", "1"];
        all.extend(args);
        let r = simulate(&all, &out);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("same output file"), "{err}");
        assert!(!out.exists(), "{args:?}: nothing written");
    }
}
