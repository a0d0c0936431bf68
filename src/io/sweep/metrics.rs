//! Metrics over the rows of one run (max, min, mean, RMS, final value, integral over time,
//! time to settle, each of a column or an expression, optionally of its absolute value and
//! within a time window), computed from the run's CSV as it is written.

use std::io::{self, Write};

use super::expr::Expr;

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
    /// end (NaN when the last row is outside).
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

/// A `Write` that takes a run's CSV (a header line, then rows), computes the metrics over
/// every row, and passes the header and every `every`-th row (the first and the last
/// always) on to `out` (if any): the file `vessel-sim batch --every N` would write.
pub struct MetricSink<W: Write> {
    out: Option<W>,
    every: u64,
    specs: Vec<MetricSpec>,
    running: Vec<Running>,
    /// Which columns a metric reads (the others are not parsed).
    needed: Vec<bool>,
    t_column: usize,
    partial: Vec<u8>,
    header: bool,
    rows: u64,
    /// The latest row when it was not passed on (written by `finish` if it is the last).
    held: Vec<u8>,
    row: Vec<f64>,
    stack: Vec<f64>,
}

fn invalid(msg: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidData, msg)
}

impl<W: Write> MetricSink<W> {
    pub fn new(out: Option<W>, every: usize, specs: &[MetricSpec]) -> Self {
        Self {
            out,
            every: every.max(1) as u64,
            specs: specs.to_vec(),
            running: Vec::new(),
            needed: Vec::new(),
            t_column: 0,
            partial: Vec::new(),
            header: false,
            rows: 0,
            held: Vec::new(),
            row: Vec::new(),
            stack: Vec::new(),
        }
    }

    fn line(&mut self, line: &[u8]) -> io::Result<()> {
        let text = std::str::from_utf8(line).map_err(|e| invalid(format!("CSV not UTF-8: {e}")))?;
        let text = text.trim_end_matches(['\n', '\r']);
        if !self.header {
            self.header = true;
            let columns: Vec<String> = text.split(',').map(str::to_string).collect();
            let exprs = compile(&self.specs, &columns)
                .map_err(|(i, e)| invalid(format!("metrics.{}: {e}", self.specs[i].name)))?;
            self.t_column = columns
                .iter()
                .position(|c| c == "t")
                .ok_or_else(|| invalid("the CSV has no column `t`".into()))?;
            self.needed = vec![false; columns.len()];
            self.needed[self.t_column] = true;
            for e in &exprs {
                for i in e.columns_read() {
                    self.needed[i] = true;
                }
            }
            self.row = vec![f64::NAN; columns.len()];
            self.running = exprs
                .into_iter()
                .zip(self.specs.iter().cloned())
                .map(|(e, s)| Running::new(e, s))
                .collect();
            if let Some(out) = &mut self.out {
                out.write_all(line)?;
            }
            return Ok(());
        }
        let mut n = 0;
        for (i, field) in text.split(',').enumerate() {
            if i < self.needed.len() && self.needed[i] {
                self.row[i] = field.parse().map_err(|_| {
                    invalid(format!("row {}: `{field}` is not a number", self.rows + 1))
                })?;
            }
            n = i + 1;
        }
        if n != self.row.len() {
            return Err(invalid(format!(
                "row {}: {n} fields, the header has {}",
                self.rows + 1,
                self.row.len()
            )));
        }
        let t = self.row[self.t_column];
        for r in &mut self.running {
            let v = r.expr.eval(&self.row, &mut self.stack);
            r.add(t, v);
        }
        if let Some(out) = &mut self.out {
            if self.rows.is_multiple_of(self.every) {
                out.write_all(line)?;
                self.held.clear();
            } else {
                self.held.clear();
                self.held.extend_from_slice(line);
            }
        }
        self.rows += 1;
        Ok(())
    }

    /// Pass on the last row if it was held back, flush, and give the metrics' values (in
    /// the order of the specs) and the writer.
    pub fn finish(mut self) -> io::Result<(Vec<f64>, Option<W>)> {
        if !self.partial.is_empty() {
            let line = std::mem::take(&mut self.partial);
            self.line(&line)?;
        }
        if let Some(out) = &mut self.out {
            out.write_all(&self.held)?;
            out.flush()?;
        }
        if !self.header {
            return Err(invalid("the run wrote no CSV header".into()));
        }
        Ok((self.running.iter().map(Running::value).collect(), self.out))
    }

    /// Rows seen so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }
}

impl<W: Write> Write for MetricSink<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let mut rest = buf;
        while let Some(i) = rest.iter().position(|&b| b == b'\n') {
            if self.partial.is_empty() {
                self.line(&rest[..=i])?;
            } else {
                self.partial.extend_from_slice(&rest[..=i]);
                let line = std::mem::take(&mut self.partial);
                self.line(&line)?;
            }
            rest = &rest[i + 1..];
        }
        self.partial.extend_from_slice(rest);
        Ok(buf.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.out {
            Some(o) => o.flush(),
            None => Ok(()),
        }
    }
}
