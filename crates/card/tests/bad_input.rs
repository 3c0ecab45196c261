//! Bad card inputs: each check gives its error naming the file, the line and the column;
//! and the conventions of a good card (units, position reference, time placement, warnings).
#![allow(clippy::unwrap_used)]

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use rodwear_card::{card_warnings, parse_card, string_weights, TimePlacement, MIN_SAMPLES};
use rodwear_well::units::{INCH, LBF};
use rodwear_well::{load_well, InputError, PumpingUnit, UnitKind, Well};

fn unit() -> PumpingUnit {
    // 6 m stroke at 6 strokes/min (the paper example's unit): period 10 s.
    PumpingUnit {
        kind: UnitKind::Harmonic,
        stroke: 6.0,
        speed: 0.1,
    }
}

/// A good card: n samples of a harmonic stroke of `stroke_in` inches from the bottom, load
/// in lbf, with or without time. Header on line 2 (a comment first), sample k on line k + 3.
fn card_text(n: usize, stroke_in: f64, with_time: bool) -> String {
    let mut s = String::from("# test card\n");
    s.push_str(if with_time {
        "time_s,position_in,load_lbf\n"
    } else {
        "position_in,load_lbf\n"
    });
    for k in 0..n {
        let ph = 2.0 * PI * k as f64 / n as f64;
        let pos = 0.5 * stroke_in * (1.0 - ph.cos());
        let load = 10_000.0 + 3_000.0 * ph.sin();
        if with_time {
            s.push_str(&format!("{},{pos},{load}\n", 10.0 * k as f64 / n as f64));
        } else {
            s.push_str(&format!("{pos},{load}\n"));
        }
    }
    s
}

const STROKE_IN: f64 = 6.0 / INCH;

fn parse(text: &str) -> Result<rodwear_card::SurfaceCard, InputError> {
    parse_card(text, Path::new("card.csv"), &unit())
}

fn check(e: InputError, line: usize, field: &str, words: &str) {
    assert_eq!(e.file, PathBuf::from("card.csv"), "{e}");
    assert_eq!(e.line, Some(line), "{e}");
    assert_eq!(e.field.as_deref(), Some(field), "{e}");
    assert!(e.message.contains(words), "{e}");
    let shown = e.to_string();
    assert!(
        shown.starts_with(&format!("card.csv:{line}: {field}: ")),
        "{shown}"
    );
}

#[test]
fn good_card_in_field_units_without_time() {
    let c = parse(&card_text(200, STROKE_IN, false)).unwrap();
    assert_eq!(c.placement, TimePlacement::UniformInTime);
    assert_eq!(c.len(), 200);
    assert!((c.period - 10.0).abs() < 1e-12);
    assert!(
        (c.time[100] - 5.0).abs() < 1e-12,
        "uniform in time over the unit's period"
    );
    assert!((c.stroke() - 6.0).abs() < 1e-9, "inches to metres");
    assert!((c.load[50] - 13_000.0 * LBF).abs() < 1e-6, "lbf to N");
    // From the bottom: the first sample (phase 0) is the bottom of the stroke.
    assert!(c.position[0].abs() < 1e-12);
    assert_eq!(c.lines[0], 3);
}

#[test]
fn position_from_top_and_repeated_closing_sample() {
    let mut text =
        card_text(100, STROKE_IN, true).replacen("# test card", "# position_from = \"top\"", 1);
    // Close the cycle with a repeat of the first sample at t = 10 s.
    text.push_str("10,0,10000\n");
    let c = parse(&text).unwrap();
    assert_eq!(c.len(), 100, "the repeated closing sample is dropped");
    assert!((c.period - 10.0).abs() < 1e-12);
    // Measured from the top, the first sample (0 in) is the top: up from the bottom = stroke.
    assert!((c.position[0] - 6.0).abs() < 1e-9);
    let d = c.displacement_down();
    assert!(d[0].abs() < 1e-9, "top of the stroke is u = 0");
}

#[test]
fn too_few_samples() {
    let n = MIN_SAMPLES - 1;
    let e = parse(&card_text(n, STROKE_IN, false)).unwrap_err();
    check(e, n + 2, "position_in", &format!("at least {MIN_SAMPLES}"));
}

#[test]
fn not_a_closed_cycle() {
    // Three quarters of a cycle: the last position is far from the first.
    let full = card_text(200, STROKE_IN, false);
    let text: String = full
        .lines()
        .take(2 + 150)
        .map(|l| format!("{l}\n"))
        .collect();
    let e = parse(&text).unwrap_err();
    check(e, 152, "position_in", "not one closed cycle");
}

#[test]
fn time_span_not_one_period() {
    // Times of a 20 s cycle on a 10 s unit.
    let text = card_text(100, STROKE_IN, true);
    let text: String = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i >= 2 {
                let (t, rest) = l.split_once(',').unwrap();
                format!("{},{rest}\n", 2.0 * t.parse::<f64>().unwrap())
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let e = parse(&text).unwrap_err();
    check(e, 102, "time_s", "not one cycle");
}

#[test]
fn unitless_and_unknown_columns() {
    let text = card_text(50, STROKE_IN, false).replace("position_in,load_lbf", "position,load_lbf");
    check(parse(&text).unwrap_err(), 2, "position", "has no unit");
    let text =
        card_text(50, STROKE_IN, false).replace("position_in,load_lbf", "position_in,load_kg");
    check(
        parse(&text).unwrap_err(),
        2,
        "column 2",
        "unknown column \"load_kg\"",
    );
    let text =
        card_text(50, STROKE_IN, false).replace("position_in,load_lbf", "position_in,time_s2");
    check(
        parse(&text).unwrap_err(),
        2,
        "column 2",
        "unknown column \"time_s2\"",
    );
}

/// The samples of `card_text` written twice (the second copy's sample k on line n + k + 3).
fn twice(n: usize, with_time: bool) -> String {
    let one = card_text(n, STROKE_IN, with_time);
    let mut s = one.clone();
    for l in one.lines().skip(2) {
        if with_time {
            let (t, rest) = l.split_once(',').unwrap();
            s.push_str(&format!("{},{rest}\n", 10.0 + t.parse::<f64>().unwrap()));
        } else {
            s.push_str(&format!("{l}\n"));
        }
    }
    s
}

#[test]
fn two_cycles_refused() {
    // Without time: 400 samples would be squeezed into one period. The second copy starts at
    // the bottom of the stroke, sample 200, line 203.
    let e = parse(&twice(200, false)).unwrap_err();
    check(e, 203, "position_in", "holds 2 cycles");
    // With time spanning two periods: the same error, before the period check.
    let e = parse(&twice(100, true)).unwrap_err();
    check(e, 103, "position_in", "give exactly one");
    // Three cycles.
    let one = card_text(100, STROKE_IN, false);
    let body: String = one.lines().skip(2).map(|l| format!("{l}\n")).collect();
    let text = format!("{one}{body}{body}");
    check(
        parse(&text).unwrap_err(),
        103,
        "position_in",
        "holds 3 cycles",
    );
    // One cycle starting anywhere (here mid-upstroke) is still one, and noise about
    // mid-stroke is no new upstroke.
    let text = card_text(200, STROKE_IN, false);
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[2..].rotate_left(50);
    assert!(parse(&lines.join("\n")).is_ok());
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mid = 0.5 * STROKE_IN;
    lines[52] = format!("{},10000", mid + 0.05 * STROKE_IN);
    lines[53] = format!("{},10000", mid - 0.05 * STROKE_IN);
    lines[54] = format!("{},10000", mid + 0.05 * STROKE_IN);
    assert!(parse(&lines.join("\n")).is_ok());
}

#[test]
fn duplicate_quantities_refused() {
    let text = card_text(50, STROKE_IN, false);
    let with = |header: &str, extra: &str| -> String {
        text.replace("position_in,load_lbf", header)
            .lines()
            .enumerate()
            .map(|(i, l)| {
                if i >= 2 {
                    format!("{l},{extra}\n")
                } else {
                    format!("{l}\n")
                }
            })
            .collect()
    };
    let e = parse(&with("position_in,load_lbf,position_m", "0.1")).unwrap_err();
    check(
        e,
        2,
        "position_m",
        "columns \"position_in\" and \"position_m\" both give the position",
    );
    let e = parse(&with("position_in,load_lbf,load_n", "1")).unwrap_err();
    check(e, 2, "load_n", "\"load_lbf\" and \"load_n\"");
    let e = parse(&with("position_in,load_lbf,LOAD_LBF", "1")).unwrap_err();
    check(e, 2, "LOAD_LBF", "both give the load");
}

#[test]
fn physical_bounds() {
    let text = card_text(100, STROKE_IN, false);
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[20] = "3.0,1e30".into();
    check(
        parse(&lines.join("\n")).unwrap_err(),
        21,
        "load_lbf",
        "beyond the 10 MN",
    );
    lines[20] = "3.0,-2300000".into();
    check(
        parse(&lines.join("\n")).unwrap_err(),
        21,
        "load_lbf",
        "beyond the 10 MN",
    );
    lines[20] = "3.0,2200000".into();
    // Within bounds (the diagnostic's business, not the reader's).
    assert!(parse(&lines.join("\n")).is_ok());
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[30] = "2000,10000".into();
    check(
        parse(&lines.join("\n")).unwrap_err(),
        31,
        "position_in",
        "beyond the 50 m",
    );
}

#[test]
fn user_text_is_quoted() {
    let text = card_text(100, STROKE_IN, false);
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[12] = format!("{},10000", "7".repeat(100_000) + "x");
    let e = parse(&lines.join("\n")).unwrap_err();
    check(e.clone(), 13, "position_in", "is not a number");
    assert!(e.to_string().len() < 200, "{}", e.to_string().len());
    lines[12] = "3\0,10000".into();
    let e = parse(&lines.join("\n")).unwrap_err();
    assert!(
        !e.to_string().contains('\0') && e.message.contains("\"3\\0\""),
        "{e}"
    );
    let text = text.replace("position_in,load_lbf", "position_in,lo\u{1b}[31mad");
    let e = parse(&text).unwrap_err();
    assert!(!e.to_string().contains('\u{1b}'), "{e}");
    let text = card_text(50, STROKE_IN, false).replace("# test card", "# position_from = \"t\0p\"");
    let e = parse(&text).unwrap_err();
    assert!(!e.to_string().contains('\0'), "{e}");
}

#[test]
fn unreadable_files_in_words() {
    let tmp = std::env::temp_dir().join(format!("rodwear-card-read-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let e = rodwear_card::read_card(&tmp.join("nonexist.csv"), &unit()).unwrap_err();
    assert!(matches!(e, rodwear_card::CardError::Input(_)), "{e}");
    assert!(
        e.to_string().ends_with("nonexist.csv: file not found"),
        "{e}"
    );
    let e = rodwear_card::read_card(&tmp, &unit()).unwrap_err();
    assert!(matches!(e, rodwear_card::CardError::Input(_)), "{e}");
    assert!(e.to_string().contains("is a directory"), "{e}");
    let bad = tmp.join("latin1.csv");
    std::fs::write(&bad, b"position_in,load_lbf\n\xe9,1\n").unwrap();
    let e = rodwear_card::read_card(&bad, &unit()).unwrap_err();
    assert!(e.to_string().contains("not valid UTF-8"), "{e}");
    std::fs::remove_dir_all(&tmp).unwrap();
}

#[test]
fn stroke_far_from_the_units() {
    // 30 % long: wrong well or unit mix-up.
    let e = parse(&card_text(200, 1.3 * STROKE_IN, false)).unwrap_err();
    // The line of the top of the stroke: sample 100 (phase pi), line 103.
    check(e, 103, "position_in", "differs from the unit's");
    // 15 % long is accepted.
    assert!(parse(&card_text(200, 1.15 * STROKE_IN, false)).is_ok());
}

#[test]
fn non_increasing_time() {
    let text = card_text(100, STROKE_IN, true);
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    // Sample 40 (line 43) gets the time of sample 39.
    let t39 = lines[41].split_once(',').unwrap().0.to_string();
    let rest = lines[42].split_once(',').unwrap().1.to_string();
    lines[42] = format!("{t39},{rest}");
    let text = lines.join("\n");
    check(parse(&text).unwrap_err(), 43, "time_s", "not greater");
}

#[test]
fn nan_and_infinite_values() {
    let text = card_text(100, STROKE_IN, false);
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[12] = "NaN,10000".into();
    check(
        parse(&lines.join("\n")).unwrap_err(),
        13,
        "position_in",
        "not a finite number",
    );
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[20] = "3.0,inf".into();
    check(
        parse(&lines.join("\n")).unwrap_err(),
        21,
        "load_lbf",
        "not a finite number",
    );
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[30] = "3.0,12k".into();
    check(
        parse(&lines.join("\n")).unwrap_err(),
        31,
        "load_lbf",
        "not a number",
    );
}

fn paper_well() -> Well {
    load_well(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../wells/paper-example")).unwrap()
}

#[test]
fn load_cell_warnings() {
    let well = paper_well();
    let w = string_weights(&well);
    // 22 mm rods, 46 mm x 0.1 m couplings every 9 m, 1305 m, 7800 kg/m3, fluid 900 kg/m3:
    // the buoyant weight is the weight in air times (1 - 900 / 7800).
    let r = &well.rods[0];
    let m = 7800.0 * PI * 0.022f64.powi(2) / 4.0
        + 7800.0 * PI * (0.046f64.powi(2) - 0.022f64.powi(2)) / 4.0 * 0.1 / 9.0;
    assert!((r.length - 1305.0).abs() < 1e-9);
    assert!((w.in_air_n - m * 9.80665 * 1305.0).abs() < 1e-6 * w.in_air_n);
    assert!((w.buoyant_n / w.in_air_n - (1.0 - 900.0 / 7800.0)).abs() < 1e-12);
    // A card whose loads all sit above the weight in air (an offset load cell).
    let text = card_text(200, STROKE_IN, false);
    let offset = w.in_air_n / LBF;
    let shifted: String = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i >= 2 {
                let (p, f) = l.split_once(',').unwrap();
                format!("{p},{}\n", f.parse::<f64>().unwrap() + offset)
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let c = parse_card(&shifted, Path::new("card.csv"), &well.unit).unwrap();
    let warns = card_warnings(&c, &well);
    assert_eq!(warns.len(), 1, "{warns:?}");
    assert_eq!(warns[0].kind, "min_load_above_weight_in_air");
    // Loads 7-13 klbf on a 1305 m string of 22 mm rods (buoyant weight ~ 47 kN = 10.5 klbf):
    // peak 13 klbf is above it, min 7 klbf below the weight in air: no warning.
    let c = parse_card(&text, Path::new("card.csv"), &well.unit).unwrap();
    assert!(card_warnings(&c, &well).is_empty());
    // All loads scaled down by 3: the peak is below the buoyant weight.
    let low: String = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i >= 2 {
                let (p, f) = l.split_once(',').unwrap();
                format!("{p},{}\n", f.parse::<f64>().unwrap() / 3.0)
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let c = parse_card(&low, Path::new("card.csv"), &well.unit).unwrap();
    let warns = card_warnings(&c, &well);
    assert_eq!(warns.len(), 1, "{warns:?}");
    assert_eq!(warns[0].kind, "peak_load_below_buoyant_weight");
}
