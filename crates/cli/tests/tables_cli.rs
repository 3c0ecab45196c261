//! One table type per concept: the commands that write the same table write the same header,
//! the one `rodwear_output::table` declares.
#![allow(clippy::unwrap_used)]

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use rodwear_output::table::{catalogue, TableDoc};

fn test_well() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../batch/tests/wells/short-build")
        .canonicalize()
        .unwrap()
}

fn rodwear(args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_rodwear"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn header(path: &Path) -> String {
    let text = fs::read_to_string(path).unwrap();
    text.lines().next().unwrap().to_string()
}

fn doc(file: &str) -> TableDoc {
    catalogue().into_iter().find(|t| t.file == file).unwrap()
}

fn names(t: &TableDoc, n: usize) -> String {
    t.columns[..n]
        .iter()
        .map(|c| c.name)
        .collect::<Vec<_>>()
        .join(",")
}

#[test]
fn simulate_report_and_batch_write_the_same_headers() {
    let dir = tempfile::tempdir().unwrap();
    let well = test_well();
    let w = well.to_str().unwrap();
    let sim = dir.path().join("sim");
    rodwear(&[
        "simulate",
        w,
        "--cycles",
        "1",
        "--out",
        sim.to_str().unwrap(),
    ]);
    let rep = dir.path().join("rep");
    rodwear(&[
        "report",
        w,
        "--cycles",
        "1",
        "--no-guide-comparison",
        "--out",
        rep.to_str().unwrap(),
    ]);
    let manifest = dir.path().join("m.toml");
    fs::write(
        &manifest,
        format!("cycles = 1\n[[run]]\nid = \"a\"\nwell = \"{w}\"\n"),
    )
    .unwrap();
    let batch = dir.path().join("batch");
    rodwear(&[
        "batch",
        manifest.to_str().unwrap(),
        "--out",
        batch.to_str().unwrap(),
    ]);
    let run = batch.join("runs/a");

    // Per node: simulate and batch.
    let nodes = doc("nodes.csv");
    assert_eq!(
        header(&sim.join("nodes.csv")),
        names(&nodes, nodes.columns.len())
    );
    assert_eq!(
        header(&run.join("nodes.csv")),
        header(&sim.join("nodes.csv"))
    );
    // Side loads: simulate's couplings.csv and rods.csv, batch's side_loads.csv.
    let couplings = doc("couplings.csv");
    assert_eq!(header(&sim.join("couplings.csv")), names(&couplings, 5));
    assert_eq!(header(&sim.join("rods.csv")), names(&doc("rods.csv"), 5));
    let both = header(&run.join("side_loads.csv"));
    assert!(
        both.ends_with(&names(&couplings, 5)["coupling".len()..]),
        "{both}"
    );
    // Wear by depth: report and batch (the batch without the guide columns).
    let wear = doc("wear_by_depth.csv");
    assert_eq!(header(&rep.join("wear_by_depth.csv")), names(&wear, 8));
    assert_eq!(header(&run.join("wear_by_depth.csv")), names(&wear, 8));
    // Every row has a cell per column.
    for dir in [&sim, &rep, &run] {
        for entry in fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "csv") {
                let text = fs::read_to_string(&path).unwrap();
                let n = text.lines().next().unwrap().split(',').count();
                for (i, line) in text.lines().enumerate() {
                    assert_eq!(line.split(',').count(), n, "{}:{}", path.display(), i + 1);
                }
            }
        }
    }
    // batch.csv: the documented columns around the varying inputs (none here).
    let b = doc("batch.csv");
    assert_eq!(header(&batch.join("batch.csv")), names(&b, b.columns.len()));
}
