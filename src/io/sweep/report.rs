//! The end of a sweep on stderr: per axis value the runs, those not ok, and each metric's
//! mean and worst over the ok runs (a settle metric's runs that never settled counted
//! apart); then what was written where, and its size.

use std::path::Path;

use super::metrics::Aggregate;
use super::spec::{cell, Sweep};
use super::state::Done;

/// One run as the table needs it: its group cells, status and metric values.
struct Row {
    groups: Vec<String>,
    ok: bool,
    metrics: Vec<f64>,
}

/// A group's figures.
#[derive(Default)]
struct Group {
    runs: usize,
    not_ok: usize,
    /// Per metric: the finite values of the ok runs, and the ok runs with NaN.
    values: Vec<Vec<f64>>,
    nan: Vec<usize>,
}

/// Is `a` worse than `b` for this metric: smaller for a `min`, larger for every other.
fn worse(aggregate: Aggregate, a: f64, b: f64) -> bool {
    match aggregate {
        Aggregate::Min => a < b,
        _ => a > b,
    }
}

/// Four significant digits, as `%.4g` would.
pub fn short(v: f64) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    if v == 0.0 {
        return "0".into();
    }
    let magnitude = v.abs().log10().floor() as i32;
    if !(-3..6).contains(&magnitude) {
        return format!("{v:.3e}");
    }
    let decimals = (3 - magnitude).max(0) as usize;
    format!("{v:.decimals$}")
}

/// The axes the table groups by: every axis but the seeds (each seed alone says little;
/// "all" covers them).
fn grouping_axes(sweep: &Sweep) -> Vec<usize> {
    (0..sweep.axes.len())
        .filter(|&i| sweep.axes[i].column != "seed")
        .collect()
}

/// The table of the rows in `done` (summary rows), as lines.
pub fn table(sweep: &Sweep, done: &Done) -> String {
    let axes = grouping_axes(sweep);
    let nparams = sweep.parameter_columns().len();
    let nm = sweep.metrics.len();
    let rows: Vec<Row> = done
        .iter()
        .map(|(&id, line)| {
            let cells = super::csv_split(line);
            let plan = sweep.plan(id);
            let status = cells.get(2 + nparams).map(String::as_str).unwrap_or("");
            Row {
                groups: axes.iter().map(|&a| cell(&plan.parameters[a].1)).collect(),
                ok: status == "ok",
                metrics: (0..nm)
                    .map(|m| {
                        cells
                            .get(3 + nparams + m)
                            .and_then(|c| c.parse().ok())
                            .unwrap_or(f64::NAN)
                    })
                    .collect(),
            }
        })
        .collect();
    // The groups: all, then each grouping axis's values in the axis's order.
    let mut labels: Vec<(String, Option<(usize, String)>)> = vec![("all".into(), None)];
    for (k, &a) in axes.iter().enumerate() {
        labels.push((sweep.axes[a].column.clone(), None));
        for v in &sweep.axes[a].values {
            labels.push((format!("  {}", cell(v)), Some((k, cell(v)))));
        }
    }
    let group = |filter: &Option<(usize, String)>| -> Group {
        let mut g = Group {
            values: vec![Vec::new(); nm],
            nan: vec![0; nm],
            ..Default::default()
        };
        for r in rows
            .iter()
            .filter(|r| filter.as_ref().is_none_or(|(k, v)| &r.groups[*k] == v))
        {
            g.runs += 1;
            if !r.ok {
                g.not_ok += 1;
                continue;
            }
            for (m, v) in r.metrics.iter().enumerate() {
                if v.is_nan() {
                    g.nan[m] += 1;
                } else {
                    g.values[m].push(*v);
                }
            }
        }
        g
    };
    let settle: Vec<bool> = sweep
        .metrics
        .iter()
        .map(|m| matches!(m.aggregate, Aggregate::Settle { .. }))
        .collect();
    // The columns: label, runs, not ok, then per metric mean, worst (and NaN runs: `never`
    // for a settle metric, `NaN` for another when any).
    let mut header1 = vec![String::new(), String::new(), String::new()];
    let mut header2 = vec![String::new(), "runs".to_string(), "not ok".to_string()];
    let mut spans = Vec::new();
    let all = group(&None);
    let show_nan: Vec<bool> = (0..nm).map(|m| settle[m] || all.nan[m] > 0).collect();
    for (m, spec) in sweep.metrics.iter().enumerate() {
        let width = 2 + usize::from(show_nan[m]);
        spans.push((header2.len(), width, spec.name.clone()));
        header1.extend(std::iter::repeat_n(String::new(), width));
        header2.push("mean".into());
        header2.push("worst".into());
        if show_nan[m] {
            header2.push(if settle[m] { "never" } else { "NaN" }.into());
        }
    }
    let mut body: Vec<Vec<String>> = Vec::new();
    for (label, filter) in &labels {
        let mut line = vec![label.clone()];
        if label != "all" && filter.is_none() {
            // An axis's name line.
            body.push(line);
            continue;
        }
        let g = if filter.is_none() {
            &all
        } else {
            &group(filter)
        };
        line.push(g.runs.to_string());
        line.push(g.not_ok.to_string());
        for (m, spec) in sweep.metrics.iter().enumerate() {
            let vals = &g.values[m];
            if vals.is_empty() {
                line.push("-".into());
                line.push("-".into());
            } else {
                let mean = vals.iter().sum::<f64>() / vals.len() as f64;
                let worst = vals
                    .iter()
                    .copied()
                    .reduce(|a, b| if worse(spec.aggregate, b, a) { b } else { a })
                    .unwrap_or(f64::NAN);
                line.push(short(mean));
                line.push(short(worst));
            }
            if show_nan[m] {
                line.push(g.nan[m].to_string());
            }
        }
        body.push(line);
    }
    // Widths: each column's widest cell; a metric's name over its columns.
    let ncols = header2.len();
    let mut widths = vec![0usize; ncols];
    for line in body.iter().chain([&header2]) {
        for (i, c) in line.iter().enumerate() {
            if !(i == 0 && line.len() == 1) {
                widths[i] = widths[i].max(c.chars().count());
            }
        }
    }
    for (start, width, name) in &spans {
        let have: usize = widths[*start..start + width].iter().sum::<usize>() + 2 * (width - 1);
        let need = name.chars().count();
        if need > have {
            widths[start + width - 1] += need - have;
        }
        header1[*start] = name.clone();
    }
    let mut out = String::new();
    let render = |line: &[String], out: &mut String, spans_line: bool| {
        let mut s = String::new();
        let mut i = 0;
        while i < line.len() {
            if i == 0 {
                s.push_str(&format!("{:<w$}", line[0], w = widths[0]));
                i += 1;
                continue;
            }
            if spans_line {
                if let Some((start, width, name)) = spans.iter().find(|(st, _, _)| *st == i) {
                    let w: usize =
                        widths[*start..start + width].iter().sum::<usize>() + 2 * (width - 1);
                    s.push_str(&format!("  {name:>w$}"));
                    i += width;
                    continue;
                }
                s.push_str(&format!("  {:>w$}", "", w = widths[i]));
                i += 1;
                continue;
            }
            s.push_str(&format!("  {:>w$}", line[i], w = widths[i]));
            i += 1;
        }
        out.push_str(s.trim_end());
        out.push('\n');
    };
    render(&header1, &mut out, true);
    render(&header2, &mut out, false);
    for line in &body {
        if line.len() == 1 {
            out.push_str(&line[0]);
            out.push('\n');
        } else {
            render(line, &mut out, false);
        }
    }
    out
}

/// The notes under the table: what `worst` and `never` mean.
pub fn legend(sweep: &Sweep) -> String {
    let mut s = String::from(
        "mean and worst over the ok runs (worst: the largest, the smallest for a min metric)",
    );
    if sweep
        .metrics
        .iter()
        .any(|m| matches!(m.aggregate, Aggregate::Settle { .. }))
    {
        s.push_str("; never: ok runs that never settled (NaN in the summary)");
    }
    s
}

/// Bytes as `176.4 MB`, `45.1 kB`, `812 B`.
pub fn size(bytes: u64) -> String {
    let b = bytes as f64;
    if b >= 1e9 {
        format!("{:.2} GB", b / 1e9)
    } else if b >= 1e6 {
        format!("{:.1} MB", b / 1e6)
    } else if b >= 1e3 {
        format!("{:.1} kB", b / 1e3)
    } else {
        format!("{bytes} B")
    }
}

/// What the runs wrote in `dir` (their files by kind), for the selected ids.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Written {
    /// Run tables (.csv, .npy): count and bytes.
    pub tables: (usize, u64),
    /// Bags (.mcap).
    pub bags: (usize, u64),
    /// Run scenarios and logs.
    pub other: (usize, u64),
    /// The suffix of the run tables (".csv" or ".npy"), if any.
    pub table_suffix: Option<&'static str>,
}

pub fn written(dir: &Path, ids: &[usize]) -> Written {
    let mut w = Written::default();
    for &id in ids {
        for (suffix, kind) in [
            (".csv", 0),
            (".npy", 0),
            (".mcap", 1),
            (".yaml", 2),
            (".sim.log", 2),
            (".controller.log", 2),
        ] {
            if let Ok(m) = std::fs::metadata(super::run_file(dir, id, suffix)) {
                let slot = match kind {
                    0 => {
                        w.table_suffix = Some(suffix);
                        &mut w.tables
                    }
                    1 => &mut w.bags,
                    _ => &mut w.other,
                };
                slot.0 += 1;
                slot.1 += m.len();
            }
        }
    }
    w
}
