//! Reading a case: TOML with serde, `--set` overrides, the `[[initial]]`
//! particle files. Every error names the file (or the `--set` argument),
//! the line and the key.

use super::Case;
use super::check::{check, key};
use std::fmt;
use std::path::Path;

/// A bad-input error: where, which key, what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigError {
    /// The file, or `--set KEY=VALUE` when an override is at fault.
    pub source: String,
    pub line: Option<usize>,
    pub key: String,
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: ", self.source, l)?,
            None => write!(f, "{}: ", self.source)?,
        }
        if self.key.is_empty() {
            write!(f, "{}", escaped(&self.message))
        } else {
            write!(
                f,
                "key `{}`: {}",
                escaped(&self.key),
                escaped(&self.message)
            )
        }
    }
}

/// A key or a value quoted from a hostile file may hold control characters
/// (terminal escapes) or bidirectional overrides: those are shown escaped.
fn escaped(text: &str) -> String {
    text.chars()
        .map(|c| {
            let bidi = matches!(c, '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}');
            if (c.is_control() && c != '\n') || bidi {
                c.escape_unicode().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

impl std::error::Error for ConfigError {}

/// One `--set KEY=VALUE` override.
#[derive(Debug, Clone)]
pub struct Override {
    pub key: String,
    pub raw: String,
}

impl Override {
    pub fn parse(arg: &str) -> Result<Self, ConfigError> {
        match arg.split_once('=') {
            Some((k, v)) if !k.trim().is_empty() => Ok(Self {
                key: k.trim().to_string(),
                raw: v.trim().to_string(),
            }),
            _ => Err(ConfigError {
                source: format!("--set {arg}"),
                line: None,
                key: String::new(),
                message: "expected KEY=VALUE, e.g. --set simulation.end_time=0.2".into(),
            }),
        }
    }
    fn origin(&self) -> String {
        format!("--set {}={}", self.key, self.raw)
    }
    /// The value as TOML (number, bool, array, quoted string); a bare word,
    /// or text that is more than one value (`1\n[kernel]`), is a string.
    fn value(&self) -> toml::Value {
        let doc = format!("v = {}", self.raw);
        match toml::from_str::<toml::Table>(&doc) {
            Ok(mut t) if t.len() == 1 => t
                .remove("v")
                .unwrap_or(toml::Value::String(self.raw.clone())),
            _ => toml::Value::String(self.raw.clone()),
        }
    }
}

/// A path into the case: `phase.0.viscosity` is ["phase", "0", "viscosity"].
pub fn split_key(key: &str) -> Vec<String> {
    key.split('.').map(str::to_string).collect()
}

/// Read and validate a case file with overrides applied.
pub fn load(path: &Path, overrides: &[Override]) -> Result<Case, ConfigError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ConfigError {
        source: name.clone(),
        line: None,
        key: String::new(),
        message: format!("cannot read the case file: {e}"),
    })?;
    parse(&name, &text, overrides)
}

pub fn parse(name: &str, text: &str, overrides: &[Override]) -> Result<Case, ConfigError> {
    let mut case = parse_settings(name, text, overrides)?;
    read_initial(&mut case, name, text)?;
    Ok(case)
}

/// `parse` without reading the `[[initial]]` particle files: the case of a
/// run being resumed, whose particles come from its checkpoint.
pub fn parse_settings(name: &str, text: &str, overrides: &[Override]) -> Result<Case, ConfigError> {
    // First pass on the text itself, so type and unknown-key errors carry lines.
    let case: Case = toml::from_str(text).map_err(|e| toml_error(name, text, &e))?;
    let case = if overrides.is_empty() {
        case
    } else {
        let table: toml::Table = toml::from_str(text).map_err(|e| toml_error(name, text, &e))?;
        let mut root = toml::Value::Table(table);
        for o in overrides {
            apply_override(&mut root, o)?;
            // Deserialize after each override so an error names the one at fault.
            root.clone().try_into::<Case>().map_err(|e| ConfigError {
                source: o.origin(),
                line: None,
                key: o.key.clone(),
                message: e.message().trim().to_string(),
            })?;
        }
        root.try_into::<Case>().map_err(|e| ConfigError {
            source: name.to_string(),
            line: None,
            key: String::new(),
            message: e.message().trim().to_string(),
        })?
    };
    if let Err((path, message)) = check(&case) {
        let key = path.join(".");
        let origin = overrides
            .iter()
            .rev()
            .find(|o| key.starts_with(&o.key) || o.key.starts_with(&key));
        return Err(match origin {
            Some(o) => ConfigError {
                source: o.origin(),
                line: None,
                key,
                message,
            },
            None => ConfigError {
                source: name.to_string(),
                line: locate(text, &path),
                key,
                message,
            },
        });
    }
    let mut case = case;
    case.output.resolve();
    Ok(case)
}

/// Reads the `[[initial]]` particle files, relative to the case file's
/// folder, and keeps each path absolute: the run's `settings.toml` is read
/// again from other folders (`render`, `resume`), where a path relative to
/// the folder the run was started in would name another file.
fn read_initial(case: &mut Case, name: &str, text: &str) -> Result<(), ConfigError> {
    let base = Path::new(name).parent().map(Path::to_path_buf);
    for (i, init) in case.initial.iter_mut().enumerate() {
        if init.file.is_relative()
            && let Some(b) = &base
        {
            init.file = b.join(&init.file);
        }
        if let Ok(full) = std::path::absolute(&init.file) {
            init.file = full;
        }
        let path = key(&["initial", &i.to_string(), "file"]);
        init.rows = crate::io::read_particle_csv(&init.file).map_err(|message| ConfigError {
            source: name.to_string(),
            line: locate(text, &path),
            key: path.join("."),
            message,
        })?;
        if init.rows.is_empty() {
            return Err(ConfigError {
                source: name.to_string(),
                line: locate(text, &path),
                key: path.join("."),
                message: format!("{}: holds no particles", init.file.display()),
            });
        }
    }
    if let Some((i, message)) = initial_doubling(case) {
        let path = key(&["initial", &i.to_string(), "file"]);
        return Err(ConfigError {
            source: name.to_string(),
            line: locate(text, &path),
            key: path.join("."),
            message,
        });
    }
    Ok(())
}

/// The first `[[initial]]` file whose rows would double the mass
/// somewhere, and why: a row repeated (the same point twice, in its file or
/// an earlier one), inside a block, or inside a fill's height range (issue
/// 17: co-located particles move together forever).
fn initial_doubling(case: &Case) -> Option<(usize, String)> {
    // Line k + 2 of a file holds row k (the header is line 1).
    let line = |k: usize| k + 2;
    // Every point read so far: its file and row.
    let mut seen = std::collections::HashMap::new();
    for (i, init) in case.initial.iter().enumerate() {
        let file = init.file.display();
        let why = |m: String| Some((i, m));
        for (k, r) in init.rows.iter().enumerate() {
            if let Some((f, j)) = seen.insert(r.pos.map(f64::to_bits), (i, k)) {
                let earlier = if f == i {
                    format!("line {}", line(j))
                } else {
                    format!("line {} of initial.{f}.file", line(j))
                };
                return why(format!(
                    "{file}:{}: the point {:?} repeats {earlier}: two particles there would double the mass and move together",
                    line(k),
                    r.pos
                ));
            }
            let inside = |min: [f64; 3], max: [f64; 3]| {
                (0..3).all(|c| r.pos[c] > min[c] && r.pos[c] < max[c])
            };
            if let Some(b) = case.blocks.iter().position(|b| inside(b.min, b.max)) {
                return why(format!(
                    "{file}:{}: the point {:?} lies inside block {b}: the mass there would be doubled",
                    line(k),
                    r.pos
                ));
            }
            if let Some(f) = case
                .fills
                .iter()
                .position(|f| r.pos[2] < f.height && f.from.is_none_or(|from| r.pos[2] > from))
            {
                return why(format!(
                    "{file}:{}: the point {:?} lies within fill {f}'s height: the fill and the file would double the mass there",
                    line(k),
                    r.pos
                ));
            }
        }
    }
    None
}

fn apply_override(root: &mut toml::Value, o: &Override) -> Result<(), ConfigError> {
    let err = |message: String| ConfigError {
        source: o.origin(),
        line: None,
        key: o.key.clone(),
        message,
    };
    let path = split_key(&o.key);
    let (last, parents) = path
        .split_last()
        .expect("split yields at least one segment");
    let mut cur = root;
    for seg in parents {
        cur = match cur {
            toml::Value::Table(t) => t
                .entry(seg.clone())
                .or_insert_with(|| toml::Value::Table(toml::Table::new())),
            toml::Value::Array(a) => {
                let idx: usize = seg
                    .parse()
                    .map_err(|_| err(format!("`{seg}` is not an index into the array")))?;
                let len = a.len();
                a.get_mut(idx).ok_or_else(|| {
                    err(format!(
                        "index {idx} is out of range (the array has {len} entries)"
                    ))
                })?
            }
            _ => return Err(err(format!("`{seg}` is not a table"))),
        };
    }
    match cur {
        toml::Value::Table(t) => {
            if !matches!(o.value(), toml::Value::Array(_)) {
                match t.get(last) {
                    Some(toml::Value::Table(_)) => {
                        return Err(err(format!(
                            "is a table: set its keys one by one, e.g. {}.KEY=VALUE",
                            o.key
                        )));
                    }
                    Some(toml::Value::Array(_)) => {
                        return Err(err(format!(
                            "holds an array: give a whole one in TOML syntax, e.g. [\"vtu\", \"csv\"] or [0.0, 0.0, -9.81], or one entry by index, {}.0=VALUE",
                            o.key
                        )));
                    }
                    _ => {}
                }
            }
            t.insert(last.clone(), o.value());
        }
        toml::Value::Array(a) => {
            let idx: usize = last
                .parse()
                .map_err(|_| err(format!("`{last}` is not an index into the array")))?;
            let len = a.len();
            *a.get_mut(idx).ok_or_else(|| {
                err(format!(
                    "index {idx} is out of range (the array has {len} entries)"
                ))
            })? = o.value();
        }
        _ => return Err(err("the parent of this key is not a table".into())),
    }
    Ok(())
}

fn toml_error(name: &str, text: &str, e: &toml::de::Error) -> ConfigError {
    // A missing top-level table is reported at the empty span 0..0: the
    // whole file, no line or key (line 1 may be a comment).
    let span = e.span().filter(|s| *s != (0..0));
    let line = span.clone().map(|s| line_of(text, s.start));
    let key = span
        .clone()
        .map(|s| key_at(text, s.start))
        .unwrap_or_default();
    // `key =` with nothing after it reads to the parser as an unquoted
    // string; say what is missing.
    let bare = span.is_some_and(|s| {
        let start = text[..s.start.min(text.len())]
            .rfind('\n')
            .map_or(0, |i| i + 1);
        let line = text[start..].lines().next().unwrap_or("");
        line.split_once('=')
            .is_some_and(|(_, v)| v.split('#').next().unwrap_or("").trim().is_empty())
    });
    let message = if bare {
        "no value after `=`: give one (a number, a quoted string, true or false, an array)".into()
    } else {
        e.message().trim().to_string()
    };
    ConfigError {
        source: name.to_string(),
        line,
        key,
        message,
    }
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// The dotted key written on the line at `offset`, prefixed by its table header.
fn key_at(text: &str, offset: usize) -> String {
    let offset = offset.min(text.len());
    let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line = text[start..].lines().next().unwrap_or("").trim();
    let header = text[..start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    let local = match line.split_once('=') {
        Some((k, _)) => k.trim().to_string(),
        None if line.starts_with('[') => {
            return line
                .trim_matches(|c| c == '[' || c == ']')
                .trim()
                .to_string();
        }
        None => line.to_string(),
    };
    match header {
        Some(h) if !h.is_empty() => format!("{h}.{local}"),
        _ => local,
    }
}

/// The line holding the key at `path` (array entries by index), or its nearest parent.
fn locate(text: &str, path: &[String]) -> Option<usize> {
    use toml::de::{DeTable, DeValue};
    let doc = DeTable::parse(text).ok()?;
    let mut best = None;
    let mut table = doc.get_ref();
    let mut value: Option<&toml::Spanned<DeValue>> = None;
    for seg in path {
        let next = match value.map(|v| v.get_ref()) {
            None => table
                .iter()
                .find(|(k, _)| k.get_ref().as_ref() == seg.as_str())
                .map(|(k, v)| (k.span(), v)),
            Some(DeValue::Table(t)) => {
                table = t;
                t.iter()
                    .find(|(k, _)| k.get_ref().as_ref() == seg.as_str())
                    .map(|(k, v)| (k.span(), v))
            }
            Some(DeValue::Array(a)) => {
                let idx: usize = seg.parse().ok()?;
                a.get(idx).map(|v| (v.span(), v))
            }
            _ => None,
        };
        match next {
            Some((span, v)) => {
                best = Some(line_of(text, span.start));
                value = Some(v);
            }
            None => break,
        }
    }
    best
}
