//! Overrides of well.toml values by dotted key (`unit.stroke`, `rods[1].diameter`), applied to
//! the parsed TOML table *before* typed parsing, so units and validation stay the well parser's.
//!
//! Rules:
//! - Missing tables on the way are created (`transverse.model = 3` works on a well.toml without
//!   a `[transverse]` section: the well parser then fills the other transverse defaults).
//! - An array of tables (`[[rods]]`) is addressed by a 0-based index, top taper first, the way
//!   the well parser names fields in its messages (`rods[0].diameter`), either in brackets
//!   (`rods[1].length`) or as a dotted segment (`rods.1.length`, the TOML manifest spelling).
//!   An index past the end is an error: an override changes tapers, it does not invent them.
//! - Replacing a whole value (`rods = [...]`) is allowed; the value's type is the well parser's
//!   business.

use std::fmt;

/// One segment of a key path.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Segment {
    Key(String),
    /// 0-based element of an array.
    Index(usize),
}

/// A dotted key path into well.toml.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct KeyPath(pub Vec<Segment>);

/// Why an override cannot be applied.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum OverrideError {
    #[error("`{key}`: empty key path")]
    Empty { key: String },
    #[error("`{key}`: bad key segment `{segment}`")]
    BadSegment { key: String, segment: String },
    #[error("`{key}`: `{at}` is a {found}, not a table")]
    NotATable {
        key: String,
        at: String,
        found: String,
    },
    #[error("`{key}`: `{at}` is a {found}, not an array of tables to index")]
    NotAnArray {
        key: String,
        at: String,
        found: String,
    },
    #[error(
        "`{key}`: index {index} is out of range, `{at}` has {len} entries (indices start at 0)"
    )]
    IndexOutOfRange {
        key: String,
        at: String,
        index: usize,
        len: usize,
    },
}

impl KeyPath {
    /// Parse `a.b`, `rods[2].diameter` or `rods.2.diameter`. Numeric segments are indices.
    pub fn parse(key: &str) -> Result<KeyPath, OverrideError> {
        let mut segs = Vec::new();
        if key.trim().is_empty() {
            return Err(OverrideError::Empty { key: key.into() });
        }
        for part in key.split('.') {
            let part = part.trim();
            let bad = || OverrideError::BadSegment {
                key: key.into(),
                segment: part.into(),
            };
            if part.is_empty() {
                return Err(bad());
            }
            // name[3][1]
            let (name, mut rest) = match part.find('[') {
                Some(i) => (&part[..i], &part[i..]),
                None => (part, ""),
            };
            if name.is_empty() {
                return Err(bad());
            }
            segs.push(Self::name_or_index(name));
            while !rest.is_empty() {
                let close = rest.find(']').ok_or_else(bad)?;
                if !rest.starts_with('[') {
                    return Err(bad());
                }
                let idx: usize = rest[1..close].trim().parse().map_err(|_| bad())?;
                segs.push(Segment::Index(idx));
                rest = &rest[close + 1..];
            }
        }
        Ok(KeyPath(segs))
    }

    /// From already-split TOML key segments (`rods.2.diameter` in a manifest table).
    pub fn from_segments<S: AsRef<str>>(segments: &[S]) -> KeyPath {
        KeyPath(
            segments
                .iter()
                .map(|s| Self::name_or_index(s.as_ref()))
                .collect(),
        )
    }

    fn name_or_index(s: &str) -> Segment {
        match s.parse::<usize>() {
            Ok(i) if s.bytes().all(|b| b.is_ascii_digit()) => Segment::Index(i),
            _ => Segment::Key(s.to_string()),
        }
    }

    /// True if `self` is `other` or lies inside it (`unit.stroke` inside `unit`).
    pub fn starts_with(&self, other: &KeyPath) -> bool {
        self.0.len() >= other.0.len() && self.0[..other.0.len()] == other.0[..]
    }
}

impl fmt::Display for KeyPath {
    /// Canonical spelling, the well parser's: `rods[1].diameter`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, s) in self.0.iter().enumerate() {
            match s {
                Segment::Key(k) => {
                    if i > 0 {
                        f.write_str(".")?;
                    }
                    f.write_str(k)?;
                }
                Segment::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

fn type_name(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::String(_) => "string",
        toml::Value::Integer(_) => "integer",
        toml::Value::Float(_) => "float",
        toml::Value::Boolean(_) => "boolean",
        toml::Value::Datetime(_) => "datetime",
        toml::Value::Array(_) => "array",
        toml::Value::Table(_) => "table",
    }
}

/// Set `path` to `value` in `table`, creating missing tables on the way. On error `table` is
/// left as it was except for tables created on the way (callers discard it then).
pub fn apply(
    table: &mut toml::Table,
    path: &KeyPath,
    value: toml::Value,
) -> Result<(), OverrideError> {
    let mut root = toml::Value::Table(std::mem::take(table));
    let result = apply_value(&mut root, path, value);
    if let toml::Value::Table(t) = root {
        *table = t;
    }
    result
}

fn apply_value(
    root: &mut toml::Value,
    path: &KeyPath,
    value: toml::Value,
) -> Result<(), OverrideError> {
    let key = path.to_string();
    let Some((last, init)) = path.0.split_last() else {
        return Err(OverrideError::Empty { key });
    };
    let mut cursor = root;
    let mut walked = KeyPath(Vec::new());
    for seg in init {
        cursor = step(cursor, seg, &walked, &key, true)?;
        walked.0.push(seg.clone());
    }
    match (last, cursor) {
        (Segment::Key(k), toml::Value::Table(t)) => {
            t.insert(k.clone(), value);
            Ok(())
        }
        (Segment::Index(i), toml::Value::Array(a)) => {
            let len = a.len();
            match a.get_mut(*i) {
                Some(slot) => {
                    *slot = value;
                    Ok(())
                }
                None => Err(OverrideError::IndexOutOfRange {
                    key,
                    at: walked.to_string(),
                    index: *i,
                    len,
                }),
            }
        }
        (Segment::Key(_), other) => Err(OverrideError::NotATable {
            key,
            at: walked.to_string(),
            found: type_name(other).into(),
        }),
        (Segment::Index(_), other) => Err(OverrideError::NotAnArray {
            key,
            at: walked.to_string(),
            found: type_name(other).into(),
        }),
    }
}

/// A value as a user would write it in a table cell: strings without quotes.
pub fn display_value(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn step<'a>(
    cursor: &'a mut toml::Value,
    seg: &Segment,
    walked: &KeyPath,
    key: &str,
    create: bool,
) -> Result<&'a mut toml::Value, OverrideError> {
    match (seg, cursor) {
        (Segment::Key(k), toml::Value::Table(t)) => {
            if create && !t.contains_key(k) {
                t.insert(k.clone(), toml::Value::Table(toml::Table::new()));
            }
            t.get_mut(k).ok_or_else(|| OverrideError::BadSegment {
                key: key.into(),
                segment: k.clone(),
            })
        }
        (Segment::Index(i), toml::Value::Array(a)) => {
            let len = a.len();
            a.get_mut(*i).ok_or_else(|| OverrideError::IndexOutOfRange {
                key: key.into(),
                at: walked.to_string(),
                index: *i,
                len,
            })
        }
        (Segment::Key(_), other) => Err(OverrideError::NotATable {
            key: key.into(),
            at: walked.to_string(),
            found: type_name(other).into(),
        }),
        (Segment::Index(_), other) => Err(OverrideError::NotAnArray {
            key: key.into(),
            at: walked.to_string(),
            found: type_name(other).into(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> toml::Table {
        text.parse().unwrap()
    }

    #[test]
    fn parses_both_spellings() {
        let a = KeyPath::parse("rods[2].diameter").unwrap();
        let b = KeyPath::parse("rods.2.diameter").unwrap();
        let c = KeyPath::from_segments(&["rods", "2", "diameter"]);
        assert_eq!(a, b);
        assert_eq!(a, c);
        assert_eq!(a.to_string(), "rods[2].diameter");
        assert!(KeyPath::parse("unit..stroke").is_err());
        assert!(KeyPath::parse("rods[x].diameter").is_err());
        assert!(KeyPath::parse("").is_err());
    }

    #[test]
    fn sets_existing_and_creates_missing_tables() {
        let mut t = table("[unit]\nstroke = \"6 m\"\nspeed = \"6 spm\"\n");
        apply(
            &mut t,
            &KeyPath::parse("unit.stroke").unwrap(),
            "5 m".into(),
        )
        .unwrap();
        apply(
            &mut t,
            &KeyPath::parse("transverse.model").unwrap(),
            3.into(),
        )
        .unwrap();
        assert_eq!(t["unit"]["stroke"].as_str(), Some("5 m"));
        assert_eq!(t["unit"]["speed"].as_str(), Some("6 spm"), "siblings kept");
        assert_eq!(t["transverse"]["model"].as_integer(), Some(3));
    }

    #[test]
    fn indexes_array_of_tables_from_zero() {
        let mut t = table("[[rods]]\ndiameter = \"25 mm\"\n[[rods]]\ndiameter = \"22 mm\"\n");
        apply(
            &mut t,
            &KeyPath::parse("rods[1].diameter").unwrap(),
            "19 mm".into(),
        )
        .unwrap();
        let rods = t["rods"].as_array().unwrap();
        assert_eq!(rods[0]["diameter"].as_str(), Some("25 mm"));
        assert_eq!(rods[1]["diameter"].as_str(), Some("19 mm"));
        let e = apply(
            &mut t,
            &KeyPath::parse("rods[2].diameter").unwrap(),
            "1 mm".into(),
        );
        assert!(matches!(
            e,
            Err(OverrideError::IndexOutOfRange {
                index: 2,
                len: 2,
                ..
            })
        ));
        assert_eq!(
            t["rods"].as_array().unwrap().len(),
            2,
            "table intact after an error"
        );
    }

    #[test]
    fn refuses_to_descend_into_a_scalar() {
        let mut t = table("name = \"w\"\n");
        let e = apply(&mut t, &KeyPath::parse("name.first").unwrap(), 1.into());
        assert!(matches!(e, Err(OverrideError::NotATable { .. })), "{e:?}");
        assert_eq!(t["name"].as_str(), Some("w"));
    }
}
