//! `rodwear batch` run summaries are valid, typed JSON: the tubing life is a number, or null
//! where no wear is predicted (as in `rodwear report`'s summary.json), never a string.

#![allow(clippy::unwrap_used)] // tests may unwrap

use std::path::Path;
use std::process::Command;

#[test]
fn run_summary_life_is_a_number_or_null() {
    let dir = tempfile::tempdir().unwrap();
    let wells = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../wells");
    let manifest = dir.path().join("m.toml");
    std::fs::write(
        &manifest,
        format!(
            "cycles = 1\n[defaults]\ntransverse.node_spacing = \"2 m\"\n\
             [[run]]\nid = \"v\"\nwell = {:?}\n[[run]]\nid = \"s\"\nwell = {:?}\n",
            wells.join("vertical").to_str().unwrap(),
            wells.join("s-shaped").to_str().unwrap()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_rodwear"))
        .args(["batch", manifest.to_str().unwrap(), "--jobs", "1", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = |id: &str| -> serde_json::Value {
        let p = out.join("runs").join(id).join("summary.json");
        serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    };
    // The vertical well has no side load, so no wear: null, not "inf".
    let v = summary("v");
    assert!(
        v["tubing_life_years"].is_null(),
        "{}",
        v["tubing_life_years"]
    );
    // run.json, the completion marker, follows the same convention (null, not "inf").
    let marker: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("runs/v/run.json")).unwrap())
            .unwrap();
    assert!(marker["tubing_life_years"].is_null(), "{marker}");
    // The s-shaped well wears: a positive finite number, the same as batch.csv's.
    let s = summary("s");
    let life = s["tubing_life_years"].as_f64().unwrap();
    assert!(life.is_finite() && life > 0.0);
    let csv = std::fs::read_to_string(out.join("batch.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "tubing_life_years")
        .unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows[0][col], "inf");
    // Both round-trip exactly (shortest formatting).
    assert_eq!(
        rows[1][col].parse::<f64>().unwrap().to_bits(),
        life.to_bits()
    );
}
