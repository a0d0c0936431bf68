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
