//! Arbitrary text fed to the survey and well parsers never panics; whatever they accept builds
//! a trajectory with finite values.

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use rodwear_well::{parse_survey, parse_well, Trajectory};

const WELL: &str = include_str!("../../../wells/s-shaped/well.toml");
const SURVEY: &str = include_str!("../../../wells/s-shaped/survey.csv");

fn check_survey(text: &str) {
    if let Ok(s) = parse_survey(text, Path::new("survey.csv")) {
        let t = Trajectory::from_survey(&s).unwrap();
        let (a, b) = (t.start_md(), t.total_md());
        for i in 0..=50 {
            let p = t.at(a + (b - a) * i as f64 / 50.0);
            assert!(
                p.curvature.is_finite()
                    && p.torsion.is_finite()
                    && p.position.iter().all(|x| x.is_finite())
            );
        }
    }
}

fn well(text: &str, survey: &str) {
    let _ = parse_well(text, Path::new("well.toml"), "w", |name| {
        (PathBuf::from(name), Ok(survey.to_string()))
    });
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn survey_parser_never_panics_on_any_text(text in ".{0,400}") {
        check_survey(&text);
    }

    #[test]
    fn survey_parser_never_panics_on_csv_like_text(text in "(md_m|md_ft|inc_deg|inc_rad|azi_deg|azi_rad|tvd_m|x|#|,| |\n|-|\\.|e|[0-9]{1,4}|NaN|inf|1e308){0,120}") {
        check_survey(&text);
    }

    #[test]
    fn survey_parser_never_panics_on_numeric_surveys(rows in prop::collection::vec((0.0f64..5000.0, -10.0f64..200.0, -1000.0f64..1000.0), 0..40)) {
        let mut text = String::from("md_m,inc_deg,azi_deg\n");
        for (m, i, a) in rows {
            text.push_str(&format!("{m},{i},{a}\n"));
        }
        check_survey(&text);
    }

    #[test]
    fn well_parser_never_panics_on_any_text(text in ".{0,400}") {
        well(&text, SURVEY);
    }

    #[test]
    fn well_parser_never_panics_on_mutated_well_toml(cut in 0usize..4000, len in 0usize..40, insert in "[a-z0-9 =\"\\[\\]\n.,-]{0,12}") {
        // Replace a slice of a valid well.toml with a few random characters.
        let start = cut.min(WELL.len());
        let end = (start + len).min(WELL.len());
        if WELL.is_char_boundary(start) && WELL.is_char_boundary(end) {
            let text = format!("{}{}{}", &WELL[..start], insert, &WELL[end..]);
            well(&text, SURVEY);
        }
    }

    #[test]
    fn well_parser_never_panics_on_any_survey_text(text in ".{0,300}") {
        well(WELL, &text);
    }
}

#[test]
fn the_unmutated_inputs_parse() {
    // The mutation tests start from inputs that parse.
    parse_well(WELL, Path::new("well.toml"), "w", |name| {
        (PathBuf::from(name), Ok(SURVEY.to_string()))
    })
    .unwrap();
    parse_survey(SURVEY, Path::new("survey.csv")).unwrap();
}
