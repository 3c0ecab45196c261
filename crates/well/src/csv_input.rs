//! The two CSV inputs, read line by line so that every error names its line: survey.csv and
//! the measured polished-rod position file.
//!
//! Both have a header row naming each column with its unit, then one record per row. Blank
//! lines, lines starting with `#`, and anything after a `#` on a line are ignored. Cells are
//! separated by commas; spaces around cells are ignored; a UTF-8 byte-order mark is dropped.

use std::path::Path;

use crate::error::{quote, InputError};
use crate::survey::{Station, Survey};

use crate::units::{FOOT, INCH};

/// Largest change of direction allowed between two neighbouring survey stations, degrees.
/// Real surveys change by a few degrees per station; beyond this the survey is almost surely
/// wrong (a unit mix-up), and the smooth trajectory could not interpolate the tangent.
pub const MAX_STATION_DOGLEG_DEG: f64 = 120.0;

/// Fewest samples of a position file: the periodic spline of the measured motion needs four
/// (rodwear-longitudinal's `motion` refuses fewer).
pub const MIN_POSITION_SAMPLES: usize = 4;

/// Deepest measured depth of a survey station, m. The deepest boreholes reach some 12 km and
/// the longest extended-reach wells some 15 km; a station beyond 20 km is a unit or typing
/// mistake (`1e9`), and the trajectory written per metre would never end.
pub const MAX_MD_M: f64 = 20_000.0;

/// One significant line: 1-based line number and its cells.
struct Row<'a> {
    line: usize,
    cells: Vec<&'a str>,
}

fn rows(text: &str) -> impl Iterator<Item = Row<'_>> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    text.lines().enumerate().filter_map(|(i, raw)| {
        let content = match raw.find('#') {
            Some(p) => &raw[..p],
            None => raw,
        };
        if content.trim().is_empty() {
            None
        } else {
            Some(Row {
                line: i + 1,
                cells: content.split(',').map(str::trim).collect(),
            })
        }
    })
}

/// A user's cell or column name as a message shows it: as written when it is short and
/// plain, else [`quote`]d (escaped, cut to a short excerpt).
fn shown(raw: &str) -> String {
    let q = quote(raw);
    if q.len() == raw.len() + 2 && !raw.contains(char::is_whitespace) && !raw.is_empty() {
        raw.to_string()
    } else {
        q
    }
}

/// A column name as the field of a message: the name when it is plain, else `other` (the
/// message quotes it already; a field is not repeated escaped).
fn plain_or(raw: &str, other: &str) -> String {
    let s = shown(raw);
    if s == raw {
        s
    } else {
        other.to_string()
    }
}

/// Parse one numeric cell; `name` is the column for messages.
fn number(path: &Path, line: usize, name: &str, cell: &str) -> Result<f64, InputError> {
    let err = |msg: String| Err(InputError::new(path, msg).at_line(line).field(name));
    if cell.is_empty() {
        return err("empty cell, expected a number".into());
    }
    match cell.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => err(format!("{} is not a finite number", quote(cell))),
        Err(_) => err(format!("{} is not a number", quote(cell))),
    }
}

#[derive(Clone, Copy)]
enum SurveyColumn {
    /// Measured depth; factor to m.
    Md(f64),
    /// Inclination; factor to rad.
    Inc(f64),
    /// Azimuth; factor to rad.
    Azi(f64),
    /// A derived column commonly exported with surveys, recomputed by rodwear: ignored.
    Ignored,
}

fn survey_column(name: &str) -> Option<SurveyColumn> {
    let deg = std::f64::consts::PI / 180.0;
    Some(match name {
        "md_m" => SurveyColumn::Md(1.0),
        "md_ft" => SurveyColumn::Md(FOOT),
        "inc_deg" => SurveyColumn::Inc(deg),
        "inc_rad" => SurveyColumn::Inc(1.0),
        "azi_deg" => SurveyColumn::Azi(deg),
        "azi_rad" => SurveyColumn::Azi(1.0),
        "tvd_m" | "tvd_ft" | "north_m" | "north_ft" | "east_m" | "east_ft" | "dls_deg_per_30m"
        | "dls_deg_per_100ft" => SurveyColumn::Ignored,
        _ => return None,
    })
}

/// Accepted survey columns, for messages.
pub const SURVEY_COLUMNS: &str = "md_m or md_ft, inc_deg or inc_rad, azi_deg or azi_rad \
     (tvd_*, north_*, east_*, dls_* are accepted and ignored: rodwear recomputes them)";

/// Parse survey.csv text; `path` is used in messages.
///
/// Columns: `md_m|md_ft`, `inc_deg|inc_rad`, `azi_deg|azi_rad`, in any order. The derived
/// columns that survey exports often carry (`tvd_m`, `north_m`, `east_m`, `dls_deg_per_30m`
/// and their `_ft` / `_100ft` forms) are accepted and ignored, since rodwear recomputes them
/// from MD, inclination and azimuth; any other column is an error, so that a misspelt column
/// is never silently dropped. Rules: MD strictly increasing, the first station at or above the
/// wellhead (MD <= 0), inclination in [0, 180] degrees, azimuth any finite value normalised to
/// [0, 360) degrees, at least two stations, and at most [`MAX_STATION_DOGLEG_DEG`] between
/// neighbouring stations.
pub fn parse_survey(text: &str, path: &Path) -> Result<Survey, InputError> {
    let mut it = rows(text);
    let header = it.next().ok_or_else(|| {
        InputError::new(
            path,
            "empty survey: expected a header row (md_m,inc_deg,azi_deg) and stations",
        )
    })?;
    let hline = header.line;
    let mut columns = Vec::with_capacity(header.cells.len());
    let (mut md_col, mut inc_col, mut azi_col) = (None, None, None);
    for (j, raw) in header.cells.iter().enumerate() {
        let name = raw.to_ascii_lowercase();
        let col = survey_column(&name).ok_or_else(|| {
            let msg = if raw.is_empty() {
                format!("empty column name in the header (accepted: {SURVEY_COLUMNS})")
            } else {
                format!("unknown column {} (accepted: {SURVEY_COLUMNS})", quote(raw))
            };
            InputError::new(path, msg)
                .at_line(hline)
                .field(plain_or(raw, "header"))
        })?;
        let slot = match col {
            SurveyColumn::Md(_) => Some(&mut md_col),
            SurveyColumn::Inc(_) => Some(&mut inc_col),
            SurveyColumn::Azi(_) => Some(&mut azi_col),
            SurveyColumn::Ignored => None,
        };
        if let Some(slot) = slot {
            if let Some((_, prev)) = slot.replace((j, name.clone())) {
                return Err(InputError::new(
                    path,
                    format!("column given twice (also as {})", quote(&prev)),
                )
                .at_line(hline)
                .field(plain_or(raw, "header")));
            }
        }
        columns.push((name, col));
    }
    let missing = |what: &str, options: &str| {
        InputError::new(path, format!("missing column: the header needs {options}"))
            .at_line(hline)
            .field(what)
    };
    let (md_j, md_name) = md_col.ok_or_else(|| missing("md", "md_m or md_ft"))?;
    let (inc_j, inc_name) = inc_col.ok_or_else(|| missing("inc", "inc_deg or inc_rad"))?;
    let (azi_j, azi_name) = azi_col.ok_or_else(|| missing("azi", "azi_deg or azi_rad"))?;
    let factor = |j: usize| match columns[j].1 {
        SurveyColumn::Md(f) | SurveyColumn::Inc(f) | SurveyColumn::Azi(f) => f,
        SurveyColumn::Ignored => 1.0,
    };
    let (md_f, inc_f, azi_f) = (factor(md_j), factor(inc_j), factor(azi_j));
    let md_unit = if md_name.ends_with("_ft") { "ft" } else { "m" };
    let inc_unit = if inc_name.ends_with("_rad") {
        "rad"
    } else {
        "deg"
    };

    let mut stations: Vec<Station> = Vec::new();
    let mut prev: Option<(f64, &str, usize)> = None;
    let mut prev_tangent: Option<[f64; 3]> = None;
    for row in it {
        let line = row.line;
        if row.cells.len() != columns.len() {
            let field = if row.cells.len() < columns.len() {
                columns[row.cells.len()].0.clone()
            } else {
                "row".to_string()
            };
            return Err(InputError::new(
                path,
                format!(
                    "expected {} cells as in the header, found {}",
                    columns.len(),
                    row.cells.len()
                ),
            )
            .at_line(line)
            .field(field));
        }
        // Every cell must be numeric, ignored columns included.
        for (j, (name, _)) in columns.iter().enumerate() {
            if j != md_j && j != inc_j && j != azi_j {
                number(path, line, name, row.cells[j])?;
            }
        }
        let md_cell = row.cells[md_j];
        let md_raw = number(path, line, &md_name, md_cell)?;
        let inc_raw = number(path, line, &inc_name, row.cells[inc_j])?;
        let azi_raw = number(path, line, &azi_name, row.cells[azi_j])?;
        let md = md_raw * md_f;
        if md.abs() > MAX_MD_M {
            return Err(InputError::new(
                path,
                format!(
                    "{} {md_unit} is beyond {MAX_MD_M} m of measured depth (no well is that deep: check the unit of the column)",
                    shown(md_cell)
                ),
            )
            .at_line(line)
            .field(md_name.clone()));
        }
        match prev {
            Some((prev_md, prev_cell, _)) if md <= prev_md => {
                return Err(InputError::new(
                    path,
                    format!(
                        "{} {md_unit} is not greater than the previous station ({} {md_unit})",
                        shown(md_cell),
                        shown(prev_cell)
                    ),
                )
                .at_line(line)
                .field(md_name.clone()));
            }
            None if md > 0.0 => {
                return Err(InputError::new(
                    path,
                    format!(
                        "the first station is at {} {md_unit}; the survey must start at the wellhead (MD 0) or above it",
                        shown(md_cell)
                    ),
                )
                .at_line(line)
                .field(md_name.clone()));
            }
            _ => {}
        }
        let inc = inc_raw * inc_f;
        let pi = std::f64::consts::PI;
        if !(0.0..=pi * (1.0 + 1e-12)).contains(&inc) {
            return Err(InputError::new(
                path,
                format!(
                    "{} {inc_unit} is outside [0, 180] degrees",
                    shown(row.cells[inc_j])
                ),
            )
            .at_line(line)
            .field(inc_name.clone()));
        }
        let inc = inc.min(pi);
        let azimuth = normalise_azimuth(azi_raw * azi_f);
        let t = [
            inc.sin() * azimuth.cos(),
            inc.sin() * azimuth.sin(),
            inc.cos(),
        ];
        if let Some(p) = prev_tangent {
            let dot = (p[0] * t[0] + p[1] * t[1] + p[2] * t[2]).clamp(-1.0, 1.0);
            let dogleg = dot.acos().to_degrees();
            if dogleg > MAX_STATION_DOGLEG_DEG {
                return Err(InputError::new(
                    path,
                    format!(
                        "the direction changes by {dogleg:.1} degrees from the previous station (at most {MAX_STATION_DOGLEG_DEG} allowed: check the units of the columns)"
                    ),
                )
                .at_line(line)
                .field(inc_name.clone()));
            }
        }
        prev_tangent = Some(t);
        prev = Some((md, md_cell, line));
        stations.push(Station {
            md,
            inclination: inc,
            azimuth,
        });
    }
    if stations.len() < 2 {
        return Err(InputError::new(
            path,
            format!(
                "the survey has {} station(s); at least two are needed",
                stations.len()
            ),
        )
        .at_line(hline));
    }
    Ok(Survey {
        path: path.to_path_buf(),
        stations,
    })
}

/// Azimuth normalised to [0, 2 pi).
pub fn normalise_azimuth(azimuth: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let a = azimuth.rem_euclid(tau);
    if a >= tau {
        0.0
    } else {
        a
    }
}

/// Parse a measured polished-rod position file: header `time_s` and `position_m` (or
/// `position_ft`, `position_in`), one sample per row, time strictly increasing, at least four
/// samples ([`MIN_POSITION_SAMPLES`]), covering one stroke cycle (the last sample closes the cycle). Positions are
/// returned in m, positive down from the top of the stroke (the minimum is subtracted).
pub fn parse_position_file(text: &str, path: &Path) -> Result<Vec<(f64, f64)>, InputError> {
    let mut it = rows(text);
    let header = it.next().ok_or_else(|| {
        InputError::new(
            path,
            "empty file: expected a header row (time_s,position_m) and samples",
        )
    })?;
    let hline = header.line;
    let (mut tcol, mut pcol) = (None, None);
    for (j, raw) in header.cells.iter().enumerate() {
        match raw.to_ascii_lowercase().as_str() {
            "time_s" => tcol = Some(j),
            "position_m" => pcol = Some((j, 1.0, raw.to_string())),
            "position_ft" => pcol = Some((j, FOOT, raw.to_string())),
            "position_in" => pcol = Some((j, INCH, raw.to_string())),
            _ => {
                return Err(InputError::new(
                    path,
                    format!(
                        "unknown column {} (accepted: time_s, position_m|position_ft|position_in)",
                        quote(raw)
                    ),
                )
                .at_line(hline)
                .field(plain_or(raw, "header")))
            }
        }
    }
    let tcol = tcol.ok_or_else(|| {
        InputError::new(path, "missing column: the header needs time_s")
            .at_line(hline)
            .field("time_s")
    })?;
    let (pcol, pf, pname) = pcol.ok_or_else(|| {
        InputError::new(
            path,
            "missing column: the header needs position_m (or position_ft, position_in)",
        )
        .at_line(hline)
        .field("position_m")
    })?;
    let ncols = header.cells.len();
    let mut samples: Vec<(f64, f64)> = Vec::new();
    for row in it {
        if row.cells.len() != ncols {
            return Err(InputError::new(
                path,
                format!(
                    "expected {ncols} cells as in the header, found {}",
                    row.cells.len()
                ),
            )
            .at_line(row.line));
        }
        let t = number(path, row.line, "time_s", row.cells[tcol])?;
        let x = number(path, row.line, &pname, row.cells[pcol])? * pf;
        if let Some(&(tp, _)) = samples.last() {
            if t <= tp {
                return Err(InputError::new(
                    path,
                    format!(
                        "{} s is not later than the previous sample ({tp} s)",
                        shown(row.cells[tcol])
                    ),
                )
                .at_line(row.line)
                .field("time_s"));
            }
        }
        samples.push((t, x));
    }
    if samples.len() < MIN_POSITION_SAMPLES {
        return Err(InputError::new(
            path,
            format!(
                "{} sample(s); at least four are needed for one cycle (the periodic spline through them needs four)",
                samples.len()
            ),
        )
        .at_line(hline));
    }
    let min = samples.iter().map(|s| s.1).fold(f64::INFINITY, f64::min);
    let max = samples
        .iter()
        .map(|s| s.1)
        .fold(f64::NEG_INFINITY, f64::max);
    if max - min <= 0.0 {
        return Err(
            InputError::new(path, "the polished rod does not move (zero stroke)")
                .at_line(hline)
                .field(pname),
        );
    }
    Ok(samples.into_iter().map(|(t, x)| (t, x - min)).collect())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn p() -> &'static Path {
        Path::new("wells/x/survey.csv")
    }

    #[test]
    fn reads_units_comments_and_normalises_azimuth() {
        let s = parse_survey(
            "# a comment\nmd_ft, inc_deg, azi_deg  # header\n\n0,0,360\n1000,10,-10\n2000,20,725\n",
            p(),
        )
        .unwrap();
        assert_eq!(s.stations.len(), 3);
        assert!((s.stations[1].md - 304.8).abs() < 1e-12);
        assert!(s.stations[0].azimuth.abs() < 1e-15);
        assert!((s.stations[1].azimuth.to_degrees() - 350.0).abs() < 1e-9);
        assert!((s.stations[2].azimuth.to_degrees() - 5.0).abs() < 1e-9);
    }

    #[test]
    fn messages_name_file_line_and_field() {
        let e = parse_survey("md_m,inc_deg,azi_deg\n0,0,0\n350,1,0\n350,2,0\n", p()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "wells/x/survey.csv:4: md_m: 350 m is not greater than the previous station (350 m)"
        );
        let e = parse_survey("md_m,inc_deg,azi_deg\n0,0,0\n10,abc,0\n", p()).unwrap_err();
        assert_eq!(e.line, Some(3));
        assert_eq!(e.field.as_deref(), Some("inc_deg"));
        let e = parse_survey("md_m,inc_deg,azi_deg\n0,0,0\n10,NaN,0\n", p()).unwrap_err();
        assert!(e.to_string().contains("not a finite number"), "{e}");
        let e = parse_survey("md_m,inc_deg,azi_dge\n0,0,0\n", p()).unwrap_err();
        assert_eq!((e.line, e.field.as_deref()), (Some(1), Some("azi_dge")));
        let e = parse_survey("md_m,inc_deg\n0,0\n10,0\n", p()).unwrap_err();
        assert_eq!((e.line, e.field.as_deref()), (Some(1), Some("azi")));
        let e = parse_survey("md_m,inc_deg,azi_deg\n0,0,0\n10,181,0\n", p()).unwrap_err();
        assert_eq!((e.line, e.field.as_deref()), (Some(3), Some("inc_deg")));
        let e = parse_survey("md_m,inc_deg,azi_deg\n0,0,0\n10,-1,0\n", p()).unwrap_err();
        assert_eq!((e.line, e.field.as_deref()), (Some(3), Some("inc_deg")));
        let e = parse_survey("md_m,inc_deg,azi_deg\n0,0,0\n10,0\n", p()).unwrap_err();
        assert_eq!((e.line, e.field.as_deref()), (Some(3), Some("azi_deg")));
        let e = parse_survey("md_m,inc_deg,azi_deg\n5,0,0\n10,0,0\n", p()).unwrap_err();
        assert_eq!((e.line, e.field.as_deref()), (Some(2), Some("md_m")));
    }

    #[test]
    fn ignores_derived_columns_but_checks_they_are_numbers() {
        let s = parse_survey("md_m,inc_deg,azi_deg,tvd_m\n0,0,0,0\n100,0,0,100\n", p()).unwrap();
        assert_eq!(s.stations.len(), 2);
        let e =
            parse_survey("md_m,inc_deg,azi_deg,tvd_m\n0,0,0,x\n100,0,0,100\n", p()).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("tvd_m"));
    }

    #[test]
    fn position_file_is_validated() {
        let q = Path::new("pr.csv");
        let s = parse_position_file("time_s,position_m\n0,1\n5,4\n7,2\n10,1\n", q).unwrap();
        let e = parse_position_file("time_s,position_m\n0,1\n5,4\n10,1\n", q).unwrap_err();
        assert!(e.to_string().contains("at least four"), "{e}");
        assert!((s[1].1 - 3.0).abs() < 1e-12);
        let e = parse_position_file("time_s,position_m\n0,1\n0,4\n10,1\n", q).unwrap_err();
        assert_eq!((e.line, e.field.as_deref()), (Some(3), Some("time_s")));
    }
}
