//! Recorded trajectories and their CSV form.

use std::io::Write;
use std::path::Path;

/// A table of samples: `time` and one column per recorded variable.
#[derive(Debug, Clone, Default)]
pub struct Results {
    /// Column names after `time`, each `<instance>.<variable>`.
    pub columns: Vec<String>,
    pub time: Vec<f64>,
    /// `rows[k][j]` is column j at `time[k]`.
    pub rows: Vec<Vec<f64>>,
}

impl Results {
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// A copy of one column; `None` if it was not recorded.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.column_index(name)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }

    /// Writes `time,<columns>` and one line per sample, with 17 significant
    /// digits (`{:e}` round-trips f64 exactly) so that tools can be compared
    /// at machine precision from the files.
    pub fn write_csv(&self, path: &Path) -> std::io::Result<()> {
        if let Some(dir) = path.parent() {
            if !dir.as_os_str().is_empty() {
                std::fs::create_dir_all(dir)?;
            }
        }
        let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
        write!(w, "time")?;
        for c in &self.columns {
            write!(w, ",{c}")?;
        }
        writeln!(w)?;
        for (t, row) in self.time.iter().zip(&self.rows) {
            write!(w, "{t:e}")?;
            for x in row {
                write!(w, ",{x:e}")?;
            }
            writeln!(w)?;
        }
        w.flush()
    }

    /// Reads a CSV written by [`Results::write_csv`] (or any tool writing a
    /// header line and numeric columns, time first).
    pub fn read_csv(path: &Path) -> std::io::Result<Self> {
        let text = std::fs::read_to_string(path)?;
        let mut lines = text.lines();
        let bad = |m: String| std::io::Error::new(std::io::ErrorKind::InvalidData, m);
        let header = lines.next().ok_or_else(|| bad("empty CSV".into()))?;
        let columns: Vec<String> = header
            .split(',')
            .skip(1)
            .map(|s| s.trim().trim_matches('"').to_owned())
            .collect();
        let mut out = Results {
            columns,
            ..Default::default()
        };
        for (n, line) in lines.enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let vals: Result<Vec<f64>, _> = line.split(',').map(|s| s.trim().parse()).collect();
            let vals = vals.map_err(|e| bad(format!("line {}: {e}", n + 2)))?;
            if vals.len() != out.columns.len() + 1 {
                return Err(bad(format!("line {}: wrong number of fields", n + 2)));
            }
            out.time.push(vals[0]);
            out.rows.push(vals[1..].to_vec());
        }
        Ok(out)
    }
}
