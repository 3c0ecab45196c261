//! Reading well.toml and survey.csv into [`Well`], with errors naming file, line and field.
//!
//! well.toml is read with serde into "raw" structs that keep the span of every value
//! (`toml::Spanned`), so that every message names the file, the 1-based line and the key path
//! (`rods[0].diameter`; array indices are 0-based). Unknown keys are errors
//! (`deny_unknown_fields`). Every physical quantity is a string with its unit (see
//! [`crate::units`]); dimensionless values are plain numbers. Left-out keys take the defaults
//! of [`crate::defaults`], where one exists.

use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use crate::csv_input::parse_position_file;
use crate::defaults as d;
use crate::model::*;
use crate::trajectory::Trajectory;
use crate::units::{parse_quantity, Dimension};
use crate::{InputError, Survey};

pub use crate::csv_input::parse_survey;

/// A quantity as written: a string with a unit (or, wrongly, a bare number).
type Q = Spanned<toml::Value>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWell {
    name: Option<Spanned<String>>,
    survey: Option<Spanned<String>>,
    tubing: Spanned<RawTubing>,
    rods: Vec<Spanned<RawRod>>,
    #[serde(default)]
    guides: Vec<Spanned<RawGuide>>,
    pump: Spanned<RawPump>,
    fluid: Option<RawFluid>,
    unit: Spanned<RawUnit>,
    longitudinal: Option<RawLongitudinal>,
    transverse: Option<RawTransverse>,
    wear: Option<RawWear>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTubing {
    inner_diameter: Q,
    outer_diameter: Q,
    yield_strength: Option<Q>,
    wellhead_pressure: Option<Q>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRod {
    kind: Option<Spanned<String>>,
    diameter: Q,
    length: Option<Q>,
    count: Option<Spanned<i64>>,
    rod_length: Option<Q>,
    coupling_diameter: Option<Q>,
    coupling_length: Option<Q>,
    density: Option<Q>,
    elastic_modulus: Option<Q>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGuide {
    #[serde(alias = "from_md")]
    from: Q,
    #[serde(alias = "to_md")]
    to: Q,
    per_rod: Option<Spanned<i64>>,
    outer_diameter: Q,
    length: Option<Q>,
    wear_factor: Option<Q>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPump {
    plunger_diameter: Q,
    intake_pressure: Option<Q>,
    fillage: Option<Spanned<f64>>,
    friction: Option<Q>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFluid {
    density: Option<Q>,
    damping: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawUnit {
    kind: Option<Spanned<String>>,
    stroke: Option<Q>,
    speed: Option<Q>,
    #[serde(rename = "A", alias = "a")]
    a: Option<Q>,
    #[serde(rename = "C", alias = "c")]
    c: Option<Q>,
    #[serde(rename = "I", alias = "i")]
    i: Option<Q>,
    #[serde(rename = "P", alias = "p")]
    p: Option<Q>,
    #[serde(rename = "H", alias = "h")]
    h: Option<Q>,
    #[serde(rename = "G", alias = "g")]
    g: Option<Q>,
    #[serde(rename = "R", alias = "r")]
    r: Option<Q>,
    rotation: Option<Spanned<String>>,
    position_file: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLongitudinal {
    segment_length: Option<Q>,
    friction_coefficient: Option<Spanned<f64>>,
    max_cycles: Option<Spanned<i64>>,
    periodic_tolerance: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTransverse {
    model: Option<Spanned<i64>>,
    node_spacing: Option<Q>,
    restitution: Option<Spanned<f64>>,
    impact_duration: Option<Q>,
    damping: Option<Q>,
    time_step: Option<Q>,
    contact_rule: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWear {
    tubing_wear_factor: Option<Q>,
    rod_body_wear_factor: Option<Q>,
    coupling_wear_factor: Option<Q>,
    runtime_fraction: Option<Spanned<f64>>,
    allowed_wall_loss: Option<Spanned<f64>>,
    guide_threshold: Option<Q>,
}

/// The text of well.toml with its path: turns spans into lines and builds messages.
struct Ctx<'a> {
    path: &'a Path,
    text: &'a str,
}

/// A value read from well.toml: SI value, where it was, and how the user wrote it.
#[derive(Clone)]
struct Val {
    si: f64,
    line: usize,
    field: String,
    text: String,
}

impl<'a> Ctx<'a> {
    fn line(&self, span: &Range<usize>) -> usize {
        let end = span.start.min(self.text.len());
        self.text.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1
    }

    fn err(&self, span: &Range<usize>, field: &str, msg: impl Into<String>) -> InputError {
        InputError::new(self.path, msg)
            .at_line(self.line(span))
            .field(field)
    }

    fn err_line(&self, line: usize, field: &str, msg: impl Into<String>) -> InputError {
        InputError::new(self.path, msg).at_line(line).field(field)
    }

    /// A required quantity.
    fn q(&self, q: &Q, field: &str, dim: Dimension) -> Result<Val, InputError> {
        let span = q.span();
        let text = match q.get_ref() {
            toml::Value::String(s) => s.clone(),
            toml::Value::Integer(i) => i.to_string(),
            toml::Value::Float(f) => f.to_string(),
            other => {
                return Err(self.err(
                    &span,
                    field,
                    format!(
                        "expected a quantity with a unit such as \"22 mm\", found a {}",
                        other.type_str()
                    ),
                ))
            }
        };
        let si = parse_quantity(&text, dim).map_err(|e| self.err(&span, field, e.to_string()))?;
        Ok(Val {
            si,
            line: self.line(&span),
            field: field.to_string(),
            text: format!("\"{text}\""),
        })
    }

    /// An optional quantity with a default; `line` is where the table starts.
    fn q_or(
        &self,
        q: &Option<Q>,
        field: &str,
        dim: Dimension,
        default: f64,
        line: usize,
    ) -> Result<Val, InputError> {
        match q {
            Some(q) => self.q(q, field, dim),
            None => Ok(Val {
                si: default,
                line,
                field: field.to_string(),
                text: format!("the default {}", fmt_si(default, dim)),
            }),
        }
    }

    /// An optional plain number with a default.
    fn num_or(
        &self,
        v: &Option<Spanned<f64>>,
        field: &str,
        default: f64,
        line: usize,
    ) -> Result<Val, InputError> {
        match v {
            Some(v) => {
                let x = *v.get_ref();
                if !x.is_finite() {
                    return Err(self.err(&v.span(), field, format!("{x} is not a finite number")));
                }
                Ok(Val {
                    si: x,
                    line: self.line(&v.span()),
                    field: field.to_string(),
                    text: format!("{x}"),
                })
            }
            None => Ok(Val {
                si: default,
                line,
                field: field.to_string(),
                text: format!("the default {default}"),
            }),
        }
    }

    fn positive(&self, v: &Val) -> Result<f64, InputError> {
        if v.si > 0.0 {
            Ok(v.si)
        } else {
            Err(self.err_line(
                v.line,
                &v.field,
                format!("{} must be greater than zero", v.text),
            ))
        }
    }

    fn non_negative(&self, v: &Val) -> Result<f64, InputError> {
        if v.si >= 0.0 {
            Ok(v.si)
        } else {
            Err(self.err_line(v.line, &v.field, format!("{} must not be negative", v.text)))
        }
    }

    /// `lo < v <= hi` or `lo <= v < hi` etc.: `range` is the text shown, `ok` the test.
    fn in_range(&self, v: &Val, range: &str, ok: bool) -> Result<f64, InputError> {
        if ok && v.si.is_finite() {
            Ok(v.si)
        } else {
            Err(self.err_line(v.line, &v.field, format!("{} is outside {range}", v.text)))
        }
    }

    /// `a` must be larger than `b`.
    fn larger(&self, a: &Val, b: &Val, what: &str) -> Result<(), InputError> {
        if a.si > b.si {
            Ok(())
        } else {
            Err(self.err_line(
                a.line,
                &a.field,
                format!("{} must be larger than {what} ({})", a.text, b.text),
            ))
        }
    }

    /// A TOML or deserialisation error: line from the span, key path reconstructed from the
    /// text (the table header above the error and the key on its line).
    fn toml_error(&self, e: &toml::de::Error) -> InputError {
        let msg = e.message().trim().to_string();
        let Some(span) = e.span() else {
            let mut err = InputError::new(self.path, msg.clone());
            if let Some(name) = backticked(&msg, "missing field") {
                err = err
                    .field(name)
                    .message_replace(format!("missing key `{name}`"));
            }
            return err;
        };
        let line = self.line(&span);
        let at = key_path_at(self.text, span.start);
        let join = |t: &str, k: &str| {
            if t.is_empty() {
                k.to_string()
            } else {
                format!("{t}.{k}")
            }
        };
        let mut err = InputError::new(self.path, msg.clone()).at_line(line);
        if let Some(name) = backticked(&msg, "unknown field") {
            let expected = msg
                .split_once(", expected")
                .map(|(_, rest)| format!(" (expected{rest})"))
                .unwrap_or_default();
            // On a header line the unknown key is the table itself, in its parent.
            let t = if at.header { &at.parent } else { &at.table };
            err = err
                .field(join(t, name))
                .message_replace(format!("unknown key `{name}`{expected}"));
        } else if let Some(name) = backticked(&msg, "missing field") {
            err = err
                .field(join(&at.table, name))
                .message_replace(format!("missing key `{name}` (required)"));
        } else if at.header {
            err = err.field(at.table);
        } else if let Some(k) = at.key {
            err = err.field(join(&at.table, &k));
        } else if !at.table.is_empty() {
            err = err.field(at.table);
        }
        err
    }
}

trait MessageReplace {
    fn message_replace(self, m: String) -> Self;
}
impl MessageReplace for InputError {
    fn message_replace(mut self, m: String) -> Self {
        self.message = m;
        self
    }
}

/// `name` from a serde message like "unknown field `name`, expected ...".
fn backticked<'m>(msg: &'m str, prefix: &str) -> Option<&'m str> {
    let rest = msg.strip_prefix(prefix)?.trim_start();
    let rest = rest.strip_prefix('`')?;
    let end = rest.find('`')?;
    Some(&rest[..end])
}

/// Where byte `offset` of well.toml is: the table path in force there (`rods[1]`, `unit`;
/// array-of-tables indices 0-based), the key written on that line, if any, and whether the
/// line is a table header (then `parent` is the table it sits in, `""` for the root).
struct KeyPath {
    table: String,
    parent: String,
    key: Option<String>,
    header: bool,
}

fn key_path_at(text: &str, offset: usize) -> KeyPath {
    let mut table = String::new();
    let mut counts: Vec<(String, usize)> = Vec::new();
    let mut pos = 0usize;
    for line in text.split_inclusive('\n') {
        let start = pos;
        pos += line.len();
        let trimmed = line.trim();
        let on_line = offset >= start && offset < pos.max(start + 1);
        let mut header: Option<String> = None;
        if let Some(name) = trimmed
            .strip_prefix("[[")
            .and_then(|r| r.split_once("]]"))
            .map(|(n, _)| n.trim())
        {
            let idx = match counts.iter_mut().find(|(n, _)| n == name) {
                Some((_, c)) => {
                    *c += 1;
                    *c - 1
                }
                None => {
                    counts.push((name.to_string(), 1));
                    0
                }
            };
            header = Some(name.to_string());
            table = format!("{name}[{idx}]");
        } else if let Some(name) = trimmed
            .strip_prefix('[')
            .and_then(|r| r.split_once(']'))
            .map(|(n, _)| n.trim())
        {
            header = Some(name.to_string());
            table = name.to_string();
        }
        if on_line {
            if let Some(h) = header {
                let (parent, key) = match h.rsplit_once('.') {
                    Some((p, k)) => (p.to_string(), k.to_string()),
                    None => (String::new(), h),
                };
                return KeyPath {
                    table,
                    parent,
                    key: Some(key),
                    header: true,
                };
            }
            let key = trimmed
                .split_once('=')
                .map(|(k, _)| k.trim().trim_matches('"').to_string())
                .filter(|k| !k.is_empty());
            return KeyPath {
                parent: table.clone(),
                table,
                key,
                header: false,
            };
        }
    }
    KeyPath {
        parent: table.clone(),
        table,
        key: None,
        header: false,
    }
}

/// An SI value in its SI unit, for messages about defaults.
fn fmt_si(v: f64, dim: Dimension) -> String {
    let unit = match dim {
        Dimension::Length => "m",
        Dimension::Mass => "kg",
        Dimension::Time => "s",
        Dimension::Density => "kg/m3",
        Dimension::Pressure => "Pa",
        Dimension::Force => "N",
        Dimension::StrokeRate => "1/s",
        Dimension::InversePressure => "1/Pa",
        Dimension::DampingPerLength => "N*s/m2",
        Dimension::LinearDensity => "kg/m",
        Dimension::Angle => "rad",
        Dimension::Velocity => "m/s",
        Dimension::Viscosity => "Pa*s",
    };
    format!("\"{v} {unit}\"")
}

/// Read a well from its folder or its well.toml.
///
/// Reads well.toml, the survey it names (default `survey.csv`, relative to well.toml), and a
/// measured polished-rod position file if the unit is `measured`; checks physical sanity
/// and that the rod string fits in the survey; builds the trajectory once to check it.
pub fn load_well(path: &Path) -> Result<Well, InputError> {
    let toml_path = well_toml_path(path);
    let text = std::fs::read_to_string(&toml_path).map_err(|e| {
        let what = if e.kind() == std::io::ErrorKind::NotFound {
            "file not found (a well is a folder with well.toml and survey.csv)".to_string()
        } else {
            format!("cannot read: {e}")
        };
        InputError::new(&toml_path, what)
    })?;
    parse_well_at(&text, &toml_path, |_, _| {})
}

/// The well.toml of a WELL argument: the folder's well.toml, or the path itself.
pub fn well_toml_path(path: &Path) -> PathBuf {
    if path.is_dir() {
        path.join("well.toml")
    } else {
        path.to_path_buf()
    }
}

/// Parse well.toml text as if read from `toml_path`: the files it names are read relative to
/// that folder, each one read is passed to `on_read(name as written, contents)`, and the
/// well's default name is the folder's.
pub fn parse_well_at(
    text: &str,
    toml_path: &Path,
    mut on_read: impl FnMut(&str, &str),
) -> Result<Well, InputError> {
    let dir = toml_path
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let default_name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "well".to_string());
    parse_well(text, toml_path, &default_name, |rel| {
        let p = dir.join(rel);
        let t = std::fs::read_to_string(&p);
        if let Ok(t) = &t {
            on_read(rel, t);
        }
        (p, t)
    })
}

/// Parse well.toml text. `read` loads a file named in it (survey, position file), relative
/// to the well folder, returning its resolved path and contents. Exposed for tests and fuzzing.
pub fn parse_well(
    text: &str,
    toml_path: &Path,
    default_name: &str,
    mut read: impl FnMut(&str) -> (PathBuf, std::io::Result<String>),
) -> Result<Well, InputError> {
    let cx = Ctx {
        path: toml_path,
        text,
    };
    let raw: RawWell = toml::from_str(text).map_err(|e| cx.toml_error(&e))?;

    let name = raw
        .name
        .as_ref()
        .map(|n| n.get_ref().clone())
        .unwrap_or_else(|| default_name.to_string());

    // Survey.
    let (survey_rel, survey_line) = match &raw.survey {
        Some(s) => (s.get_ref().clone(), cx.line(&s.span())),
        None => (d::SURVEY_FILE.to_string(), 1),
    };
    let (survey_path, survey_text) = read(&survey_rel);
    let survey_text = survey_text.map_err(|e| {
        let what = if e.kind() == std::io::ErrorKind::NotFound {
            "file not found".to_string()
        } else {
            format!("cannot read: {e}")
        };
        InputError::new(
            &survey_path,
            format!("{what} (named by {}:{survey_line})", toml_path.display()),
        )
    })?;
    let survey: Survey = parse_survey(&survey_text, &survey_path)?;

    // Tubing.
    let tl = cx.line(&raw.tubing.span());
    let rt = raw.tubing.get_ref();
    let tid = cx.q(
        &rt.inner_diameter,
        "tubing.inner_diameter",
        Dimension::Length,
    )?;
    let tod = cx.q(
        &rt.outer_diameter,
        "tubing.outer_diameter",
        Dimension::Length,
    )?;
    cx.positive(&tid)?;
    cx.larger(&tod, &tid, "tubing.inner_diameter")?;
    let ys = cx.q_or(
        &rt.yield_strength,
        "tubing.yield_strength",
        Dimension::Pressure,
        d::TUBING_YIELD_STRENGTH,
        tl,
    )?;
    let whp = cx.q_or(
        &rt.wellhead_pressure,
        "tubing.wellhead_pressure",
        Dimension::Pressure,
        d::WELLHEAD_PRESSURE,
        tl,
    )?;
    let tubing = Tubing {
        inner_diameter: tid.si,
        outer_diameter: tod.si,
        yield_strength: cx.positive(&ys)?,
        wellhead_pressure: cx.non_negative(&whp)?,
    };

    // Rods.
    if raw.rods.is_empty() {
        return Err(
            InputError::new(toml_path, "no rod taper: add at least one [[rods]] table")
                .field("rods"),
        );
    }
    let mut rods = Vec::with_capacity(raw.rods.len());
    let mut last_length_line = 1;
    for (ix, r) in raw.rods.iter().enumerate() {
        let rl = cx.line(&r.span());
        let f = |k: &str| format!("rods[{ix}].{k}");
        let r = r.get_ref();
        let kind = match &r.kind {
            None => RodKind::Rod,
            Some(k) => match k.get_ref().as_str() {
                "rod" => RodKind::Rod,
                "sinker_bar" => RodKind::SinkerBar,
                other => {
                    return Err(cx.err(
                        &k.span(),
                        &f("kind"),
                        format!("\"{other}\" is not a rod kind (use \"rod\" or \"sinker_bar\")"),
                    ))
                }
            },
        };
        let dia = cx.q(&r.diameter, &f("diameter"), Dimension::Length)?;
        cx.positive(&dia)?;
        let rod_len = cx.q_or(
            &r.rod_length,
            &f("rod_length"),
            Dimension::Length,
            d::ROD_LENGTH,
            rl,
        )?;
        cx.positive(&rod_len)?;
        let length = match (&r.length, &r.count) {
            (Some(l), None) => {
                let v = cx.q(l, &f("length"), Dimension::Length)?;
                cx.positive(&v)?;
                v
            }
            (None, Some(c)) => {
                let n = *c.get_ref();
                if n < 1 {
                    return Err(cx.err(
                        &c.span(),
                        &f("count"),
                        format!("{n} rods: the count must be at least 1"),
                    ));
                }
                Val {
                    si: n as f64 * rod_len.si,
                    line: cx.line(&c.span()),
                    field: f("count"),
                    text: format!("{n} rods"),
                }
            }
            (Some(l), Some(c)) => {
                let v = cx.q(l, &f("length"), Dimension::Length)?;
                let n = *c.get_ref();
                let from_count = n as f64 * rod_len.si;
                if n < 1 || (from_count - v.si).abs() > 1e-6 * v.si.abs().max(1.0) {
                    return Err(cx.err(
                        &c.span(),
                        &f("count"),
                        format!("{n} rods of {} do not make the length {}; give one of length and count", rod_len.text, v.text),
                    ));
                }
                cx.positive(&v)?;
                v
            }
            (None, None) => {
                return Err(cx.err_line(
                    rl,
                    &f("length"),
                    "missing key `length` (or `count`, the number of rods)",
                ));
            }
        };
        last_length_line = length.line;
        // A joint written longer than its taper contradicts it. (A taper shorter than the
        // default joint, e.g. a pony rod, is one joint of the taper's length in the mesh.)
        if r.rod_length.is_some() && rod_len.si > length.si * (1.0 + 1e-9) {
            return Err(cx.err_line(
                rod_len.line,
                &rod_len.field,
                format!(
                    "{} is longer than the taper ({}): a taper holds at least one rod",
                    rod_len.text, length.text
                ),
            ));
        }
        let cd = match &r.coupling_diameter {
            Some(q) => cx.q(q, &f("coupling_diameter"), Dimension::Length)?,
            None => match d::api_coupling_diameter(dia.si) {
                Some(c) => Val {
                    si: c,
                    line: rl,
                    field: f("coupling_diameter"),
                    text: format!("the API default {:.1} mm", c * 1e3),
                },
                None => {
                    return Err(cx.err_line(
                        rl,
                        &f("coupling_diameter"),
                        format!("missing key `coupling_diameter`: {} is not an API rod size with a default coupling", dia.text),
                    ))
                }
            },
        };
        cx.larger(&cd, &dia, "the rod diameter")?;
        let tid_val = Val {
            si: tubing.inner_diameter,
            line: tid.line,
            field: tid.field.clone(),
            text: tid.text.clone(),
        };
        if cd.si >= tubing.inner_diameter {
            return Err(cx.err_line(
                cd.line,
                &cd.field,
                format!("{} does not fit in the tubing: it must be smaller than tubing.inner_diameter ({})", cd.text, tid_val.text),
            ));
        }
        let cl = cx.q_or(
            &r.coupling_length,
            &f("coupling_length"),
            Dimension::Length,
            d::COUPLING_LENGTH,
            rl,
        )?;
        cx.positive(&cl)?;
        if cl.si >= rod_len.si {
            return Err(cx.err_line(
                cl.line,
                &cl.field,
                format!(
                    "{} must be shorter than the rod ({})",
                    cl.text, rod_len.text
                ),
            ));
        }
        let dens = cx.q_or(
            &r.density,
            &f("density"),
            Dimension::Density,
            d::STEEL_DENSITY,
            rl,
        )?;
        let e = cx.q_or(
            &r.elastic_modulus,
            &f("elastic_modulus"),
            Dimension::Pressure,
            d::STEEL_ELASTIC_MODULUS,
            rl,
        )?;
        rods.push(RodTaper {
            kind,
            diameter: dia.si,
            length: length.si,
            rod_length: rod_len.si,
            coupling_diameter: cd.si,
            coupling_length: cl.si,
            density: cx.positive(&dens)?,
            elastic_modulus: cx.positive(&e)?,
        });
    }
    let string_length: f64 = rods.iter().map(|r| r.length).sum();
    let survey_end = survey.stations.last().map(|s| s.md).unwrap_or(0.0);
    if string_length > survey_end + 1e-9 {
        let last = raw.rods.len() - 1;
        let field = if raw.rods[last].get_ref().length.is_some() {
            format!("rods[{last}].length")
        } else {
            format!("rods[{last}].count")
        };
        return Err(cx.err_line(
            last_length_line,
            &field,
            format!(
                "the rod string is {string_length:.2} m long but the survey ({}) ends at {survey_end:.2} m MD",
                survey.path.display()
            ),
        ));
    }

    // Guides.
    let mut guides = Vec::with_capacity(raw.guides.len());
    for (ix, g) in raw.guides.iter().enumerate() {
        let gl = cx.line(&g.span());
        let f = |k: &str| format!("guides[{ix}].{k}");
        let g = g.get_ref();
        let from = cx.q(&g.from, &f("from"), Dimension::Length)?;
        let to = cx.q(&g.to, &f("to"), Dimension::Length)?;
        cx.non_negative(&from)?;
        cx.larger(&to, &from, &f("from"))?;
        if to.si > string_length + 1e-9 {
            return Err(cx.err_line(
                to.line,
                &to.field,
                format!(
                    "{} is below the bottom of the rod string ({string_length:.2} m)",
                    to.text
                ),
            ));
        }
        let per_rod = match &g.per_rod {
            Some(p) => {
                let n = *p.get_ref();
                if !(1..=100).contains(&n) {
                    return Err(cx.err(
                        &p.span(),
                        &f("per_rod"),
                        format!("{n} is outside [1, 100] guides per rod"),
                    ));
                }
                n as u32
            }
            None => d::GUIDES_PER_ROD,
        };
        let od = cx.q(&g.outer_diameter, &f("outer_diameter"), Dimension::Length)?;
        cx.positive(&od)?;
        if od.si >= tubing.inner_diameter {
            return Err(cx.err_line(
                od.line,
                &od.field,
                format!(
                    "{} does not fit in the tubing (inner diameter {})",
                    od.text, tid.text
                ),
            ));
        }
        let len = cx.q_or(
            &g.length,
            &f("length"),
            Dimension::Length,
            d::GUIDE_LENGTH,
            gl,
        )?;
        let wf = cx.q_or(
            &g.wear_factor,
            &f("wear_factor"),
            Dimension::InversePressure,
            d::GUIDE_WEAR_FACTOR,
            gl,
        )?;
        guides.push(GuideSpec {
            from_md: from.si,
            to_md: to.si,
            per_rod,
            outer_diameter: od.si,
            length: cx.positive(&len)?,
            wear_factor: cx.non_negative(&wf)?,
        });
    }
    for (ix, g) in guides.iter().enumerate() {
        // Each guide must be larger than the rod body where it sits.
        let mut top = 0.0;
        for r in &rods {
            let bottom = top + r.length;
            if g.from_md < bottom && g.to_md > top && g.outer_diameter <= r.diameter {
                let gl = cx.line(&raw.guides[ix].span());
                return Err(cx.err_line(
                    gl,
                    &format!("guides[{ix}].outer_diameter"),
                    format!(
                        "{:.1} mm is not larger than the rod ({:.1} mm) it is fitted to",
                        g.outer_diameter * 1e3,
                        r.diameter * 1e3
                    ),
                ));
            }
            top = bottom;
        }
    }

    // Pump.
    let pl = cx.line(&raw.pump.span());
    let rp = raw.pump.get_ref();
    let plunger = cx.q(
        &rp.plunger_diameter,
        "pump.plunger_diameter",
        Dimension::Length,
    )?;
    let intake = cx.q_or(
        &rp.intake_pressure,
        "pump.intake_pressure",
        Dimension::Pressure,
        d::PUMP_INTAKE_PRESSURE,
        pl,
    )?;
    let fill = cx.num_or(&rp.fillage, "pump.fillage", d::PUMP_FILLAGE, pl)?;
    let fric = cx.q_or(
        &rp.friction,
        "pump.friction",
        Dimension::Force,
        d::PUMP_FRICTION,
        pl,
    )?;
    let pump = Pump {
        plunger_diameter: cx.positive(&plunger)?,
        intake_pressure: cx.non_negative(&intake)?,
        fillage: cx.in_range(&fill, "(0, 1]", fill.si > 0.0 && fill.si <= 1.0)?,
        friction: cx.non_negative(&fric)?,
    };

    // Fluid.
    let no_fluid = RawFluid {
        density: None,
        damping: None,
    };
    let rf = raw.fluid.as_ref().unwrap_or(&no_fluid);
    let fl = 1;
    let fd = cx.q_or(
        &rf.density,
        "fluid.density",
        Dimension::Density,
        d::FLUID_DENSITY,
        fl,
    )?;
    let fdamp = cx.num_or(&rf.damping, "fluid.damping", d::FLUID_DAMPING, fl)?;
    let fluid = Fluid {
        density: cx.positive(&fd)?,
        damping: cx.non_negative(&fdamp)?,
    };
    if let Some(r) = rods.iter().find(|r| r.density <= fluid.density) {
        return Err(cx.err_line(
            fd.line,
            "fluid.density",
            format!(
                "{} is not lighter than the rods ({} kg/m3): the string would float",
                fd.text, r.density
            ),
        ));
    }

    // Pumping unit.
    let unit = parse_unit(&cx, &raw.unit, &mut read)?;

    // Longitudinal.
    let rl = raw.longitudinal.as_ref();
    let longitudinal = {
        let seg = cx.q_or(
            &rl.and_then(|r| r.segment_length.clone()),
            "longitudinal.segment_length",
            Dimension::Length,
            d::SEGMENT_LENGTH,
            1,
        )?;
        let mu = cx.num_or(
            &rl.and_then(|r| r.friction_coefficient.clone()),
            "longitudinal.friction_coefficient",
            d::FRICTION_COEFFICIENT,
            1,
        )?;
        let tol = cx.num_or(
            &rl.and_then(|r| r.periodic_tolerance.clone()),
            "longitudinal.periodic_tolerance",
            d::PERIODIC_TOLERANCE,
            1,
        )?;
        let max_cycles = match rl.and_then(|r| r.max_cycles.as_ref()) {
            Some(m) => {
                let n = *m.get_ref();
                if !(1..=100_000).contains(&n) {
                    return Err(cx.err(
                        &m.span(),
                        "longitudinal.max_cycles",
                        format!("{n} is outside [1, 100000]"),
                    ));
                }
                n as u32
            }
            None => d::MAX_CYCLES,
        };
        let seg_len = cx.positive(&seg)?;
        if seg_len > string_length {
            return Err(cx.err_line(
                seg.line,
                &seg.field,
                format!(
                    "{} is longer than the rod string ({string_length:.2} m)",
                    seg.text
                ),
            ));
        }
        LongitudinalSettings {
            segment_length: seg_len,
            friction_coefficient: cx.non_negative(&mu)?,
            max_cycles,
            periodic_tolerance: cx.positive(&tol)?,
        }
    };

    // Transverse.
    let rtv = raw.transverse.as_ref();
    let transverse = {
        let model = match rtv.and_then(|r| r.model.as_ref()) {
            Some(m) => TransverseModel::from_number(*m.get_ref()).ok_or_else(|| {
                cx.err(
                    &m.span(),
                    "transverse.model",
                    format!("{} is not a model (use 1, 2 or 3)", m.get_ref()),
                )
            })?,
            None => d::TRANSVERSE_MODEL,
        };
        let ns = cx.q_or(
            &rtv.and_then(|r| r.node_spacing.clone()),
            "transverse.node_spacing",
            Dimension::Length,
            d::NODE_SPACING,
            1,
        )?;
        let node_spacing = cx.positive(&ns)?;
        if let Some(r) = rods.iter().find(|r| node_spacing > r.rod_length) {
            return Err(cx.err_line(
                ns.line,
                &ns.field,
                format!(
                    "{} is longer than a rod ({} m): couplings must fall on nodes",
                    ns.text, r.rod_length
                ),
            ));
        }
        let rest = cx.num_or(
            &rtv.and_then(|r| r.restitution.clone()),
            "transverse.restitution",
            d::RESTITUTION,
            1,
        )?;
        let imp = cx.q_or(
            &rtv.and_then(|r| r.impact_duration.clone()),
            "transverse.impact_duration",
            Dimension::Time,
            d::IMPACT_DURATION,
            1,
        )?;
        let damp = cx.q_or(
            &rtv.and_then(|r| r.damping.clone()),
            "transverse.damping",
            Dimension::DampingPerLength,
            d::TRANSVERSE_DAMPING,
            1,
        )?;
        let time_step = match rtv.and_then(|r| r.time_step.as_ref()) {
            Some(q) => Some(cx.positive(&cx.q(q, "transverse.time_step", Dimension::Time)?)?),
            None => None,
        };
        let contact_rule = match rtv.and_then(|r| r.contact_rule.as_ref()) {
            Some(c) => match c.get_ref().as_str() {
                "physical" => ContactForceRule::Physical,
                "paper" => ContactForceRule::Paper,
                other => {
                    return Err(cx.err(
                        &c.span(),
                        "transverse.contact_rule",
                        format!(
                            "\"{other}\" is not a contact rule (use \"physical\" or \"paper\")"
                        ),
                    ))
                }
            },
            None => d::CONTACT_RULE,
        };
        TransverseSettings {
            model,
            node_spacing,
            restitution: cx.in_range(&rest, "[0, 1]", (0.0..=1.0).contains(&rest.si))?,
            impact_duration: cx.positive(&imp)?,
            damping: cx.non_negative(&damp)?,
            time_step,
            contact_rule,
        }
    };

    // Wear.
    let rw = raw.wear.as_ref();
    let wear = {
        let twf = cx.q_or(
            &rw.and_then(|r| r.tubing_wear_factor.clone()),
            "wear.tubing_wear_factor",
            Dimension::InversePressure,
            d::TUBING_WEAR_FACTOR,
            1,
        )?;
        let rwf = cx.q_or(
            &rw.and_then(|r| r.rod_body_wear_factor.clone()),
            "wear.rod_body_wear_factor",
            Dimension::InversePressure,
            d::ROD_BODY_WEAR_FACTOR,
            1,
        )?;
        let cwf = cx.q_or(
            &rw.and_then(|r| r.coupling_wear_factor.clone()),
            "wear.coupling_wear_factor",
            Dimension::InversePressure,
            d::COUPLING_WEAR_FACTOR,
            1,
        )?;
        let run = cx.num_or(
            &rw.and_then(|r| r.runtime_fraction.clone()),
            "wear.runtime_fraction",
            d::RUNTIME_FRACTION,
            1,
        )?;
        let wall = cx.num_or(
            &rw.and_then(|r| r.allowed_wall_loss.clone()),
            "wear.allowed_wall_loss",
            d::ALLOWED_WALL_LOSS,
            1,
        )?;
        let gt = cx.q_or(
            &rw.and_then(|r| r.guide_threshold.clone()),
            "wear.guide_threshold",
            Dimension::Force,
            d::GUIDE_THRESHOLD,
            1,
        )?;
        WearSettings {
            tubing_wear_factor: cx.non_negative(&twf)?,
            rod_body_wear_factor: cx.non_negative(&rwf)?,
            coupling_wear_factor: cx.non_negative(&cwf)?,
            runtime_fraction: cx.in_range(&run, "(0, 1]", run.si > 0.0 && run.si <= 1.0)?,
            allowed_wall_loss: cx.in_range(&wall, "(0, 1)", wall.si > 0.0 && wall.si < 1.0)?,
            guide_threshold: cx.non_negative(&gt)?,
        }
    };

    // The trajectory must build (parse_survey has checked everything it needs).
    Trajectory::from_survey(&survey)?;

    Ok(Well {
        name,
        toml_path: toml_path.to_path_buf(),
        survey,
        tubing,
        rods,
        guides,
        pump,
        fluid,
        unit,
        longitudinal,
        transverse,
        wear,
    })
}

fn parse_unit(
    cx: &Ctx<'_>,
    raw: &Spanned<RawUnit>,
    read: &mut impl FnMut(&str) -> (PathBuf, std::io::Result<String>),
) -> Result<PumpingUnit, InputError> {
    let ul = cx.line(&raw.span());
    let u = raw.get_ref();
    let kind = match &u.kind {
        None => "harmonic".to_string(),
        Some(k) => k.get_ref().clone(),
    };
    let kind_err = |k: &Spanned<String>| {
        cx.err(
            &k.span(),
            "unit.kind",
            format!(
                "\"{}\" is not a unit kind (use \"harmonic\", \"conventional\" or \"measured\")",
                k.get_ref()
            ),
        )
    };
    let geometry = [
        ("A", &u.a),
        ("C", &u.c),
        ("I", &u.i),
        ("P", &u.p),
        ("H", &u.h),
        ("G", &u.g),
        ("R", &u.r),
    ];
    // Keys that belong to another kind are errors: they would be silently ignored.
    let forbid = |key: &str, span: Option<Range<usize>>, only: &str| -> Result<(), InputError> {
        match span {
            Some(s) => Err(cx.err(
                &s,
                &format!("unit.{key}"),
                format!("`{key}` is only used with kind = \"{only}\" (this unit is \"{kind}\")"),
            )),
            None => Ok(()),
        }
    };
    if kind != "conventional" {
        for (k, v) in &geometry {
            forbid(k, v.as_ref().map(|q| q.span()), "conventional")?;
        }
        forbid(
            "rotation",
            u.rotation.as_ref().map(|q| q.span()),
            "conventional",
        )?;
    }
    if kind != "measured" {
        forbid(
            "position_file",
            u.position_file.as_ref().map(|q| q.span()),
            "measured",
        )?;
    }
    let stroke = match &u.stroke {
        Some(q) => Some(cx.q(q, "unit.stroke", Dimension::Length)?),
        None => None,
    };
    let speed = match &u.speed {
        Some(q) => Some(cx.q(q, "unit.speed", Dimension::StrokeRate)?),
        None => None,
    };
    if let Some(s) = &stroke {
        cx.positive(s)?;
    }
    if let Some(s) = &speed {
        cx.positive(s)?;
    }
    let need = |v: &Option<Val>, key: &str| -> Result<f64, InputError> {
        v.as_ref().map(|v| v.si).ok_or_else(|| {
            cx.err_line(
                ul,
                &format!("unit.{key}"),
                format!("missing key `{key}` (required for kind = \"{kind}\")"),
            )
        })
    };
    match kind.as_str() {
        "harmonic" => Ok(PumpingUnit {
            kind: UnitKind::Harmonic,
            stroke: need(&stroke, "stroke")?,
            speed: need(&speed, "speed")?,
        }),
        "conventional" => {
            let mut vals = Vec::with_capacity(7);
            for (k, v) in &geometry {
                let field = format!("unit.{k}");
                let q = v
                    .as_ref()
                    .ok_or_else(|| cx.err_line(ul, &field, format!("missing key `{k}` (API 11E geometry, required for kind = \"conventional\")")))?;
                let val = cx.q(q, &field, Dimension::Length)?;
                if *k == "G" {
                    cx.non_negative(&val)?;
                } else {
                    cx.positive(&val)?;
                }
                vals.push(val);
            }
            let g = ConventionalGeometry {
                a: vals[0].si,
                c: vals[1].si,
                i: vals[2].si,
                p: vals[3].si,
                h: vals[4].si,
                g: vals[5].si,
                r: vals[6].si,
                clockwise: match &u.rotation {
                    None => true,
                    Some(r) => match r.get_ref().as_str() {
                        "clockwise" | "cw" => true,
                        "counterclockwise" | "counter-clockwise" | "ccw" => false,
                        other => {
                            return Err(cx.err(&r.span(), "unit.rotation", format!("\"{other}\" is not a rotation (use \"clockwise\" or \"counterclockwise\")")))
                        }
                    },
                },
            };
            // Four-bar assembly: crank centre to saddle bearing K; the crank turns fully when
            // |P - C| <= K - R and K + R <= P + C.
            let k = (g.i * g.i + (g.h - g.g) * (g.h - g.g)).sqrt();
            if !(g.r < k && (g.p - g.c).abs() <= k - g.r && k + g.r <= g.p + g.c) {
                return Err(cx.err_line(
                    vals[6].line,
                    "unit.R",
                    format!(
                        "the geometry cannot turn a full crank revolution (need |P - C| <= K - R and K + R <= P + C, with K = sqrt(I^2 + (H - G)^2) = {k:.3} m)"
                    ),
                ));
            }
            // Stroke from the extreme beam angles (crank and pitman in line).
            let angle = |dd: f64| {
                ((g.c * g.c + k * k - dd * dd) / (2.0 * g.c * k))
                    .clamp(-1.0, 1.0)
                    .acos()
            };
            let geo_stroke = g.a * (angle(g.p + g.r) - angle(g.p - g.r)).abs();
            let stroke_si = match &stroke {
                Some(s) => {
                    if (s.si - geo_stroke).abs() > 0.01 * geo_stroke {
                        return Err(cx.err_line(s.line, &s.field, format!("{} differs from the stroke of the unit's geometry ({geo_stroke:.3} m) by more than 1 %; leave it out", s.text)));
                    }
                    s.si
                }
                None => geo_stroke,
            };
            Ok(PumpingUnit {
                kind: UnitKind::Conventional(g),
                stroke: stroke_si,
                speed: need(&speed, "speed")?,
            })
        }
        "measured" => {
            let pf = u.position_file.as_ref().ok_or_else(|| {
                cx.err_line(
                    ul,
                    "unit.position_file",
                    "missing key `position_file` (required for kind = \"measured\")",
                )
            })?;
            let (path, text) = read(pf.get_ref());
            let text = text.map_err(|e| {
                cx.err(
                    &pf.span(),
                    "unit.position_file",
                    format!("cannot read {}: {e}", path.display()),
                )
            })?;
            let samples = parse_position_file(&text, &path)?;
            let (t0, tn) = (samples[0].0, samples[samples.len() - 1].0);
            let file_speed = 1.0 / (tn - t0);
            let file_stroke = samples.iter().map(|s| s.1).fold(0.0, f64::max);
            for (given, from_file, what) in [
                (&stroke, file_stroke, "stroke"),
                (&speed, file_speed, "speed"),
            ] {
                if let Some(v) = given {
                    if (v.si - from_file).abs() > 0.01 * from_file {
                        return Err(cx.err_line(v.line, &v.field, format!("{} differs from the position file's {what} ({from_file:.4} SI) by more than 1 %; leave it out", v.text)));
                    }
                }
            }
            Ok(PumpingUnit {
                kind: UnitKind::Measured {
                    position_file: path,
                    samples,
                },
                stroke: stroke.map(|s| s.si).unwrap_or(file_stroke),
                speed: speed.map(|s| s.si).unwrap_or(file_speed),
            })
        }
        _ => Err(match &u.kind {
            Some(k) => kind_err(k),
            None => cx.err_line(ul, "unit.kind", "unknown kind"),
        }),
    }
}
