//! `rodwear report` facts that depend on the well, not on the paper example: the critical
//! depths are one rod joint of *this* string apart, and a largest side load of zero has no MD.

#![allow(clippy::unwrap_used)] // tests may unwrap

use std::path::{Path, PathBuf};
use std::process::Command;

fn well(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../wells")
        .join(name)
}

fn report(name: &str, out: &Path) -> (serde_json::Value, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_rodwear"))
        .args(["report", well(name).to_str().unwrap(), "--cycles", "1"])
        .arg("--no-guide-comparison")
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    (serde_json::from_str(&s).unwrap(), html)
}

#[test]
fn critical_depths_are_one_joint_of_this_string_apart() {
    // s-shaped: 25 ft (7.62 m) rods, not the paper example's 9 m.
    let dir = tempfile::tempdir().unwrap();
    let (s, html) = report("s-shaped", dir.path());
    let sep = s["critical_depths_separation_m"].as_f64().unwrap();
    assert!((sep - 25.0 * 0.3048).abs() < 1e-3, "separation {sep}");
    assert!(html.contains("at least one rod joint"));
    assert!(!html.contains("9 m (one rod)"));
    let mds: Vec<f64> = s["critical_depths"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["md_m"].as_f64().unwrap())
        .collect();
    assert!(mds.len() >= 2, "{mds:?}");
    for (i, a) in mds.iter().enumerate() {
        for b in &mds[i + 1..] {
            assert!(
                (a - b).abs() >= sep - 1e-6,
                "{a} and {b} closer than {sep} m"
            );
        }
    }
}

#[test]
fn no_md_for_a_zero_largest_side_load() {
    let dir = tempfile::tempdir().unwrap();
    let (s, html) = report("vertical", dir.path());
    let load = s["max_side_load_per_coupling_n"].as_f64().unwrap();
    let md = &s["max_side_load_md_m"];
    if load > 0.0 {
        // Some contact: the depth is on the string.
        let md = md.as_f64().unwrap();
        assert!(md > 0.0 && md < 1200.0, "{md}");
    } else {
        assert!(md.is_null(), "zero side load placed at {md}");
        assert!(html.contains("no coupling touching the tubing"));
    }
}
