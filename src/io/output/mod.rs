//! Batch output: the table of every step's columns as CSV text or a NumPy `.npy`
//! structured array, and rosbag2 MCAP files of what the node publishes.
//!
//! The table's rows are gathered in blocks of about 256 KiB and encoded and written a
//! block at a time. A second thread for the encoding was measured and gained nothing on
//! these shared 2-core machines (docs/benchmarks.md), so the run stays on one core.

#[cfg(feature = "ros")]
pub mod bag;
pub mod columns;
pub mod csv;
pub mod mcap;
pub mod npy;
#[cfg(feature = "ros")]
pub mod recorder;

use std::io::Write;

/// What `vessel-sim batch` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Csv,
    Npy,
    Mcap,
}

impl Format {
    pub const NAMES: &'static str = "csv, npy, mcap";
    /// The extensions of the files written, one per format (`from_path` reads them).
    pub const EXTENSIONS: &'static [&'static str] = &["csv", "npy", "mcap"];

    pub fn from_name(s: &str) -> Option<Format> {
        match s.to_ascii_lowercase().as_str() {
            "csv" => Some(Format::Csv),
            "npy" => Some(Format::Npy),
            "mcap" => Some(Format::Mcap),
            _ => None,
        }
    }

    /// By the file's extension; None for another extension or none.
    pub fn from_path(path: &str) -> Option<Format> {
        let ext = std::path::Path::new(path).extension()?.to_str()?;
        Format::from_name(ext)
    }
}

/// The formats of the table (one row per written step).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TableFormat {
    Csv,
    Npy,
}

/// Bytes of rows per block.
const BLOCK_BYTES: usize = 256 * 1024;

/// The table on its way out: `push` appends one row in place.
pub struct Rows<'a> {
    ncols: usize,
    /// The columns kept (`--columns`) and the full row they are taken from; None: all.
    select: Option<(&'a [usize], Vec<f64>)>,
    full_ncols: usize,
    format: TableFormat,
    block: Vec<f64>,
    block_len: usize,
    bytes: Vec<u8>,
    out: &'a mut dyn Write,
    written: u64,
}

impl Rows<'_> {
    /// Appends one row: `fill` pushes exactly the table's columns onto the vector.
    #[inline]
    pub fn push(&mut self, fill: impl FnOnce(&mut Vec<f64>)) -> Result<(), String> {
        if let Some((keep, full)) = &mut self.select {
            full.clear();
            fill(full);
            if full.len() != self.full_ncols {
                return Err(format!(
                    "a row of {} values for {} columns",
                    full.len(),
                    self.full_ncols
                ));
            }
            self.block.extend(keep.iter().map(|&i| full[i]));
        } else {
            let before = self.block.len();
            fill(&mut self.block);
            if self.block.len() - before != self.ncols {
                return Err(format!(
                    "a row of {} values for {} columns",
                    self.block.len() - before,
                    self.ncols
                ));
            }
        }
        self.written += 1;
        if self.block.len() >= self.block_len {
            self.write_block()?;
        }
        Ok(())
    }

    fn write_block(&mut self) -> Result<(), String> {
        let wrote = match self.format {
            TableFormat::Csv => {
                self.bytes.clear();
                csv::push_rows(&mut self.bytes, &self.block, self.ncols);
                self.out.write_all(&self.bytes)
            }
            TableFormat::Npy => npy::write_rows(self.out, &self.block),
        };
        self.block.clear();
        wrote.map_err(|e| format!("writing: {e}"))
    }
}

/// Writes the table of `names` to `out` in `format`: `produce` pushes the rows, `rows`
/// of them in all (which the `.npy` header states). Returns what `produce` returns.
pub fn write_table<T>(
    out: &mut dyn Write,
    format: TableFormat,
    names: &[String],
    rows: u64,
    produce: impl FnOnce(&mut Rows) -> Result<T, String>,
) -> Result<T, String> {
    write_table_of(out, format, names, None, rows, produce)
}

/// `write_table` of the columns `select` keeps of `names` (indices in `names`, as
/// `columns::select` gives them); `produce` still pushes every column of `names`.
pub fn write_table_of<T>(
    out: &mut dyn Write,
    format: TableFormat,
    names: &[String],
    select: Option<&[usize]>,
    rows: u64,
    produce: impl FnOnce(&mut Rows) -> Result<T, String>,
) -> Result<T, String> {
    let full_ncols = names.len();
    let kept: Vec<String>;
    let names = match select {
        Some(keep) => {
            kept = keep.iter().map(|&i| names[i].clone()).collect();
            &kept[..]
        }
        None => names,
    };
    let ncols = names.len();
    let block_len = (BLOCK_BYTES / 8 / ncols.max(1)).max(1) * ncols;
    let mut head = Vec::new();
    match format {
        TableFormat::Csv => csv::push_header(&mut head, names),
        TableFormat::Npy => head = npy::header(names, rows),
    }
    out.write_all(&head).map_err(|e| format!("writing: {e}"))?;
    let mut r = Rows {
        ncols,
        select: select.map(|keep| (keep, Vec::with_capacity(full_ncols))),
        full_ncols,
        format,
        block: Vec::with_capacity(block_len + ncols),
        block_len,
        bytes: Vec::new(),
        out,
        written: 0,
    };
    let value = produce(&mut r)?;
    r.write_block()?;
    if format == TableFormat::Npy && r.written != rows {
        return Err(format!(
            "{} rows written where the .npy header says {rows}",
            r.written
        ));
    }
    Ok(value)
}
