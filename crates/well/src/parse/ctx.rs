//! The reading context: the text of well.toml, turning spans into lines, quantities into SI
//! values, and errors into messages naming file, line and key path. It is the [`Source`] the
//! checks of [`crate::validate`] name the values by.

use std::cell::RefCell;
use std::collections::HashMap;
use std::ops::Range;
use std::path::Path;

use toml::Spanned;

use crate::error::quote;
use crate::units::{parse_quantity, Dimension};
use crate::validate::{si_unit, Checker, Source, Val, Written};
use crate::InputError;

/// A quantity as written: a string with a unit (or, wrongly, a bare number).
pub(super) type Q = Spanned<toml::Value>;

/// The text of well.toml with its path, and how each value read so far was written.
pub(super) struct Ctx<'a> {
    pub path: &'a Path,
    pub text: &'a str,
    written: RefCell<HashMap<String, Written>>,
}

impl Source for Ctx<'_> {
    fn written(&self, field: &str) -> Option<Written> {
        self.written.borrow().get(field).map(|w| Written {
            line: w.line,
            field: w.field.clone(),
            text: w.text.clone(),
        })
    }
    fn error(&self, line: Option<usize>, field: &str, message: String) -> InputError {
        let e = InputError::new(self.path, message).field(field);
        match line {
            Some(l) => e.at_line(l),
            None => e,
        }
    }
}

impl<'a> Ctx<'a> {
    pub fn new(path: &'a Path, text: &'a str) -> Self {
        Ctx {
            path,
            text,
            written: RefCell::new(HashMap::new()),
        }
    }

    /// The checks, naming values as they were written here.
    pub fn checker(&self) -> Checker<'_> {
        Checker { src: self }
    }

    /// Remember how the value at `key` was written, for the checks' messages.
    pub fn record(&self, key: &str, v: &Val) {
        self.written.borrow_mut().insert(
            key.to_string(),
            Written {
                line: v.line.unwrap_or(1),
                field: v.field.clone(),
                text: v.text.clone(),
            },
        );
    }

    /// Remember that table `key` (`guides[0]`) starts at `line`.
    pub fn record_table(&self, key: &str, line: usize) {
        self.written.borrow_mut().insert(
            key.to_string(),
            Written {
                line,
                field: key.to_string(),
                text: String::new(),
            },
        );
    }

    /// An integer as written at `span` for field `key` (checked by the checks).
    pub fn record_int(&self, key: &str, n: i64, span: &Range<usize>) {
        let v = Val {
            si: n as f64,
            line: Some(self.line(span)),
            field: key.to_string(),
            text: n.to_string(),
        };
        self.record(key, &v);
    }

    pub fn line(&self, span: &Range<usize>) -> usize {
        let end = span.start.min(self.text.len());
        self.text.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1
    }

    pub fn err(&self, span: &Range<usize>, field: &str, msg: impl Into<String>) -> InputError {
        InputError::new(self.path, msg)
            .at_line(self.line(span))
            .field(field)
    }

    pub fn err_line(&self, line: usize, field: &str, msg: impl Into<String>) -> InputError {
        InputError::new(self.path, msg).at_line(line).field(field)
    }

    /// An error about a value read here.
    pub fn err_at(&self, v: &Val, msg: impl Into<String>) -> InputError {
        self.error(v.line, &v.field, msg.into())
    }

    fn read(&self, v: Val) -> Val {
        self.record(&v.field, &v);
        v
    }

    /// A required quantity.
    pub fn q(&self, q: &Q, field: &str, dim: Dimension) -> Result<Val, InputError> {
        let span = q.span();
        let text = match q.get_ref() {
            toml::Value::String(s) => s.clone(),
            toml::Value::Integer(i) => i.to_string(),
            toml::Value::Float(f) if !f.is_finite() => {
                return Err(self.err(
                    &span,
                    field,
                    format!(
                    "{f} is not a finite number (and a quantity needs a unit, such as \"22 mm\")"
                ),
                ))
            }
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
        Ok(self.read(Val {
            si,
            line: Some(self.line(&span)),
            field: field.to_string(),
            text: quote(&text),
        }))
    }

    /// An optional quantity with a default; `line` is where the table starts.
    pub fn q_or(
        &self,
        q: &Option<Q>,
        field: &str,
        dim: Dimension,
        default: f64,
        line: usize,
    ) -> Result<Val, InputError> {
        match q {
            Some(q) => self.q(q, field, dim),
            None => Ok(self.read(Val {
                si: default,
                line: Some(line),
                field: field.to_string(),
                text: format!("the default {}", fmt_si(default, dim)),
            })),
        }
    }

    /// An optional plain number with a default.
    pub fn num_or(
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
                Ok(self.read(Val {
                    si: x,
                    line: Some(self.line(&v.span())),
                    field: field.to_string(),
                    text: format!("{x}"),
                }))
            }
            None => Ok(self.read(Val {
                si: default,
                line: Some(line),
                field: field.to_string(),
                text: format!("the default {default}"),
            })),
        }
    }

    /// A TOML or deserialisation error: line from the span, key path reconstructed from the
    /// text (the table header above the error and the key on its line).
    pub fn toml_error(&self, e: &toml::de::Error) -> InputError {
        let msg = tame(e.message().trim());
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
                .message_replace(format!("unknown key {}{expected}", key_shown(name)));
        } else if let Some(name) = backticked(&msg, "missing field") {
            err = err
                .field(join(&at.table, name))
                .message_replace(format!("missing key {} (required)", key_shown(name)));
        } else if at.header {
            err = err.field(at.table);
        } else if let Some(k) = at.key {
            err = err.field(join(&at.table, &k));
        } else if !at.table.is_empty() {
            err = err.field(at.table);
        }
        if let Some(m) = invalid_type(&msg, err.field.as_deref().unwrap_or("")) {
            err = err.message_replace(m);
        }
        // The key path comes from the user's text: a 20 MB or escape-laden key is quoted short.
        err.field = err.field.map(|f| {
            if f.chars().count() <= 80 && !f.chars().any(char::is_control) {
                f
            } else {
                quote(&f)
            }
        });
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

/// A message of the TOML reader as shown: control characters escaped, and cut short, since it
/// may quote what the user wrote.
fn tame(msg: &str) -> String {
    const MAX: usize = 300;
    let mut out = String::new();
    for (n, c) in msg.chars().enumerate() {
        if n == MAX {
            out.push('…');
            break;
        }
        if c.is_control() && c != '\n' {
            out.extend(c.escape_debug());
        } else {
            out.push(c);
        }
    }
    out
}

/// serde's "invalid type: string \"62 mm\", expected struct RawTubing" in the words of
/// well.toml: what was expected at `field` and what kind of value was found (not the value,
/// which may be long or anything at all).
fn invalid_type(msg: &str, field: &str) -> Option<String> {
    let (found, expected) = msg
        .strip_prefix("invalid type: ")
        .or_else(|| msg.strip_prefix("invalid value: "))?
        .split_once(", expected ")?;
    let found = match found.split([' ', '`', '"']).next().unwrap_or("") {
        "string" => "a string".to_string(),
        "integer" => match found.split('`').nth(1) {
            Some(v) if v.len() <= 24 => format!("the integer {v}"),
            _ => "an integer".to_string(),
        },
        "floating" => "a number with a fraction".to_string(),
        "boolean" => "a boolean".to_string(),
        "map" => "a table".to_string(),
        "sequence" => "an array".to_string(),
        _ => "a value of another type".to_string(),
    };
    let key = field.rsplit('.').next().unwrap_or(field);
    let key = key.split('[').next().unwrap_or(key);
    let expected = match expected.trim() {
        e if e.starts_with("struct ") => format!("a table ([{field}])"),
        "a sequence" => format!("an array of tables (one [[{key}]] header per entry)"),
        "f64" | "f32" => "a plain number such as 0.5 (no quotes, no unit)".to_string(),
        "u8" | "u16" | "u32" | "u64" | "usize" => "a whole number, zero or more".to_string(),
        "i8" | "i16" | "i32" | "i64" | "isize" => "a whole number".to_string(),
        "a string" => "a string in double quotes".to_string(),
        "a boolean" => "true or false".to_string(),
        other => other.replace("struct ", "").to_string(),
    };
    Some(format!("expected {expected}, found {found}"))
}

/// `name` from a serde message like "unknown field `name`, expected ...".
fn backticked<'m>(msg: &'m str, prefix: &str) -> Option<&'m str> {
    let rest = msg.strip_prefix(prefix)?.trim_start();
    let rest = rest.strip_prefix('`')?;
    // A long key was cut by `tame`: the name runs to the end.
    let end = rest.find('`').unwrap_or(rest.len());
    Some(&rest[..end])
}

/// A key named in a message: `` `name` `` when short, else quoted short.
fn key_shown(name: &str) -> String {
    if name.chars().count() <= 40 && !name.ends_with('…') {
        format!("`{name}`")
    } else {
        quote(name)
    }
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
    format!("\"{v} {}\"", si_unit(dim))
}
