//! The one error type of configuration: file, line, key path, what was expected.

/// A configuration error, printed as `file:line: key.path: message`.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigError {
    /// The file the value came from (or `<embedded default scenario>`, `<ros parameter>`).
    pub file: String,
    /// 1-based line of the offending key, when known.
    pub line: Option<usize>,
    /// Dotted key path, e.g. `vessel.mass_kg` or `thrusters[1].k_ahead`.
    pub key_path: String,
    /// What was wrong and what was expected.
    pub message: String,
}

impl std::fmt::Display for ConfigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: ", self.file, line)?,
            None => write!(f, "{}: ", self.file)?,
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
/// (`serde_path_to_error`) and what serde expected.
pub fn parse_yaml<T: serde::de::DeserializeOwned>(
    text: &str,
    origin: &str,
) -> Result<T, ConfigError> {
    let de = serde_yaml::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = clean_path(&e.path().to_string());
        let inner = e.into_inner();
        let line = inner
            .location()
            .map(|l| l.line())
            .or_else(|| locate_line(text, &path));
        let msg = strip_path_prefix(&strip_location(&inner.to_string()), &path);
        ConfigError::new(origin, line, &path, msg)
    })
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
        ConfigError::at(origin, text, &path, strip_location(&inner.to_string()))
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
