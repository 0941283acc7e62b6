//! A recorded `timeseries.csv`, read a row at a time: a 3,000 s recording at 200 Hz is over a
//! gigabyte of text, so `render` and `plot` never hold it whole. `render` streams rows past its
//! frame times; `plot` keeps only the columns it draws, for the rows of its window.

use anyhow::{Context, Result, bail};
use std::io::BufRead;
use std::path::Path;

/// The rows of a `timeseries.csv`, one at a time, each checked (field count, numbers or empty
/// cells) with its line number for errors.
pub struct TimeseriesRows {
    origin: String,
    names: Vec<String>,
    reader: Box<dyn BufRead>,
    line: usize,
    buf: String,
    row: Vec<f64>,
    bytes: u64,
}

impl TimeseriesRows {
    /// Open a recording (a regular file or a pipe, never a device).
    pub fn open(path: &Path) -> Result<TimeseriesRows> {
        let f = crate::configs::open_text(path)?;
        Self::from_reader(
            Box::new(std::io::BufReader::with_capacity(1 << 16, f)),
            &path.display().to_string(),
        )
    }

    pub fn from_reader(mut reader: Box<dyn BufRead>, origin: &str) -> Result<TimeseriesRows> {
        let mut header = String::new();
        reader
            .read_line(&mut header)
            .with_context(|| format!("{origin}:1: cannot read as UTF-8 text"))?;
        let bytes = header.len() as u64;
        let header = header.trim_end_matches(['\n', '\r']);
        // A spreadsheet's byte-order mark and quoted names read as the plain header.
        let header = header.strip_prefix('\u{feff}').unwrap_or(header);
        if header.trim().is_empty() {
            bail!("{origin}:1: empty file: expected a header line");
        }
        let names: Vec<String> = fields(header, origin, 1)?
            .iter()
            .map(|s| s.trim().to_string())
            .collect();
        if names.first().map(String::as_str) != Some("t_s") {
            bail!("{origin}:1: header: expected `t_s` as the first column of a timeseries.csv");
        }
        Ok(TimeseriesRows {
            origin: origin.to_string(),
            row: Vec::with_capacity(names.len()),
            names,
            reader,
            line: 1,
            buf: String::new(),
            bytes,
        })
    }

    pub fn names(&self) -> &[String] {
        &self.names
    }

    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// Bytes read so far (a progress bar's position).
    pub fn bytes_read(&self) -> u64 {
        self.bytes
    }

    /// The next row (t_s first), or None at the end of the file.
    pub fn next_row(&mut self) -> Result<Option<&[f64]>> {
        loop {
            self.buf.clear();
            let n = self.reader.read_line(&mut self.buf).with_context(|| {
                format!(
                    "{}:{}: cannot read as UTF-8 text",
                    self.origin,
                    self.line + 1
                )
            })?;
            if n == 0 {
                return Ok(None);
            }
            self.bytes += n as u64;
            self.line += 1;
            let l = self.buf.trim_end_matches(['\n', '\r']);
            if l.trim().is_empty() {
                continue;
            }
            self.row.clear();
            let split = fields(l, &self.origin, self.line)?;
            for (k, v) in split.iter().enumerate() {
                let Some(name) = self.names.get(k) else {
                    break;
                };
                let x = sim::record::parse_cell(v).ok_or_else(|| {
                    anyhow::anyhow!(
                        "{}:{}: {name}: `{}` is not a number; expected a number or an empty cell",
                        self.origin,
                        self.line,
                        v.trim()
                    )
                })?;
                self.row.push(x);
            }
            let fields = split.len();
            if fields != self.names.len() {
                bail!(
                    "{}:{}: row: {fields} fields where the header has {}; expected one value per column (a truncated or damaged line)",
                    self.origin,
                    self.line,
                    self.names.len()
                );
            }
            if !self.row[0].is_finite() {
                bail!(
                    "{}:{}: t_s: empty; expected the row's time",
                    self.origin,
                    self.line
                );
            }
            return Ok(Some(&self.row));
        }
    }
}

/// The positions of `wanted` in a recording's header, resolved once; a column it lacks is an
/// error naming the file, the column and who needs it.
pub fn resolve_columns(
    names: &[String],
    wanted: &[&str],
    origin: &str,
    needed_by: &str,
) -> Result<Vec<usize>> {
    wanted
        .iter()
        .map(|c| {
            names.iter().position(|n| n == c).with_context(|| {
                format!(
                    "{origin}:1: header: no column `{c}`: {needed_by} needs it (expected a timeseries.csv written by wakesim run, replay or fly)"
                )
            })
        })
        .collect()
}

/// The fields of one line: split at commas, or, when the line has quotes (as a spreadsheet that
/// re-saved the file writes them), read by the `csv` crate.
fn fields<'a>(line: &'a str, origin: &str, n: usize) -> Result<Vec<std::borrow::Cow<'a, str>>> {
    if !line.contains('"') {
        return Ok(line.split(',').map(std::borrow::Cow::Borrowed).collect());
    }
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(line.as_bytes());
    match r.records().next() {
        Some(Ok(rec)) => Ok(rec
            .iter()
            .map(|f| std::borrow::Cow::Owned(f.to_string()))
            .collect()),
        Some(Err(e)) => {
            bail!("{origin}:{n}: row: not readable as CSV ({e}); expected comma-separated values")
        }
        None => Ok(Vec::new()),
    }
}

/// The positions of `wanted` in `sim::record::COLUMNS`: how a live `Sample` is read through the
/// recorded columns' own accessors. The list is compiled in (a test checks each consumer's
/// columns are in it), so a miss gives an empty index rather than an error.
pub fn record_indices(wanted: &[&str]) -> Vec<usize> {
    let names: Vec<String> = sim::record::COLUMNS
        .iter()
        .map(|(n, _)| n.to_string())
        .collect();
    resolve_columns(&names, wanted, "sim::record::COLUMNS", "a live sample").unwrap_or_default()
}

/// Some columns of a recording for the rows of a time window, and what the whole file said.
pub struct Timeseries {
    pub names: Vec<String>,
    pub rows: Vec<Vec<f64>>,
    /// Time of the first and the last row of the whole file, s.
    pub span_s: (f64, f64),
    /// The first row of the whole file with a wake load (`sim::record::first_wake_contact_s`).
    pub first_wake_s: Option<f64>,
}

impl Timeseries {
    /// Stream `rows`, keeping the columns named in `keep` (all when None; t_s always first) for
    /// the rows with `window.0 <= t <= window.1`.
    pub fn collect(
        mut rows: TimeseriesRows,
        keep: Option<&[&str]>,
        window: (f64, f64),
    ) -> Result<Timeseries> {
        let all = rows.names().to_vec();
        let mut idx: Vec<usize> = vec![0];
        match keep {
            Some(k) => {
                for name in k {
                    let i = all
                        .iter()
                        .position(|n| n == name)
                        .with_context(|| format!("{}: no column `{name}`", rows.origin()))?;
                    if !idx.contains(&i) {
                        idx.push(i);
                    }
                }
            }
            None => idx = (0..all.len()).collect(),
        }
        let at = |n: &str| all.iter().position(|c| c == n);
        let loads: Option<Vec<usize>> = sim::record::WAKE_LOAD_COLUMNS
            .iter()
            .map(|n| at(n))
            .collect();
        let (mut first, mut last) = (None, 0.0);
        let mut first_wake_s = None;
        let mut kept = Vec::new();
        while let Some(r) = rows.next_row()? {
            let t = r[0];
            first.get_or_insert(t);
            last = t;
            if first_wake_s.is_none()
                && let Some(l) = &loads
                && l.iter().any(|&k| r[k].is_finite() && r[k] != 0.0)
            {
                first_wake_s = Some(t);
            }
            if t >= window.0 && t <= window.1 {
                kept.push(idx.iter().map(|&i| r[i]).collect());
            }
        }
        let Some(first) = first else {
            bail!("{}: no rows after the header", rows.origin());
        };
        Ok(Timeseries {
            names: idx.iter().map(|&i| all[i].clone()).collect(),
            rows: kept,
            span_s: (first, last),
            first_wake_s,
        })
    }

    /// A whole recording from its text (tests).
    #[cfg(test)]
    pub fn parse(text: &str, origin: &str) -> Result<Timeseries> {
        let reader: Box<dyn BufRead> = Box::new(std::io::Cursor::new(text.as_bytes().to_vec()));
        Self::collect(
            TimeseriesRows::from_reader(reader, origin)?,
            None,
            (f64::NEG_INFINITY, f64::INFINITY),
        )
    }
}

/// The row of a stream nearest each of an increasing sequence of times: fed the rows in order,
/// it says which of them a time falls to (the earlier row on a tie, as a search of the whole
/// file would).
pub struct NearestRows {
    prev: Option<Vec<f64>>,
}

impl NearestRows {
    pub fn new() -> Self {
        NearestRows { prev: None }
    }

    /// With the next row `r` of the stream: the row nearest `t` if `t` lies at or before `r`'s
    /// time (then `t` is decided; ask again with the next time and the same row), else None (feed
    /// the next row).
    pub fn nearest<'a>(&'a mut self, t: f64, r: &'a [f64]) -> Option<&'a [f64]> {
        if r[0] < t {
            return None;
        }
        match &self.prev {
            Some(p) if (p[0] - t).abs() <= (r[0] - t).abs() => Some(p),
            _ => Some(r),
        }
    }

    /// `r` has been passed: it becomes the candidate before the next row.
    pub fn passed(&mut self, r: &[f64]) {
        match &mut self.prev {
            Some(p) => {
                p.clear();
                p.extend_from_slice(r);
            }
            None => self.prev = Some(r.to_vec()),
        }
    }

    /// The last row passed (for a time at or after the end of the stream).
    pub fn last(&self) -> Option<&[f64]> {
        self.prev.as_deref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(text: &str) -> TimeseriesRows {
        TimeseriesRows::from_reader(
            Box::new(std::io::Cursor::new(text.as_bytes().to_vec())),
            "t.csv",
        )
        .unwrap()
    }

    #[test]
    fn a_window_keeps_its_rows_and_columns_and_the_file_s_span_and_contact() {
        let text = "t_s,a,wake_l_n_m,wake_m_n_m,wake_n_n_m,wake_fx_n,wake_fy_n,wake_fz_n\n\
                    0,1,0,0,0,0,0,0\n0.5,2,0,0,0,0,0,0\n1,3,0,0.1,0,0,0,0\n1.5,4,0,0,0,0,0,0\n2,,0,0,0,0,0,0\n";
        let ts = Timeseries::collect(rows(text), Some(&["a"]), (1.2, 2.0)).unwrap();
        assert_eq!(ts.names, ["t_s", "a"]);
        assert_eq!(ts.rows.len(), 2);
        assert_eq!(ts.rows[0], [1.5, 4.0]);
        assert!(ts.rows[1][1].is_nan(), "an empty cell is NaN");
        assert_eq!(ts.span_s, (0.0, 2.0));
        assert_eq!(ts.first_wake_s, Some(1.0), "found before the window");
        let e = Timeseries::collect(rows(text), Some(&["nope"]), (0.0, 1.0))
            .err()
            .unwrap();
        assert!(e.to_string().contains("no column `nope`"), "{e}");
    }

    #[test]
    fn a_recording_re_saved_by_a_spreadsheet_reads_as_the_original() {
        let plain = "t_s,a,b\n0,1,\n0.5,2,3\n";
        let excel = "\u{feff}\"t_s\",\"a\",\"b\"\r\n0,\"1\",\r\n0.5,2,\"3\"\r\n";
        let (p, e) = (
            Timeseries::parse(plain, "p.csv").unwrap(),
            Timeseries::parse(excel, "e.csv").unwrap(),
        );
        assert_eq!(p.names, e.names);
        assert_eq!(p.rows.len(), e.rows.len());
        for (x, y) in p.rows.iter().zip(&e.rows) {
            assert_eq!(
                x.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                y.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
            );
        }
    }

    #[test]
    fn damaged_rows_name_their_line() {
        let e = Timeseries::parse("t_s,a\n0,1\n0.5\n", "t.csv")
            .err()
            .unwrap();
        assert!(e.to_string().starts_with("t.csv:3: row: 1 fields"), "{e}");
        let e = Timeseries::parse("t_s,a\n0,1\n0.5,x\n", "t.csv")
            .err()
            .unwrap();
        assert!(e.to_string().starts_with("t.csv:3: a:"), "{e}");
        let e = Timeseries::parse("a,t_s\n", "t.csv").err().unwrap();
        assert!(e.to_string().contains("t_s"), "{e}");
        assert!(Timeseries::parse("t_s,a\n", "t.csv").is_err());
    }

    #[test]
    fn nearest_rows_agree_with_a_search_of_the_whole_file() {
        let text = "t_s,a\n0,0\n0.3,1\n0.6,2\n0.9,3\n";
        let all = Timeseries::parse(text, "t.csv").unwrap();
        let times = [0.0, 0.1, 0.15, 0.44, 0.45, 0.46, 0.9];
        let search = |t: f64| {
            let mut best = 0;
            for (i, r) in all.rows.iter().enumerate() {
                if (r[0] - t).abs() < (all.rows[best][0] - t).abs() {
                    best = i;
                }
            }
            all.rows[best][1]
        };
        let mut picked = Vec::new();
        let mut n = NearestRows::new();
        let mut k = 0;
        let mut s = rows(text);
        while let Some(r) = s.next_row().unwrap() {
            while k < times.len() {
                match n.nearest(times[k], r) {
                    Some(row) => {
                        picked.push(row[1]);
                        k += 1;
                    }
                    None => break,
                }
            }
            n.passed(r);
        }
        let expected: Vec<f64> = times.iter().map(|&t| search(t)).collect();
        assert_eq!(picked, expected);
    }
}
