//! A tuning's files, written by one implementation whatever ran the jobs:
//! `history.csv` (every evaluation), `best.toml` (the best values, as a
//! `[fixed]` table and as `-p` overrides), `heldout.md` (the tuned values
//! against the defaults on the held-out set, also printed) and
//! `convergence.png`.

use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

use super::{Evaluation, Heldout, Tuner};
use crate::reproduce::plot::{self, Panel, Series};
use crate::sweep::report::{field, num};

/// The header of history.csv.
pub fn header(tuner: &Tuner) -> String {
    let mut h = vec!["eval".to_owned(), "generation".to_owned()];
    h.extend(tuner.keys().iter().map(|k| field(k)));
    h.extend(
        [
            "objective",
            "error",
            "sat_frac",
            "u_tv",
            "failed",
            "status",
            "wall_s",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    h.join(",")
}

/// One line of history.csv. Wall time is last, so that everything before
/// its comma is the part that is reproducible.
pub fn line(e: &Evaluation) -> String {
    let opt = |x: Option<f64>| x.map(num).unwrap_or_default();
    let mut l = vec![e.eval.to_string(), e.generation.to_string()];
    l.extend(e.values.iter().map(|&v| num(v)));
    l.push(num(e.objective));
    l.push(opt(e.error));
    l.push(opt(e.sat_frac));
    l.push(opt(e.u_tv));
    l.push(e.failed.to_string());
    l.push(field(&e.status));
    l.push(format!("{:.6}", e.wall_s));
    l.join(",")
}

/// best.toml: the best evaluation's values.
pub fn best_toml(tuner: &Tuner) -> String {
    let Some(b) = tuner.best() else {
        return String::new();
    };
    let keys = tuner.keys();
    let overrides: Vec<String> = keys
        .iter()
        .zip(&b.values)
        .map(|(k, v)| format!("-p {k}={}", num(*v)))
        .collect();
    let mut t = format!(
        "# The best of {} evaluations (evaluation {}, generation {}): objective {} on the training set.\n\
         # As afsmc simulate overrides:\n#   {}\n# Or paste [fixed] into a study or tuning spec.\n[fixed]\n",
        tuner.history.len(),
        b.eval,
        b.generation,
        num(b.objective),
        overrides.join(" ")
    );
    for (k, v) in keys.iter().zip(&b.values) {
        let _ = writeln!(t, "\"{k}\" = {}", num(*v));
    }
    t
}

fn mm(x: Option<f64>) -> String {
    x.map(|v| format!("{:.3}", v * 1e3))
        .unwrap_or_else(|| "-".into())
}

/// heldout.md: the tuned values against the defaults, on the held-out set
/// and on the training set, then run by run.
pub fn heldout_md(tuner: &Tuner) -> String {
    let mut t = String::new();
    let Some(h) = &tuner.result else {
        return "the held-out runs have not been made\n".into();
    };
    let spec = &tuner.spec;
    let Some(best) = tuner.best() else {
        return String::new();
    };
    let train_defaults = &tuner.history[0];
    let _ = writeln!(
        t,
        "Tuned: evaluation {} of {} ({} generations of {}, {} training runs each: {} loop runs of a budget of {}).\n",
        best.eval,
        tuner.history.len(),
        spec.generations(),
        spec.population(),
        tuner.training().len(),
        tuner.history.len() * tuner.training().len(),
        spec.budget
    );
    t.push_str("| parameter | default | tuned | bounds |\n| --- | --- | --- | --- |\n");
    for (i, p) in spec.params.iter().enumerate() {
        let _ = writeln!(
            t,
            "| `{}` | {} | {} | [{}, {}] {} |",
            p.key.name,
            fmt_value(h.defaults.values[i]),
            fmt_value(h.tuned.values[i]),
            p.lo,
            p.hi,
            match p.scale {
                super::Scale::Linear => "linear",
                super::Scale::Log => "log",
            }
        );
    }
    let err = match spec.objective.error {
        super::ErrorMetric::MaxAbs => "max |e|",
        super::ErrorMetric::Rms => "RMS e",
    };
    let over = match spec.objective.over {
        super::Over::Worst => "worst",
        super::Over::Mean => "mean",
    };
    let _ = writeln!(
        t,
        "\n| set | gains | objective | {over} {err}, mm | saturated, % | roughness, 1/s | failed runs |\n| --- | --- | --- | --- | --- | --- | --- |"
    );
    let row = |t: &mut String, set: &str, who: &str, e: &Evaluation| {
        let _ = writeln!(
            t,
            "| {set} | {who} | {:.4e} | {} | {} | {} | {} |",
            e.objective,
            mm(e.error),
            e.sat_frac
                .map(|s| format!("{:.2}", s * 100.0))
                .unwrap_or("-".into()),
            e.u_tv.map(|v| format!("{v:.2}")).unwrap_or("-".into()),
            e.failed
        );
    };
    row(&mut t, "training", "defaults", train_defaults);
    row(&mut t, "training", "tuned", best);
    row(&mut t, "held-out", "defaults", &h.defaults);
    row(&mut t, "held-out", "tuned", &h.tuned);
    let _ = writeln!(t, "\n{}", verdict(h));
    per_run(&mut t, tuner, h);
    t
}

/// Whether the tuned values are better than the defaults on the held-out set.
pub fn verdict(h: &Heldout) -> String {
    let (d, b) = (h.defaults.objective, h.tuned.objective);
    if h.tuned.failed > h.defaults.failed {
        format!(
            "On the held-out set the tuned values are worse: {} of their runs failed ({} of the defaults'); keep the defaults.",
            h.tuned.failed, h.defaults.failed
        )
    } else if b < d {
        format!("On the held-out set the tuned values are better: objective {b:.4e} against {d:.4e} ({:.2} times the defaults').", b / d)
    } else if b == d {
        format!("On the held-out set the tuned values are no better than the defaults (objective {b:.4e} both).")
    } else {
        format!("On the held-out set the tuned values are worse: objective {b:.4e} against {d:.4e} ({:.2} times the defaults'); keep the defaults.", b / d)
    }
}

fn fmt_value(v: f64) -> String {
    if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e5) {
        format!("{v:.4e}")
    } else {
        format!("{}", (v * 1e4).round() / 1e4)
    }
}

/// The held-out runs one by one: their grid values and draw (the drawn
/// values are the study's: `afsmc sweep --only` prints them).
fn per_run(t: &mut String, tuner: &Tuner, h: &Heldout) {
    let runner = tuner.heldout();
    let spec = &runner.spec;
    let grid: Vec<String> = spec.grid.iter().map(|(k, _)| k.name.clone()).collect();
    let mut head = String::from("\n| held-out run |");
    for c in &grid {
        let _ = write!(head, " `{c}` |");
    }
    head.push_str(" draw | defaults: max \\|e\\| worst axis, mm | tuned | defaults: RMS worst axis, mm | tuned |\n|");
    for _ in 0..grid.len() + 6 {
        head.push_str(" --- |");
    }
    t.push_str(&head);
    t.push('\n');
    let worst = |o: &super::Outcome, r: std::ops::Range<usize>| {
        o.result
            .as_ref()
            .ok()
            .map(|m| m.metrics[r].iter().fold(0.0f64, |a, &b| a.max(b)))
    };
    for (d, b) in &h.runs {
        let _ = write!(t, "| {} |", d.run);
        for v in runner.values(d.run).iter().take(grid.len()) {
            let _ = write!(t, " {} |", fmt_value(*v));
        }
        let _ = writeln!(
            t,
            " {} | {} | {} | {} | {} |",
            d.run % spec.runs,
            mm(worst(d, 0..3)),
            mm(worst(b, 0..3)),
            mm(worst(d, 3..6)),
            mm(worst(b, 3..6))
        );
    }
}

/// convergence.png: each evaluation's objective and the best so far.
pub fn convergence_png(tuner: &Tuner, path: &Path) -> Result<(), String> {
    let x: Vec<f64> = tuner.history.iter().map(|e| e.eval as f64).collect();
    // An objective of exactly 0 (a loop that tracks to the bit) is drawn
    // at a tenth of the smallest positive one, not at log10(0).
    let floor = tuner
        .history
        .iter()
        .map(|e| e.objective)
        .filter(|&j| j > 0.0)
        .fold(f64::INFINITY, f64::min)
        / 10.0;
    let log = |j: f64| j.max(floor).log10();
    let each: Vec<f64> = tuner.history.iter().map(|e| log(e.objective)).collect();
    let mut best = f64::INFINITY;
    let so_far: Vec<f64> = tuner
        .history
        .iter()
        .map(|e| {
            best = best.min(e.objective);
            log(best)
        })
        .collect();
    let defaults = vec![each.first().copied().unwrap_or(f64::NAN); x.len()];
    plot::figure(
        path,
        &format!("afsmc tune: {} evaluations", x.len()),
        "evaluation",
        &[Panel {
            title: "objective on the training set".into(),
            y_label: "log10 objective".into(),
            series: vec![
                Series {
                    label: "best so far".into(),
                    x: &x,
                    y: so_far,
                },
                Series {
                    label: "each evaluation".into(),
                    x: &x,
                    y: each,
                },
                Series {
                    label: "defaults".into(),
                    x: &x,
                    y: defaults,
                },
            ],
        }],
    )
}

/// Writes history.csv, best.toml, heldout.md and (unless `no_plots`)
/// convergence.png into `dir`; returns heldout.md's text.
pub fn write_all(tuner: &Tuner, dir: &Path, no_plots: bool) -> Result<String, String> {
    let io = |e: std::io::Error| format!("{}: {e}", dir.display());
    std::fs::create_dir_all(dir).map_err(io)?;
    let mut w =
        std::io::BufWriter::new(std::fs::File::create(dir.join("history.csv")).map_err(io)?);
    writeln!(w, "{}", header(tuner)).map_err(io)?;
    for e in &tuner.history {
        writeln!(w, "{}", line(e)).map_err(io)?;
    }
    w.flush().map_err(io)?;
    std::fs::write(dir.join("best.toml"), best_toml(tuner)).map_err(io)?;
    let md = heldout_md(tuner);
    std::fs::write(dir.join("heldout.md"), &md).map_err(io)?;
    if !no_plots {
        convergence_png(tuner, &dir.join("convergence.png"))?;
    }
    Ok(md)
}
