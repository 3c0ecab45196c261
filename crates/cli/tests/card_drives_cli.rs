//! `rodwear simulate --card FILE`: a measured card's diagnostic drives the transverse models.
//! The predictive model's own surface card of a deviated, tapered well, given as the measured
//! card, must give back the predictive run's wear life and critical depth: the diagnostic
//! recovers the axial force along the string (to 2 % of the peak, crates/card tests), and the
//! wear follows it.
#![allow(clippy::unwrap_used)] // tests may unwrap

use std::path::{Path, PathBuf};
use std::process::Command;

use rodwear_longitudinal::{run_to_periodic, CycleOptions};
use rodwear_well::{load_well, Trajectory};

fn well() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../wells/s-shaped")
}

/// The model's surface card, every 5th record, with time, position up from the bottom in m.
fn write_card(path: &Path) {
    let w = load_well(&well()).unwrap();
    let traj = Trajectory::from_survey(&w.survey).unwrap();
    let cycle = run_to_periodic(&w, &traj, &CycleOptions::from_well(&w)).unwrap();
    let mut s = String::from("time_s,position_m,load_n\n");
    for k in (0..cycle.len()).step_by(5) {
        let (u, prl, _, _) = cycle.snapshot_scalars(k);
        let t = cycle.times()[k];
        s.push_str(&format!("{t:.6},{:.6},{prl:.3}\n", cycle.stroke() - u));
    }
    std::fs::write(path, s).unwrap();
}

fn simulate(out: &Path, card: Option<&Path>) -> serde_json::Value {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_rodwear"));
    cmd.arg("simulate")
        .arg(well())
        .args(["--cycles", "2", "--out"])
        .arg(out);
    if let Some(c) = card {
        cmd.arg("--card").arg(c);
    }
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn the_models_own_card_gives_back_the_models_wear_life() {
    let dir = tempfile::tempdir().unwrap();
    let card = dir.path().join("card.csv");
    write_card(&card);
    let predicted = simulate(&dir.path().join("model"), None);
    let measured = simulate(&dir.path().join("card"), Some(&card));
    assert_eq!(predicted["axial_loading"], "predictive");
    assert_eq!(measured["axial_loading"], "card diagnostic");
    assert!(measured["card_file"]
        .as_str()
        .unwrap()
        .ends_with("card.csv"));
    assert!(predicted["card_file"].is_null());
    let life = |s: &serde_json::Value| {
        s["models"][0]["wear"]["tubing_life_years"]
            .as_f64()
            .unwrap()
    };
    let md = |s: &serde_json::Value| s["models"][0]["wear"]["critical_md_m"].as_f64().unwrap();
    let (a, b) = (life(&predicted), life(&measured));
    println!("tubing life: predictive {a:.4} years, from the card {b:.4} years");
    // The side load scales with the axial force, which the diagnostic recovers to 2 % of its
    // peak; the wear rate goes with the side load: 5 % on the life.
    assert!((b / a - 1.0).abs() < 0.05, "{a} vs {b}");
    // The same groove: within one rod joint (25 ft).
    assert!(
        (md(&predicted) - md(&measured)).abs() <= 7.62,
        "{} vs {}",
        md(&predicted),
        md(&measured)
    );
}

#[test]
fn a_bad_card_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let card = dir.path().join("card.csv");
    std::fs::write(&card, "time_s,position_m,load_n\n0,0,1000\n1,1,2000\n").unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_rodwear"))
        .arg("simulate")
        .arg(well())
        .arg("--card")
        .arg(&card)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("card.csv:") && err.contains("20"), "{err}");
    assert!(!out.exists());
    let missing = dir.path().join("none.csv");
    let o = Command::new(env!("CARGO_BIN_EXE_rodwear"))
        .arg("simulate")
        .arg(well())
        .arg("--card")
        .arg(&missing)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("none.csv"), "{err}");
}

#[test]
fn report_with_a_card_says_what_drove_the_wear() {
    let dir = tempfile::tempdir().unwrap();
    let card = dir.path().join("card.csv");
    write_card(&card);
    let out = dir.path().join("rep");
    let o = Command::new(env!("CARGO_BIN_EXE_rodwear"))
        .arg("report")
        .arg(well())
        .args(["--cycles", "2", "--no-guide-comparison", "--card"])
        .arg(&card)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["axial_loading"], "card diagnostic");
    assert!(s["card_file"].as_str().unwrap().ends_with("card.csv"));
    // The comparison of the model's own card with the model: almost no difference.
    assert!(s["card"]["rms_difference_percent"].as_f64().unwrap() < 1.0);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("driven by the measured surface card"),
        "headline"
    );
    assert!(html.contains("Surface card: measured and predictive model"));
    // One card, one well.
    let o = Command::new(env!("CARGO_BIN_EXE_rodwear"))
        .arg("report")
        .arg(well())
        .arg(well())
        .arg("--card")
        .arg(&card)
        .arg("--out")
        .arg(dir.path().join("two"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--card"));
}

/// Loads a hundred times the model's on s-shaped: the downward march diverges. That is the
/// card's fault (a load cell in the wrong unit, another well's card): exit 2 naming the card,
/// no output, for `card` and `simulate` alike.
#[test]
fn a_card_the_string_cannot_produce_is_bad_input_naming_the_card() {
    let dir = tempfile::tempdir().unwrap();
    let card = dir.path().join("card.csv");
    write_card(&card);
    let text = std::fs::read_to_string(&card).unwrap();
    let mut lines = text.lines();
    let mut scaled = format!("{}\n", lines.next().unwrap());
    for l in lines {
        let c: Vec<&str> = l.split(',').collect();
        let load: f64 = c[2].parse().unwrap();
        scaled.push_str(&format!("{},{},{:.1}\n", c[0], c[1], 100.0 * load));
    }
    std::fs::write(&card, scaled).unwrap();
    for cmd in ["card", "simulate"] {
        let out = dir.path().join(cmd);
        let o = Command::new(env!("CARGO_BIN_EXE_rodwear"))
            .arg(cmd)
            .arg(well())
            .arg("--card")
            .arg(&card)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {err}");
        assert!(
            err.contains("card.csv") && err.contains("not a card this rod string can produce"),
            "{cmd}: {err}"
        );
        assert!(!out.exists(), "{cmd} wrote output");
    }
}
