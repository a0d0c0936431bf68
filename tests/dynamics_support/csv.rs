//! CSV tables of the tests (reference files, batch output): header and rows, errors naming
//! the file and line. A module of its own so that a test with other support modules can
//! include it alone.
#![allow(dead_code)]

use std::path::Path;

/// A CSV table: its header's column names and its rows, each as wide as the header.
pub struct Table<T> {
    pub header: Vec<String>,
    pub rows: Vec<Vec<T>>,
    /// Where the table came from (a file's path), for messages.
    pub origin: String,
}

impl<T> Table<T> {
    /// The index of column `name`.
    pub fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{}: no column {name} in {:?}", self.origin, self.header))
    }
}

impl<T: Clone> Table<T> {
    /// Column `name`, top to bottom.
    pub fn column(&self, name: &str) -> Vec<T> {
        let i = self.col(name);
        self.rows.iter().map(|r| r[i].clone()).collect()
    }
}

/// The cells of `text` as CSV: blank lines and lines starting with `#` skipped, the first
/// other line the header; each cell trimmed and given to `cell`. Errors
/// read `origin:line: reason`.
fn parse_table<T>(
    text: &str,
    origin: &str,
    cell: impl Fn(&str) -> Result<T, String>,
) -> Result<Table<T>, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
    let (_, head) = lines
        .next()
        .ok_or_else(|| format!("{origin}: no header line"))?;
    let header: Vec<String> = head.split(',').map(|h| h.trim().to_string()).collect();
    let mut rows = Vec::new();
    for (k, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != header.len() {
            return Err(format!(
                "{origin}:{}: {} cells, the header has {} columns",
                k + 1,
                cells.len(),
                header.len()
            ));
        }
        let row = cells
            .iter()
            .zip(&header)
            .map(|(c, h)| cell(c).map_err(|e| format!("{origin}:{}: column {h}: {e}", k + 1)))
            .collect::<Result<Vec<T>, String>>()?;
        rows.push(row);
    }
    Ok(Table {
        header,
        rows,
        origin: origin.to_string(),
    })
}

/// A numeric CSV table (every cell an f64), from `text` read from `origin`.
pub fn parse_csv(text: &str, origin: &str) -> Result<Table<f64>, String> {
    parse_table(text, origin, |c| {
        c.parse()
            .map_err(|_| format!("expected a number, found {c:?}"))
    })
}

/// A CSV table of text cells (columns of names and numbers mixed).
pub fn parse_text_csv(text: &str, origin: &str) -> Result<Table<String>, String> {
    parse_table(text, origin, |c| Ok(c.to_string()))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// The numeric CSV file at `path`; panics with the file and line of what is wrong.
pub fn read_csv(path: &Path) -> Table<f64> {
    parse_csv(&read(path), &path.display().to_string()).unwrap_or_else(|e| panic!("{e}"))
}

/// The CSV file at `path` as text cells; panics with the file and line of what is wrong.
pub fn read_text_csv(path: &Path) -> Table<String> {
    parse_text_csv(&read(path), &path.display().to_string()).unwrap_or_else(|e| panic!("{e}"))
}
