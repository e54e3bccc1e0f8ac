//! A study's files: runs.csv, summary.md (also printed) and the PNG plots.
//! Every executor (the threads of `afsmc sweep`, the Dask workers of
//! `python -m afsmc.sweep`) hands its rows to these functions, so the files
//! are written by one implementation.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::{RunRow, Runner, Scalar, METRICS};
use crate::reproduce::plot::{self, Small};

/// A CSV field: quoted when it holds a comma, a quote or a line break.
pub(crate) fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

/// The shortest decimal that reads back to the same f64.
pub(crate) fn num(x: f64) -> String {
    format!("{x:?}")
}

/// The header of runs.csv.
pub fn header(runner: &Runner) -> String {
    let mut h = vec!["run".to_owned()];
    h.extend(runner.value_columns().iter().map(|c| field(c)));
    h.push("status".into());
    h.extend(METRICS.iter().map(|s| s.to_string()));
    h.push("wall_s".into());
    h.join(",")
}

/// One line of runs.csv (without the line break). A grid key given as
/// integers (or booleans) in the spec is written as an integer.
pub fn line(runner: &Runner, row: &RunRow) -> String {
    let grid = &runner.spec.grid;
    let mut l = vec![row.run.to_string()];
    l.extend(
        row.values
            .iter()
            .enumerate()
            .map(|(j, &x)| match grid.get(j).map(|(_, v)| v[0]) {
                Some(Scalar::Int(_)) | Some(Scalar::Bool(_)) if x.fract() == 0.0 => {
                    format!("{}", x as i64)
                }
                _ => num(x),
            }),
    );
    l.push(field(&row.status));
    match &row.metrics {
        Some(m) => l.extend(m.iter().map(|&x| num(x))),
        None => l.extend(METRICS.iter().map(|_| String::new())),
    }
    l.push(format!("{:.6}", row.wall_s));
    l.join(",")
}

/// Writes `dir/runs.csv`.
pub fn write_runs(runner: &Runner, rows: &[RunRow], dir: &Path) -> std::io::Result<PathBuf> {
    std::fs::create_dir_all(dir)?;
    let path = dir.join("runs.csv");
    let mut w = std::io::BufWriter::new(std::fs::File::create(&path)?);
    writeln!(w, "{}", header(runner))?;
    for r in rows {
        writeln!(w, "{}", line(runner, r))?;
    }
    w.flush()?;
    Ok(path)
}

/// The nearest-rank percentile `p` (0-100) of sorted `v`.
pub fn percentile(v: &[f64], p: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let k = ((p / 100.0 * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[k - 1]
}

/// A metric's value as the summary shows it: errors in mm, saturation in %.
fn shown(metric: usize, x: f64) -> String {
    match metric {
        0..=5 => format!("{:.3}", x * 1e3),
        6 => format!("{x:.2}"),
        _ => format!("{:.2}", x * 100.0),
    }
}

const UNITS: [&str; 8] = ["mm", "mm", "mm", "mm", "mm", "mm", "V or N m", "%"];

/// The summary (markdown): per grid point, the runs done and failed and
/// the 5th, 50th and 95th percentiles and the largest value of each metric
/// over the runs that succeeded.
pub fn summary(runner: &Runner, rows: &[RunRow]) -> String {
    let spec = &runner.spec;
    let mut t = String::new();
    t.push_str("| grid point | runs ok | failed | metric | p5 | p50 | p95 | max |\n");
    t.push_str("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for p in 0..spec.n_points() {
        let these: Vec<&RunRow> = rows.iter().filter(|r| r.run / spec.runs == p).collect();
        if these.is_empty() {
            continue;
        }
        let ok: Vec<&[f64; 8]> = these.iter().filter_map(|r| r.metrics.as_ref()).collect();
        let label = if spec.grid.is_empty() {
            "all".to_owned()
        } else {
            spec.grid
                .iter()
                .zip(spec.point(p))
                .map(|((k, _), v)| format!("{} = {}", k.name, v.text()))
                .collect::<Vec<_>>()
                .join(", ")
        };
        for (m, name) in METRICS.iter().enumerate() {
            let mut v: Vec<f64> = ok.iter().map(|x| x[m]).collect();
            v.sort_by(f64::total_cmp);
            let (a, b) = if m == 0 {
                (
                    label.clone(),
                    format!("{} | {}", ok.len(), these.len() - ok.len()),
                )
            } else {
                (String::new(), " | ".to_owned())
            };
            t.push_str(&format!(
                "| {a} | {b} | {name} ({}) | {} | {} | {} | {} |\n",
                UNITS[m],
                shown(m, percentile(&v, 5.0)),
                shown(m, percentile(&v, 50.0)),
                shown(m, percentile(&v, 95.0)),
                shown(m, v.last().copied().unwrap_or(f64::NAN)),
            ));
        }
    }
    t
}

/// A file name from a key (`plant.m[3]` -> `plant.m_3`).
fn slug(name: &str) -> String {
    name.chars()
        .filter_map(|c| match c {
            '[' => Some('_'),
            ']' => None,
            c if c.is_ascii_alphanumeric() || c == '.' || c == '_' || c == '-' => Some(c),
            _ => Some('_'),
        })
        .collect()
}

/// The PNG plots: `histograms.png` (one panel per metric) and
/// `vs_<key>.png` for each varied key (each metric against it).
pub fn plots(runner: &Runner, rows: &[RunRow], dir: &Path) -> Result<Vec<PathBuf>, String> {
    let ok: Vec<&RunRow> = rows.iter().filter(|r| r.metrics.is_some()).collect();
    if ok.is_empty() {
        return Ok(Vec::new());
    }
    let metric = |m: usize| -> Vec<f64> {
        ok.iter()
            .map(|r| {
                let x = r.metrics.as_ref().expect("ok rows have metrics")[m];
                match m {
                    0..=5 => x * 1e3,
                    7 => x * 100.0,
                    _ => x,
                }
            })
            .collect()
    };
    let label = |m: usize| format!("{} ({})", METRICS[m], UNITS[m]);
    let mut out = Vec::new();
    let hist: Vec<Small> = (0..METRICS.len())
        .map(|m| Small {
            title: label(m),
            x_label: label(m),
            x: metric(m),
            y: Vec::new(),
        })
        .collect();
    let p = dir.join("histograms.png");
    plot::histograms(&p, &format!("{} runs", ok.len()), &hist)?;
    out.push(p);
    for (j, name) in runner.value_columns().iter().enumerate() {
        let x: Vec<f64> = ok.iter().map(|r| r.values[j]).collect();
        let panels: Vec<Small> = (0..METRICS.len())
            .map(|m| Small {
                title: label(m),
                x_label: name.clone(),
                x: x.clone(),
                y: metric(m),
            })
            .collect();
        let p = dir.join(format!("vs_{}.png", slug(name)));
        plot::scatters(&p, &format!("metrics against {name}"), &panels)?;
        out.push(p);
    }
    Ok(out)
}

/// Writes runs.csv, summary.md and (unless `no_plots`) the plots; returns
/// the summary.
pub fn write_all(
    runner: &Runner,
    rows: &[RunRow],
    dir: &Path,
    no_plots: bool,
) -> Result<String, String> {
    write_runs(runner, rows, dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let s = summary(runner, rows);
    std::fs::write(dir.join("summary.md"), &s).map_err(|e| format!("{}: {e}", dir.display()))?;
    if !no_plots {
        plots(runner, rows, dir)?;
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_are_nearest_rank() {
        let v: Vec<f64> = (1..=20).map(f64::from).collect();
        assert_eq!(percentile(&v, 5.0), 1.0);
        assert_eq!(percentile(&v, 50.0), 10.0);
        assert_eq!(percentile(&v, 95.0), 19.0);
        assert_eq!(percentile(&v, 100.0), 20.0);
        assert!(percentile(&[], 50.0).is_nan());
    }

    #[test]
    fn fields_with_commas_are_quoted() {
        assert_eq!(field("ok"), "ok");
        assert_eq!(field("a, \"b\""), "\"a, \"\"b\"\"\"");
        assert_eq!(slug("plant.m[3]"), "plant.m_3");
    }
}
