//! Recorded trajectories and their CSV form.

use std::io::Write;
use std::path::Path;

/// A table of samples: `time` and one column per recorded variable.
///
/// The samples are one row-major vector, allocated once for the whole run
/// (a vector per row was an allocation per communication step).
#[derive(Debug, Clone, Default)]
pub struct Results {
    /// Column names after `time`, each `<instance>.<variable>`.
    pub columns: Vec<String>,
    pub time: Vec<f64>,
    /// `values[k * columns.len() + j]` is column j at `time[k]`.
    pub values: Vec<f64>,
    /// Wall time of the run's phases (not part of the results proper).
    pub timing: Timing,
    /// What the target measured, one entry per controller whose law ran
    /// on it (processor-in-the-loop; empty otherwise).
    pub pil: Vec<super::PilCost>,
    /// What the master's integration did, one entry per Model Exchange
    /// instance (empty for Co-Simulation only).
    pub model_exchange: Vec<super::MeStats>,
}

/// Where two runs first part: the step (row), its time, the column and
/// both values.
#[derive(Debug, Clone, PartialEq)]
pub struct Difference {
    pub step: usize,
    pub time: f64,
    pub column: String,
    pub ours: f64,
    pub theirs: f64,
}

impl std::fmt::Display for Difference {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "step {} (t = {}): {} is {:e} ({:#018x}) against {:e} ({:#018x})",
            self.step,
            self.time,
            self.column,
            self.ours,
            self.ours.to_bits(),
            self.theirs,
            self.theirs.to_bits()
        )
    }
}

/// Wall time of the phases of one `simulate` run, in seconds.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timing {
    /// Importing the FMUs (unpack, dlopen, fmi2Instantiate) and setting the
    /// parameters.
    pub load: f64,
    /// Initialization Mode (connections propagated once) and the first row.
    pub init: f64,
    /// The communication steps, recording included.
    pub steps: f64,
    /// fmi2Terminate and freeing the instances and the unpacked archives.
    pub finish: f64,
}

impl Results {
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// The samples at `time[k]`, in column order.
    pub fn row(&self, k: usize) -> &[f64] {
        let n = self.columns.len();
        &self.values[k * n..(k + 1) * n]
    }

    /// The first sample, in time then column order, whose bits differ from
    /// `other`'s (the time included, as column `time`); `Err` when the two
    /// do not have the same columns and rows.
    pub fn first_difference(&self, other: &Results) -> Result<Option<Difference>, String> {
        if self.columns != other.columns || self.time.len() != other.time.len() {
            return Err(format!(
                "the runs differ in shape: {} columns and {} rows against {} and {}",
                self.columns.len(),
                self.time.len(),
                other.columns.len(),
                other.time.len()
            ));
        }
        for k in 0..self.time.len() {
            let (a, b) = (self.time[k], other.time[k]);
            let cells = std::iter::once(("time", a, b)).chain(
                self.columns
                    .iter()
                    .map(String::as_str)
                    .zip(self.row(k).iter().zip(other.row(k)))
                    .map(|(c, (x, y))| (c, *x, *y)),
            );
            for (column, ours, theirs) in cells {
                if ours.to_bits() != theirs.to_bits() {
                    return Ok(Some(Difference {
                        step: k,
                        time: a,
                        column: column.to_owned(),
                        ours,
                        theirs,
                    }));
                }
            }
        }
        Ok(None)
    }

    /// Every row, in time order.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> + '_ {
        (0..self.time.len()).map(move |k| self.row(k))
    }

    /// Appends one sample row.
    pub fn push(&mut self, t: f64, row: impl IntoIterator<Item = f64>) {
        self.time.push(t);
        let before = self.values.len();
        self.values.extend(row);
        assert_eq!(
            self.values.len() - before,
            self.columns.len(),
            "a row has one value per column"
        );
    }

    /// A copy of one column; `None` if it was not recorded.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.column_index(name)?;
        Some(self.rows().map(|r| r[j]).collect())
    }

    /// Writes `time,<columns>` and one line per sample, every value as the
    /// shortest decimal that reads back to the same f64, in the form of
    /// `{:e}` (`-7.5226924435494e0`), so that tools can be compared at
    /// machine precision from the files. The digits come from `ryu`
    /// (`write_e`) at a fraction of core::fmt's cost (with `{:e}` the CSV
    /// was half the instructions of `afsmc simulate`); the text is what
    /// `{:e}` writes except when two shortest digit strings are equally
    /// close to the value, where the last digit may differ by one (both read
    /// back to the same f64).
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
        let mut line = Vec::with_capacity(26 * (self.columns.len() + 1));
        let mut digits = ryu::Buffer::new();
        for (t, row) in self.time.iter().zip(self.rows()) {
            line.clear();
            write_e(&mut digits, *t, &mut line);
            for x in row {
                line.push(b',');
                write_e(&mut digits, *x, &mut line);
            }
            line.push(b'\n');
            w.write_all(&line)?;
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
            out.push(vals[0], vals[1..].iter().copied());
        }
        Ok(out)
    }
}

/// Appends `x` in the layout of `format!("{x:e}")`: the shortest
/// round-trip digits d1.d2..dn and the decimal exponent (`0e0`, `-1.5e-3`,
/// `inf`, `NaN`). `ryu` gives the shortest digits in its own layout
/// (`0.0015`, `1e16`, `1.5e-7`), which is taken apart here. In a tie
/// between two shortest strings ryu and core::fmt may choose different
/// neighbours (tested: rare, and both read back to x).
pub fn write_e(buf: &mut ryu::Buffer, x: f64, out: &mut Vec<u8>) {
    if !x.is_finite() {
        out.extend_from_slice(if x.is_nan() {
            b"NaN"
        } else if x > 0.0 {
            b"inf"
        } else {
            b"-inf"
        });
        return;
    }
    let s = buf.format_finite(x).as_bytes();
    // One pass over ryu's text: sign, the digits without the point (and
    // how many stood before it), the exponent after `e`.
    let mut o = [0u8; 40];
    let mut len = 0;
    let mut digits = [0u8; 32];
    let (mut n, mut point, mut exp) = (0, None, 0);
    for (i, &c) in s.iter().enumerate() {
        match c {
            b'-' => {
                o[0] = b'-';
                len = 1;
            }
            b'.' => point = Some(n),
            b'e' => {
                exp = parse_exp(&s[i + 1..]);
                break;
            }
            _ => {
                digits[n] = c;
                n += 1;
            }
        }
    }
    let point = point.unwrap_or(n);
    let lead = digits[..n].iter().take_while(|&&c| c == b'0').count();
    if lead == n {
        o[len..len + 3].copy_from_slice(b"0e0");
        out.extend_from_slice(&o[..len + 3]);
        return;
    }
    let end = n - digits[..n].iter().rev().take_while(|&&c| c == b'0').count();
    let sig = &digits[lead..end];
    // value = 0.d(lead)..d(n) x 10^(point - lead + exp) = d1.d2.. x 10^e10
    let e10 = point as i32 - lead as i32 - 1 + exp;
    o[len] = sig[0];
    len += 1;
    if sig.len() > 1 {
        o[len] = b'.';
        o[len + 1..len + sig.len()].copy_from_slice(&sig[1..]);
        len += sig.len();
    }
    o[len] = b'e';
    len += 1;
    if e10 < 0 {
        o[len] = b'-';
        len += 1;
    }
    let m = e10.unsigned_abs();
    let width = match m {
        0..=9 => 1,
        10..=99 => 2,
        _ => 3,
    };
    let mut v = m;
    for k in (0..width).rev() {
        o[len + k] = b'0' + (v % 10) as u8;
        v /= 10;
    }
    len += width;
    out.extend_from_slice(&o[..len]);
}

fn parse_exp(s: &[u8]) -> i32 {
    let (s, sign) = match s.first() {
        Some(b'-') => (&s[1..], -1),
        Some(b'+') => (&s[1..], 1),
        _ => (s, 1),
    };
    sign * s
        .iter()
        .fold(0i32, |a, &c| a * 10 + i32::from(c.wrapping_sub(b'0')))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `write_e` against `{:e}`: the same text, except that where two
    /// shortest digit strings are equally close to x (a tie in the last
    /// digit) ryu and core::fmt may pick different neighbours; then both
    /// must read back to x and differ in nothing but that digit.
    fn same_as_fmt(x: f64, ties: &mut usize) {
        let mut b = ryu::Buffer::new();
        let mut out = Vec::new();
        write_e(&mut b, x, &mut out);
        let ours = String::from_utf8(out).unwrap();
        let theirs = format!("{x:e}");
        if ours == theirs {
            return;
        }
        *ties += 1;
        let back: f64 = ours.parse().unwrap();
        assert_eq!(back.to_bits(), x.to_bits(), "{ours} does not read back");
        let (a, b) = (ours.as_bytes(), theirs.as_bytes());
        let diff: Vec<usize> = (0..a.len().max(b.len()))
            .filter(|&i| a.get(i) != b.get(i))
            .collect();
        let last = ours.find('e').unwrap() - 1;
        assert!(
            a.len() == b.len() && diff == [last],
            "{ours} vs {theirs} (bits {:#x})",
            x.to_bits()
        );
    }

    #[test]
    fn write_e_writes_what_fmt_writes() {
        for x in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.7,
            0.3,
            1e-3,
            1e16,
            1.5e-7,
            123456.0,
            1e21,
            1e22,
            -7.5226924435494,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            f64::EPSILON,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            9007199254740993.0,
            0.1 + 0.2,
        ] {
            same_as_fmt(x, &mut 0);
        }
        // Random bit patterns (every exponent) and decimal-looking values.
        let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut ties = 0;
        let n = 300_000;
        for _ in 0..n {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            same_as_fmt(f64::from_bits(s), &mut ties);
            same_as_fmt((s % 2_000_001) as f64 / 1000.0 - 1000.0, &mut ties);
            same_as_fmt((s >> 11) as f64 * 2f64.powi(-53) * 20.0 - 10.0, &mut ties);
        }
        // Ties are rare; a systematic difference would show as many.
        assert!(
            ties * 1000 < 3 * n,
            "{ties} differences in {} values",
            3 * n
        );
    }

    #[test]
    fn csv_round_trips_bit_exactly() {
        let mut r = Results {
            columns: vec!["a.x".into(), "b.y[1]".into()],
            ..Default::default()
        };
        r.push(0.0, [1.0 / 3.0, -2.5e-300]);
        r.push(1e-3, [f64::MAX, -0.0]);
        let dir = std::env::temp_dir().join(format!("afsmc_csv_{}", std::process::id()));
        let path = dir.join("r.csv");
        r.write_csv(&path).unwrap();
        let back = Results::read_csv(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(back.columns, r.columns);
        assert_eq!(back.time, r.time);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back.values), bits(&r.values));
    }
}
