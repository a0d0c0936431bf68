//! The one error type of configuration: file, line, key path, what was expected; serde's
//! and libyaml's messages put in words.

use super::text::{did_you_mean, hint_and_list};

/// A configuration error, printed as `file:line: key.path: message`.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigError {
    /// The file the value came from (or `<embedded default scenario>`, `<ros parameter>`).
    pub file: String,
    /// 1-based line of the offending key, when known.
    pub line: Option<usize>,
    /// 1-based column, for YAML syntax errors (where the parser stopped).
    pub column: Option<usize>,
    /// Dotted key path, e.g. `vessel.mass_kg` or `thrusters[1].k_ahead`.
    pub key_path: String,
    /// What was wrong and what was expected.
    pub message: String,
}

impl std::fmt::Display for ConfigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.line, self.column) {
            (Some(line), Some(column)) => write!(f, "{}:{line}:{column}: ", self.file)?,
            (Some(line), None) => write!(f, "{}:{line}: ", self.file)?,
            (None, _) => write!(f, "{}: ", self.file)?,
        }
        if !self.key_path.is_empty() {
            write!(f, "{}: ", self.key_path)?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for ConfigError {}

impl ConfigError {
    pub fn new(
        file: &str,
        line: Option<usize>,
        key_path: &str,
        message: impl Into<String>,
    ) -> Self {
        Self {
            file: file.to_string(),
            line,
            column: None,
            key_path: key_path.to_string(),
            message: message.into(),
        }
    }

    /// An error at `key_path`, its line looked up in the YAML `text` it came from.
    pub fn at(file: &str, text: &str, key_path: &str, message: impl Into<String>) -> Self {
        Self::new(file, locate_line(text, key_path), key_path, message)
    }
}

/// Deserialize `T` from YAML `text`; errors name `origin`, the line, the key path
/// (`serde_path_to_error`) and what was expected, in words; a syntax error is explained
/// with its line and column.
pub fn parse_yaml<T: serde::de::DeserializeOwned>(
    text: &str,
    origin: &str,
) -> Result<T, ConfigError> {
    let de = serde_yaml::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        // serde_yaml hands over the events read before a syntax error, so a type error on
        // them (an unclosed `{` swallows the next line into a value) may come first: the
        // syntax error, if any, is the one to report.
        if let Err(syntax) = serde_yaml::from_str::<serde_yaml::Value>(text) {
            return syntax_error(origin, text, &syntax);
        }
        let path = clean_path(&e.path().to_string());
        let inner = e.into_inner();
        let msg = strip_path_prefix(&strip_location(&inner.to_string()), &path);
        // A missing field is reported at the mapping that lacks it (serde_yaml points
        // at the mapping's first entry, often below its comments).
        let line = if msg.starts_with("missing field") && !path.is_empty() {
            locate_line(text, &path)
        } else {
            None
        }
        .or_else(|| inner.location().map(|l| l.line()))
        .or_else(|| locate_line(text, &path));
        ConfigError::new(origin, line, &path, plain(&msg))
    })
}

/// A YAML syntax error of `text` (what libyaml reports) as a ConfigError at the line and
/// column to look at, saying what is wrong and how to write it instead.
pub fn syntax_error(origin: &str, text: &str, e: &serde_yaml::Error) -> ConfigError {
    let raw = e.to_string();
    let (problem, context) = match raw.split_once(", while ") {
        Some((p, c)) => (p, Some(c)),
        None => (raw.as_str(), None),
    };
    let (problem, at) = split_mark(problem);
    let at = at.or_else(|| e.location().map(|l| (l.line(), l.column())));
    let (context, context_at) = match context {
        Some(c) => {
            let (c, m) = split_mark(c);
            (Some(c), m)
        }
        None => (None, None),
    };
    let lines: Vec<&str> = text.lines().collect();
    let line_text = |n: usize| lines.get(n.wrapping_sub(1)).copied().unwrap_or("");
    let indent = |l: &str| l.len() - l.trim_start_matches(' ').len();
    // The content line before line `n` (1-based), skipping blanks and comments.
    let previous = |n: usize| {
        (1..n).rev().find(|&i| {
            let t = line_text(i).trim();
            !t.is_empty() && !t.starts_with('#')
        })
    };
    let key_of = |l: &str| {
        let t = l.trim_start().trim_start_matches("- ");
        t.split(':').next().unwrap_or(t).trim().to_string()
    };
    let (mut line, mut column) = at.map_or((None, None), |(l, c)| (Some(l), Some(c)));
    let message = match problem {
        "found character that cannot start any token"
        | "found a tab character that violates indentation"
            if at.is_some_and(|(l, _)| line_text(l).contains('\t')) =>
        {
            let l = at.map(|(l, _)| l).unwrap_or(0);
            column = line_text(l).find('\t').map(|c| c + 1).or(column);
            "a tab character: YAML indents with spaces only; replace the tab with spaces"
                .to_string()
        }
        "found character that cannot start any token" => {
            let c = at
                .and_then(|(l, c)| line_text(l).chars().nth(c.saturating_sub(1)))
                .map(|c| format!("'{c}' "))
                .unwrap_or_default();
            format!("the character {c}cannot start a value here: put the value in quotes")
        }
        p if p.starts_with("did not find expected ',' or '") => {
            let (open, close, what) = if p.ends_with("'}'") {
                ('{', '}', "mapping")
            } else {
                ('[', ']', "list")
            };
            match context_at {
                Some((l, c)) if !closed_on_its_line(line_text(l), c, open, close) => {
                    (line, column) = (Some(l), Some(c));
                    format!(
                        "this '{open}' is never closed: end the {what} with '{close}' on the same line (or give its items as lines of their own, without '{open}')"
                    )
                }
                _ => format!(
                    "expected ',' between the items of a {what} in '{open}...{close}' (or its closing '{close}')"
                ),
            }
        }
        "mapping values are not allowed in this context" => {
            let l = line.unwrap_or(0);
            let here = line_text(l);
            let prev = previous(l).map(|p| (p, line_text(p)));
            match prev {
                Some((p, pt)) if !pt.contains(':') && !pt.trim_start().starts_with('-') => {
                    (line, column) = (Some(p), Some(indent(pt) + 1));
                    let t = pt.trim();
                    let fix = match t.split_once(' ') {
                        Some((k, v)) => format!("'{k}: {}'", v.trim()),
                        None => format!("'{t}:'"),
                    };
                    format!("'{t}' has no ':' after its key: write {fix}")
                }
                Some((p, pt)) if indent(here) > indent(pt) && !pt.trim_end().ends_with(':') => {
                    column = Some(indent(here) + 1);
                    format!(
                        "'{}' is indented more than '{}' on line {p}, which already has a value: keys of one mapping start in the same column (column {} here)",
                        key_of(here),
                        key_of(pt),
                        indent(pt) + 1
                    )
                }
                _ => "a value with ': ' in it: put the value in quotes".to_string(),
            }
        }
        "did not find expected key" => {
            let l = line.unwrap_or(0);
            let here = line_text(l);
            match previous(l).map(|p| (p, line_text(p))) {
                Some((p, pt)) => format!(
                    "'{}' is indented to column {}, the keys above it to column {} (line {p}): keys of one mapping start in the same column",
                    key_of(here),
                    indent(here) + 1,
                    indent(pt) + 1
                ),
                None => "a key is indented wrongly: keys of one mapping start in the same column".into(),
            }
        }
        "did not find expected '-' indicator" => {
            let l = line.unwrap_or(0);
            let here = line_text(l);
            // The item above: `- first_key: ...`, its keys in the column after `- `.
            let item = (1..l)
                .rev()
                .map(|i| (i, line_text(i)))
                .find(|(_, t)| t.trim_start().starts_with("- ") && indent(t) < indent(here));
            match item {
                Some((i, t)) => format!(
                    "'{}' is indented to column {}, the keys of the list item on line {i} ('{}') start in column {}: line it up with them, or start a new item with '- ' in column {}",
                    key_of(here),
                    indent(here) + 1,
                    key_of(t),
                    indent(t) + 3,
                    indent(t) + 1
                ),
                None => format!(
                    "'{}' is indented to column {}, which is no key's column of the list above it",
                    key_of(here),
                    indent(here) + 1
                ),
            }
        }
        "could not find expected ':'" => {
            let (l, c) = context_at.or(at).unwrap_or((0, 0));
            (line, column) = (Some(l), Some(c));
            let t = line_text(l).trim();
            let fix = match t.split_once(' ') {
                Some((k, v)) => format!("'{k}: {}'", v.trim()),
                None => format!("'{t}:'"),
            };
            format!("'{t}' has no ':' after its key: write {fix}")
        }
        "found unexpected end of stream" if context.is_some_and(|c| c.contains("quoted")) => {
            (line, column) = context_at.map_or((line, column), |(l, c)| (Some(l), Some(c)));
            "this quote is never closed: end the text with the same quote".into()
        }
        p if p.starts_with("duplicate entry with key ") => {
            let key = p["duplicate entry with key ".len()..].trim_matches('"');
            let hits: Vec<usize> = lines
                .iter()
                .enumerate()
                .filter(|(_, l)| {
                    let t = l.trim_start().trim_start_matches("- ");
                    t.strip_prefix(key)
                        .is_some_and(|r| r.trim_start().starts_with(':'))
                })
                .map(|(i, _)| i + 1)
                .collect();
            if let Some(&second) = hits.get(1) {
                (line, column) = (Some(second), Some(indent(line_text(second)) + 1));
            }
            format!("key '{key}' given twice in the same mapping")
        }
        _ => match context {
            Some(c) => format!("{problem}, while {c}"),
            None => problem.to_string(),
        },
    };
    ConfigError {
        file: origin.to_string(),
        line,
        column,
        key_path: String::new(),
        message: format!("YAML syntax: {message}"),
    }
}

/// "what happened at line L column C" -> ("what happened", Some((L, C))).
fn split_mark(s: &str) -> (&str, Option<(usize, usize)>) {
    if let Some(i) = s.rfind(" at line ") {
        if let Some((l, c)) = s[i + " at line ".len()..].split_once(" column ") {
            if let (Ok(l), Ok(c)) = (l.trim().parse(), c.trim().parse()) {
                return (&s[..i], Some((l, c)));
            }
        }
    }
    (s, None)
}

/// Whether the `open` bracket at 1-based `column` of `line` is closed later on that line
/// (brackets inside quotes and comments not counted).
fn closed_on_its_line(line: &str, column: usize, open: char, close: char) -> bool {
    let mut depth = 0i32;
    let mut quote: Option<char> = None;
    for c in line.chars().skip(column.saturating_sub(1)) {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None => match c {
                '\'' | '"' => quote = Some(c),
                '#' => return false,
                c if c == open => depth += 1,
                c if c == close => {
                    depth -= 1;
                    if depth == 0 {
                        return true;
                    }
                }
                _ => {}
            },
        }
    }
    false
}

/// serde_yaml starts some messages with the path (`rigid_body: unknown field ...`);
/// the path is reported separately.
fn strip_path_prefix(msg: &str, path: &str) -> String {
    if let Some(i) = msg.find(": ") {
        let head = &msg[..i];
        if !head.contains(' ') && path.starts_with(head) {
            return msg[i + 2..].to_string();
        }
    }
    msg.to_string()
}

/// Deserialize `T` from a YAML value that sits at `prefix` in the file `origin` whose
/// source is `text` (e.g. an inline vessel inside a scenario).
pub fn parse_value<T: serde::de::DeserializeOwned>(
    value: serde_yaml::Value,
    origin: &str,
    text: &str,
    prefix: &str,
) -> Result<T, ConfigError> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = join_path(prefix, &clean_path(&e.path().to_string()));
        let inner = e.into_inner();
        ConfigError::at(
            origin,
            text,
            &path,
            plain(&strip_location(&inner.to_string())),
        )
    })
}

/// `a` + `.` + `b`, either may be empty; `b` may start with `[`.
pub fn join_path(a: &str, b: &str) -> String {
    if a.is_empty() {
        b.to_string()
    } else if b.is_empty() {
        a.to_string()
    } else if b.starts_with('[') {
        format!("{a}{b}")
    } else {
        format!("{a}.{b}")
    }
}

/// serde_path_to_error writes `.` for the root; we want an empty path there.
fn clean_path(p: &str) -> String {
    if p == "." {
        String::new()
    } else {
        p.to_string()
    }
}

/// serde_yaml appends " at line L column C"; the line is reported separately.
fn strip_location(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(i) if msg[i..].contains(" column ") => msg[..i].to_string(),
        _ => msg.to_string(),
    }
}

/// The 1-based line of a dotted key path (`a.b[2].c`) in block-style YAML text, or the
/// line of the deepest part of the path that was found. serde_yaml keeps no spans after
/// parsing, so semantic checks (negative mass, asymmetric matrix) find their line here.
pub fn locate_line(text: &str, key_path: &str) -> Option<usize> {
    let lines: Vec<&str> = text.lines().collect();
    let indent = |l: &str| l.len() - l.trim_start().len();
    let is_content = |l: &str| {
        let t = l.trim_start();
        !t.is_empty() && !t.starts_with('#')
    };
    // Search window: [start, end) lines, children indented more than `parent_indent`.
    let (mut start, mut end, mut parent_indent): (usize, usize, isize) = (0, lines.len(), -1);
    let mut found: Option<usize> = None;
    for part in key_path.split('.').filter(|p| !p.is_empty()) {
        let (key, indices) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        // Find `key:` at the shallowest indentation inside the window.
        let mut hit = None;
        for (i, l) in lines.iter().enumerate().take(end).skip(start) {
            if !is_content(l) || (indent(l) as isize) <= parent_indent {
                continue;
            }
            let t = l.trim_start().trim_start_matches("- ");
            if t.starts_with(key) && t[key.len()..].trim_start().starts_with(':') {
                hit = Some(i);
                break;
            }
        }
        let Some(mut i) = hit else {
            return found.map(|l| l + 1);
        };
        found = Some(i);
        let key_indent = indent(lines[i]) as isize;
        // The block of this key ends at the next content line indented no deeper.
        let mut block_end = lines.len();
        for (j, l) in lines.iter().enumerate().take(end).skip(i + 1) {
            if is_content(l)
                && (indent(l) as isize) <= key_indent
                && !l.trim_start().starts_with("- ")
            {
                block_end = j;
                break;
            }
        }
        (start, end, parent_indent) = (i + 1, block_end, key_indent);
        // Each [n] picks the n-th `- ` item of the block.
        for idx in indices.split(['[', ']']).filter(|s| !s.is_empty()) {
            let Ok(n) = idx.parse::<usize>() else { break };
            let items: Vec<usize> = (start..end)
                .filter(|&j| lines[j].trim_start().starts_with("- ") || lines[j].trim() == "-")
                .collect();
            let item_indent = items.first().map(|&j| indent(lines[j]));
            let items: Vec<usize> = items
                .into_iter()
                .filter(|&j| Some(indent(lines[j])) == item_indent)
                .collect();
            let Some(&j) = items.get(n) else {
                return found.map(|l| l + 1);
            };
            i = j;
            found = Some(i);
            let next = items.get(n + 1).copied().unwrap_or(end);
            // Keys of an item sit at the item's indent + 2.
            (start, end, parent_indent) = (i, next, indent(lines[i]) as isize + 1);
        }
    }
    found.map(|l| l + 1)
}

/// serde's message in words a user of a YAML file knows: keys and values rather than
/// fields and variants, "a number" rather than "f64", a suggestion where a name is close
/// to one of those expected. Messages of our own pass through unchanged.
pub fn plain(msg: &str) -> String {
    if let Some(rest) = msg.strip_prefix("unknown field ") {
        if let Some((name, names)) = name_and_alternatives(rest) {
            return unknown("key", &name, &names, "the keys here");
        }
    }
    if let Some(rest) = msg.strip_prefix("unknown variant ") {
        if let Some((name, names)) = name_and_alternatives(rest) {
            return unknown("value", &name, &names, "the values here");
        }
    }
    if let Some(rest) = msg.strip_prefix("missing field ") {
        if let Some(name) = backticked(rest).filter(|(_, tail)| tail.is_empty()) {
            return format!("missing key '{}'", name.0);
        }
    }
    if let Some(rest) = msg.strip_prefix("duplicate field ") {
        if let Some(name) = backticked(rest).filter(|(_, tail)| tail.is_empty()) {
            return format!("key '{}' given twice", name.0);
        }
    }
    for head in ["invalid type: ", "invalid value: "] {
        if let Some(rest) = msg.strip_prefix(head) {
            if let Some((got, expected)) = rest.rsplit_once(", expected ") {
                return format!(
                    "expected {}, got {}",
                    expected_words(expected),
                    got_words(got)
                );
            }
        }
    }
    if let Some(rest) = msg.strip_prefix("invalid length ") {
        if let Some((n, expected)) = rest.split_once(", expected ") {
            return format!(
                "expected {}, got {}",
                expected_words(expected),
                count_items(n)
            );
        }
    }
    if let Some(name) = msg.strip_prefix("data did not match any variant of untagged enum ") {
        return match name {
            "VesselClassRef" => "expected a vessel class number 1..17 or its name".into(),
            _ => "not one of the forms this value takes".into(),
        };
    }
    msg.to_string()
}

/// "`x`, expected one of `a`, `b`" (or "`a` or `b`", "`a`", "there are no fields") ->
/// ("x", [a, b]).
fn name_and_alternatives(text: &str) -> Option<(String, Vec<String>)> {
    let (name, rest) = backticked(text)?;
    let rest = rest.strip_prefix(", ")?;
    if rest.starts_with("there are no ") {
        return Some((name.to_string(), Vec::new()));
    }
    let mut list = rest.strip_prefix("expected ")?;
    list = list.strip_prefix("one of ").unwrap_or(list);
    let names = list
        .split(['`'])
        .enumerate()
        .filter(|(i, _)| i % 2 == 1)
        .map(|(_, n)| n.to_string())
        .collect();
    Some((name.to_string(), names))
}

/// "`x` and the rest" -> ("x", " and the rest").
fn backticked(text: &str) -> Option<(&str, &str)> {
    let rest = text.strip_prefix('`')?;
    let end = rest.find('`')?;
    Some((&rest[..end], &rest[end + 1..]))
}

/// How many names are listed after a suggestion (a longer list is left to the docs).
const SHORT_LIST: usize = 8;

fn unknown(what: &str, name: &str, names: &[String], list_intro: &str) -> String {
    let hint = did_you_mean(name, names);
    if names.is_empty() {
        format!("unknown {what} '{name}': none is expected here")
    } else if !hint.is_empty() && names.len() > SHORT_LIST {
        format!("unknown {what} '{name}'{hint}")
    } else {
        format!(
            "unknown {what} '{name}'{}",
            hint_and_list(name, names, list_intro)
        )
    }
}

/// serde's name of what a value should have been, in words.
fn expected_words(expected: &str) -> String {
    let words = match expected {
        "f64" | "f32" | "a float" => "a number",
        "u8" => "a whole number from 0 to 255",
        "u16" => "a whole number from 0 to 65535",
        "u32" | "u64" | "u128" | "usize" => "a whole number >= 0",
        "i8" | "i16" | "i32" | "i64" | "i128" | "isize" => "a whole number",
        "a boolean" => "true or false",
        "a string" | "a borrowed string" | "a character" | "path string" => "text",
        "a sequence" => "a list",
        "a map" => "a mapping (key: value lines)",
        "unit" => "no value",
        _ if expected.starts_with("struct ")
            || expected.starts_with("internally tagged enum ")
            || expected.starts_with("a YAML mapping") =>
        {
            "a mapping (key: value lines)"
        }
        _ if expected.starts_with("enum ") => "a name",
        _ => {
            for head in ["an array of length ", "a tuple of size ", "tuple of "] {
                if let Some(n) = expected.strip_prefix(head) {
                    let n = n.trim_end_matches(" elements");
                    return format!("a list of {}", count_items(n));
                }
            }
            expected
        }
    };
    words.to_string()
}

/// serde's description of the value found (`string "heavy"`, `integer `5``), in words.
fn got_words(got: &str) -> String {
    if let Some(s) = got.strip_prefix("string ") {
        let s = s.trim_matches('"');
        return if s.is_empty() {
            "empty text".into()
        } else {
            format!("the text '{s}'")
        };
    }
    for head in ["integer ", "floating point ", "boolean ", "character "] {
        if let Some(v) = got.strip_prefix(head) {
            return v.trim_matches('`').to_string();
        }
    }
    match got {
        "unit value" => "nothing (an empty value)".into(),
        "sequence" => "a list".into(),
        "map" => "a mapping".into(),
        other => other.to_string(),
    }
}

fn count_items(n: &str) -> String {
    match n.trim() {
        "1" => "1 item".into(),
        n => format!("{n} items"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const YAML: &str = "\
name: otter
# comment
rigid_body:
  mass_kg: 55.0
  inertia:
    about: cg
thrusters:
  - name: port
    k_ahead: 0.01
  - name: starboard
    k_ahead: -1.0
";

    #[test]
    fn finds_nested_keys_and_list_items() {
        assert_eq!(locate_line(YAML, "name"), Some(1));
        assert_eq!(locate_line(YAML, "rigid_body.mass_kg"), Some(4));
        assert_eq!(locate_line(YAML, "rigid_body.inertia.about"), Some(6));
        assert_eq!(locate_line(YAML, "thrusters[1].k_ahead"), Some(11));
        assert_eq!(locate_line(YAML, "thrusters[0].name"), Some(8));
        // Missing leaf: the deepest part found.
        assert_eq!(locate_line(YAML, "rigid_body.missing"), Some(3));
        assert_eq!(
            ConfigError::at("v.yaml", YAML, "thrusters[1].k_ahead", "must be > 0").to_string(),
            "v.yaml:11: thrusters[1].k_ahead: must be > 0"
        );
    }
}
