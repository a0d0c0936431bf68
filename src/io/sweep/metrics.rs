//! Metrics over the rows of one run (max, min, mean, RMS, final value, integral over time,
//! time to settle, each of a column or an expression, optionally of its absolute value and
//! within a time window), computed from a run's table as it is written or from its CSV.

use std::io::{self, Write};

use super::expr::Expr;
use crate::io::output::{csv, npy};

/// How the rows of one expression become one number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Aggregate {
    Max,
    Min,
    Mean,
    Rms,
    Final,
    /// Trapezoidal integral over `t`, (unit of the value) s.
    Integral,
    /// The time of the first row from which the value stays within `target ± band` to the
    /// end (of the window), in s. NaN when the last row is outside the band: the signal
    /// never settled. A sweep's end table counts those ok runs apart (`never`); the summary
    /// keeps NaN.
    Settle {
        target: f64,
        band: f64,
    },
}

/// One metric of the sweep file, not yet compiled against a run's columns.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricSpec {
    /// The summary column.
    pub name: String,
    pub aggregate: Aggregate,
    /// The value is |expression|.
    pub abs: bool,
    pub expression: String,
    /// Only rows with from_s <= t <= to_s.
    pub from_s: f64,
    pub to_s: f64,
}

/// The aggregate names of the sweep file (`max_abs` etc. are the same of |value|).
pub const AGGREGATES: [&str; 7] = ["max", "min", "mean", "rms", "final", "integral", "settle"];

struct Running {
    expr: Expr,
    spec: MetricSpec,
    n: u64,
    sum: f64,
    sum_sq: f64,
    max: f64,
    min: f64,
    last: f64,
    integral: f64,
    last_t: f64,
    nan: bool,
    /// Settle: the first row's t after the latest row outside the band (None: the latest
    /// row was outside).
    settled_from: Option<f64>,
}

impl Running {
    fn new(expr: Expr, spec: MetricSpec) -> Self {
        Self {
            expr,
            spec,
            n: 0,
            sum: 0.0,
            sum_sq: 0.0,
            max: f64::NEG_INFINITY,
            min: f64::INFINITY,
            last: f64::NAN,
            integral: 0.0,
            last_t: f64::NAN,
            nan: false,
            settled_from: None,
        }
    }

    fn add(&mut self, t: f64, v: f64) {
        if !(t >= self.spec.from_s && t <= self.spec.to_s) {
            return;
        }
        let v = if self.spec.abs { v.abs() } else { v };
        if v.is_nan() {
            self.nan = true;
        }
        if self.n > 0 {
            self.integral += 0.5 * (v + self.last) * (t - self.last_t);
        }
        self.n += 1;
        self.sum += v;
        self.sum_sq += v * v;
        self.max = self.max.max(v);
        self.min = self.min.min(v);
        if let Aggregate::Settle { target, band } = self.spec.aggregate {
            if (v - target).abs() <= band {
                self.settled_from.get_or_insert(t);
            } else {
                self.settled_from = None;
            }
        }
        self.last = v;
        self.last_t = t;
    }

    fn value(&self) -> f64 {
        if self.n == 0 || self.nan {
            return f64::NAN;
        }
        let n = self.n as f64;
        match self.spec.aggregate {
            Aggregate::Max => self.max,
            Aggregate::Min => self.min,
            Aggregate::Mean => self.sum / n,
            Aggregate::Rms => (self.sum_sq / n).sqrt(),
            Aggregate::Final => self.last,
            Aggregate::Integral => self.integral,
            Aggregate::Settle { .. } => self.settled_from.unwrap_or(f64::NAN),
        }
    }
}

/// Compile the metrics against a header's columns; `Err((metric index, message))`.
pub fn compile(specs: &[MetricSpec], columns: &[String]) -> Result<Vec<Expr>, (usize, String)> {
    specs
        .iter()
        .enumerate()
        .map(|(i, m)| Expr::compile(&m.expression, columns).map_err(|e| (i, e)))
        .collect()
}

/// The metrics of one run, fed row by row.
pub struct Metrics {
    running: Vec<Running>,
    t_column: usize,
    stack: Vec<f64>,
}

impl Metrics {
    /// Compiled against a table's column names; `Err` names the metric.
    pub fn new(specs: &[MetricSpec], columns: &[String]) -> Result<Self, String> {
        let exprs =
            compile(specs, columns).map_err(|(i, e)| format!("metrics.{}: {e}", specs[i].name))?;
        let t_column = columns
            .iter()
            .position(|c| c == "t")
            .ok_or("the table has no column `t`")?;
        Ok(Self {
            running: exprs
                .into_iter()
                .zip(specs.iter().cloned())
                .map(|(e, s)| Running::new(e, s))
                .collect(),
            t_column,
            stack: Vec::new(),
        })
    }

    /// The columns any metric reads, `t` included.
    fn needed(&self, ncols: usize) -> Vec<bool> {
        let mut needed = vec![false; ncols];
        needed[self.t_column] = true;
        for r in &self.running {
            for i in r.expr.columns_read() {
                needed[i] = true;
            }
        }
        needed
    }

    pub fn add_row(&mut self, row: &[f64]) {
        let t = row[self.t_column];
        for r in &mut self.running {
            let v = r.expr.eval(row, &mut self.stack);
            r.add(t, v);
        }
    }

    /// The values, in the order of the specs.
    pub fn values(&self) -> Vec<f64> {
        self.running.iter().map(Running::value).collect()
    }
}

fn invalid(msg: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidData, msg)
}

/// The format of a run's table in the output folder.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TableOut {
    Csv,
    Npy,
}

/// A `Write` that takes a run's table as `.npy` bytes (`crate::io::output::npy`: a header,
/// then one record of little-endian float64 per row), every step of the run, computes the
/// metrics over every row, and writes the header and every `every`-th row (the first and the
/// last always) to `out` as CSV or `.npy`: what `vessel-sim batch --every N` writes.
pub struct TableSink<W: Write> {
    out: Option<(W, TableOut)>,
    every: u64,
    specs: Vec<MetricSpec>,
    metrics: Option<Metrics>,
    /// The header's bytes until it is complete, then a partial record.
    pending: Vec<u8>,
    ncols: usize,
    /// Records in the input (the header's shape).
    rows_in: u64,
    rows: u64,
    /// Rows the output's header states (`.npy`) and rows written.
    rows_out: u64,
    written: u64,
    row: Vec<f64>,
    bytes: Vec<u8>,
    /// The sweep's `columns:` list, and the indices it keeps once the header is read.
    columns: Option<String>,
    keep: Option<Vec<usize>>,
    kept: Vec<f64>,
}

impl<W: Write> TableSink<W> {
    /// Writes only the columns `list` keeps (`columns::select`); the metrics still see
    /// every column.
    pub fn with_columns(mut self, list: Option<&str>) -> Self {
        self.columns = list.map(str::to_string);
        self
    }

    pub fn new(out: Option<(W, TableOut)>, every: usize, specs: &[MetricSpec]) -> Self {
        Self {
            out,
            every: every.max(1) as u64,
            specs: specs.to_vec(),
            metrics: None,
            pending: Vec::new(),
            ncols: 0,
            rows_in: 0,
            rows: 0,
            rows_out: 0,
            written: 0,
            row: Vec::new(),
            bytes: Vec::new(),
            columns: None,
            keep: None,
            kept: Vec::new(),
        }
    }

    /// Parse the `.npy` header once `pending` holds it; Ok(false): not yet complete.
    fn header(&mut self) -> io::Result<bool> {
        let p = &self.pending;
        if p.len() < 12 {
            return Ok(false);
        }
        if &p[..6] != b"\x93NUMPY" {
            return Err(invalid("the table is not .npy".into()));
        }
        let (start, len) = match p[6] {
            1 => (10, u16::from_le_bytes([p[8], p[9]]) as usize),
            _ => (12, u32::from_le_bytes([p[8], p[9], p[10], p[11]]) as usize),
        };
        if p.len() < start + len {
            return Ok(false);
        }
        let dict = std::str::from_utf8(&p[start..start + len])
            .map_err(|e| invalid(format!(".npy header: {e}")))?;
        let (names, rows) = parse_npy_dict(dict)
            .ok_or_else(|| invalid(format!(".npy header not understood: {dict}")))?;
        self.ncols = names.len();
        self.rows_in = rows;
        self.row = vec![0.0; self.ncols];
        self.metrics = Some(Metrics::new(&self.specs, &names).map_err(invalid)?);
        if let Some(list) = &self.columns {
            let keep = crate::io::output::columns::select(&names, list)
                .map_err(|e| invalid(format!("columns: {e}")))?;
            self.kept = Vec::with_capacity(keep.len());
            self.keep = Some(keep);
        }
        let names: Vec<String> = match &self.keep {
            Some(keep) => keep.iter().map(|&i| names[i].clone()).collect(),
            None => names,
        };
        if let Some((out, format)) = &mut self.out {
            // t = 0, every `every`-th step, the last.
            let steps = rows.saturating_sub(1);
            let rows_out = 1 + steps / self.every + u64::from(steps % self.every != 0);
            self.rows_out = rows_out;
            match format {
                TableOut::Csv => csv::push_header(&mut self.bytes, &names),
                TableOut::Npy => self.bytes = npy::header(&names, rows_out),
            }
            out.write_all(&self.bytes)?;
            self.bytes.clear();
        }
        self.pending.drain(..start + len);
        Ok(true)
    }

    fn record(&mut self, record: &[u8]) -> io::Result<()> {
        for (v, b) in self.row.iter_mut().zip(record.chunks_exact(8)) {
            *v = f64::from_le_bytes(b.try_into().expect("8 bytes"));
        }
        if let Some(m) = &mut self.metrics {
            m.add_row(&self.row);
        }
        let last = self.rows + 1 == self.rows_in;
        if let Some((out, format)) = &mut self.out {
            if self.rows.is_multiple_of(self.every) || last {
                self.written += 1;
                if let Some(keep) = &self.keep {
                    self.kept.clear();
                    self.kept.extend(keep.iter().map(|&i| self.row[i]));
                    match format {
                        TableOut::Csv => csv::push_rows(&mut self.bytes, &self.kept, keep.len()),
                        TableOut::Npy => self
                            .bytes
                            .extend(self.kept.iter().flat_map(|v| v.to_le_bytes())),
                    }
                    out.write_all(&self.bytes)?;
                    self.bytes.clear();
                } else {
                    match format {
                        TableOut::Csv => {
                            csv::push_rows(&mut self.bytes, &self.row, self.ncols);
                            out.write_all(&self.bytes)?;
                            self.bytes.clear();
                        }
                        TableOut::Npy => out.write_all(record)?,
                    }
                }
            }
        }
        self.rows += 1;
        Ok(())
    }

    /// Flush and give the metrics' values (in the order of the specs) and the writer.
    pub fn finish(mut self) -> io::Result<(Vec<f64>, Option<W>)> {
        let Some(m) = &self.metrics else {
            return Err(invalid("the run wrote no table header".into()));
        };
        if !self.pending.is_empty() || self.rows != self.rows_in {
            return Err(invalid(format!(
                "{} of {} rows and {} bytes more",
                self.rows,
                self.rows_in,
                self.pending.len()
            )));
        }
        let values = m.values();
        if self.out.is_some() && self.written != self.rows_out {
            return Err(invalid(format!(
                "{} rows written, {} due",
                self.written, self.rows_out
            )));
        }
        if let Some((out, _)) = &mut self.out {
            out.flush()?;
        }
        Ok((values, self.out.map(|(w, _)| w)))
    }
}

/// The column names and the row count of a `.npy` header of float64 fields.
fn parse_npy_dict(dict: &str) -> Option<(Vec<String>, u64)> {
    let descr = &dict[dict.find("'descr': [")? + 10..];
    let mut names = Vec::new();
    let mut rest = descr;
    // ('name', '<f8'), ... ] with \' and \\ escaped in the names.
    while let Some(i) = rest.find("('") {
        let mut name = String::new();
        let mut chars = rest[i + 2..].char_indices();
        let end = loop {
            match chars.next()? {
                (_, '\\') => name.push(chars.next()?.1),
                (j, '\'') => break i + 2 + j,
                (_, c) => name.push(c),
            }
        };
        let after = &rest[end + 1..];
        if !after.trim_start().starts_with(", '<f8')") {
            return None;
        }
        names.push(name);
        rest = &after[after.find(')')? + 1..];
        if rest.trim_start().starts_with(']') {
            break;
        }
    }
    let shape = &dict[dict.find("'shape': (")? + 10..];
    let rows = shape[..shape.find(',')?].trim().parse().ok()?;
    Some((names, rows))
}

impl<W: Write> Write for TableSink<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.pending.extend_from_slice(buf);
        if self.metrics.is_none() && !self.header()? {
            return Ok(buf.len());
        }
        let size = self.ncols * 8;
        if size == 0 {
            return Ok(buf.len());
        }
        let whole = self.pending.len() / size * size;
        let pending = std::mem::take(&mut self.pending);
        for record in pending[..whole].chunks_exact(size) {
            self.record(record)?;
        }
        self.pending = pending[whole..].to_vec();
        Ok(buf.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.out {
            Some((o, _)) => o.flush(),
            None => Ok(()),
        }
    }
}

/// The metrics of a CSV table (a header line, then rows; a node's `--csv`).
pub fn metrics_of_csv<R: io::BufRead>(specs: &[MetricSpec], input: R) -> io::Result<Vec<f64>> {
    let mut lines = input.lines();
    let header = lines
        .next()
        .ok_or_else(|| invalid("empty: no CSV header".into()))??;
    let columns: Vec<String> = header.split(',').map(str::to_string).collect();
    let mut metrics = Metrics::new(specs, &columns).map_err(invalid)?;
    let needed = metrics.needed(columns.len());
    let mut row = vec![f64::NAN; columns.len()];
    for (k, line) in lines.enumerate() {
        let line = line?;
        let mut n = 0;
        for (i, field) in line.split(',').enumerate() {
            if needed.get(i) == Some(&true) {
                row[i] = field
                    .parse()
                    .map_err(|_| invalid(format!("row {}: `{field}` is not a number", k + 1)))?;
            }
            n = i + 1;
        }
        if n != columns.len() {
            // A run stopped mid-row (killed): the rows before it count.
            break;
        }
        metrics.add_row(&row);
    }
    Ok(metrics.values())
}
