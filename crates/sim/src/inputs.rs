//! The inputs file: cockpit controls over time, one column per control.
//!
//! Format (documented in docs/formats.md): optional `#` comment lines, then a header whose first
//! column is `tick` (one row per sim tick) or `t_s` (rows at times, each held until the next),
//! then any subset of the control columns (`flight::CONTROL_COLUMNS`); controls without a column
//! hold their trim value. A recorded `inputs.csv` has `tick`, `t_s` and every control, one row
//! per tick, and replays exactly.

use crate::scenario::{MAX_DURATION_S, MAX_RATE_HZ};
use flight::{CONTROL_COLUMNS, PilotControls};
use thiserror::Error;

/// A bad inputs file: where, which field, what is wrong and what is expected.
#[derive(Debug, Error, PartialEq)]
#[error("{origin}:{line}: {field}: {problem}; expected {expected}")]
pub struct InputError {
    pub origin: String,
    pub line: usize,
    pub field: String,
    pub problem: String,
    pub expected: String,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeBase {
    Tick,
    Time,
}

#[derive(Debug, Clone, PartialEq)]
struct Row {
    /// Tick, or time in seconds.
    key: f64,
    values: [Option<f64>; 12],
}

/// Parsed control schedule.
#[derive(Debug, Clone)]
pub struct InputSchedule {
    pub time_base: TimeBase,
    rows: Vec<Row>,
    /// The file (for errors about the schedule as a whole).
    origin: String,
    /// The physical line of the last row.
    last_line: usize,
}

/// Two schedules are equal when they play the same controls (where they were read from and on
/// which lines is not part of that).
impl PartialEq for InputSchedule {
    fn eq(&self, other: &Self) -> bool {
        self.time_base == other.time_base && self.rows == other.rows
    }
}

fn parse_value(s: &str, is_bool: bool) -> Option<f64> {
    let t = s.trim();
    if is_bool {
        match t {
            "0" | "false" => return Some(0.0),
            "1" | "true" => return Some(1.0),
            _ => return None,
        }
    }
    t.parse::<f64>().ok().filter(|v| v.is_finite())
}

impl InputSchedule {
    pub fn parse(text: &str, origin: &str) -> Result<InputSchedule, InputError> {
        let err = |line: usize, field: &str, problem: String, expected: &str| InputError {
            origin: origin.to_string(),
            line,
            field: field.to_string(),
            problem,
            expected: expected.to_string(),
        };
        // The csv crate reads what spreadsheets and R write: a UTF-8 byte-order mark, CRLF line
        // ends, quoted fields (a quoted header included). Records keep their own line numbers.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        // The csv reader's own positions skip comment and blank lines (and miscount CRLF), so
        // lines are counted here: the k-th record is the k-th line that is neither blank nor a
        // comment (a control value never spans lines; a quoted line break is refused below).
        let content_lines: Vec<usize> = text
            .split('\n')
            .enumerate()
            .filter(|(_, l)| !(l.trim().is_empty() || l.starts_with('#')))
            .map(|(i, _)| i + 1)
            .collect();
        let line_of = |k: usize| {
            content_lines
                .get(k)
                .copied()
                .unwrap_or_else(|| text.split('\n').count())
        };
        let mut seen = 0usize;
        let mut records = reader.records().filter_map(move |r| match r {
            // A blank (or all-blank) line is no record.
            Ok(rec) if rec.iter().all(|f| f.trim().is_empty()) => None,
            Ok(rec) => {
                let line = line_of(seen);
                seen += 1;
                if rec.iter().any(|f| f.contains('\n')) {
                    return Some(Err((line, "a quoted field spans lines".to_string())));
                }
                Some(Ok((line, rec)))
            }
            Err(e) => Some(Err((line_of(seen), e.to_string()))),
        });
        let csv_err = |(line, e): (usize, String)| {
            err(
                line,
                "row",
                format!("not readable as CSV: {e}"),
                "comma-separated values in UTF-8",
            )
        };
        let (header_line, header) = match records.next() {
            Some(Ok(h)) => h,
            Some(Err(e)) => return Err(csv_err(e)),
            None => {
                return Err(err(
                    1,
                    "header",
                    "the file has no header line".into(),
                    "a header such as `tick,column,wheel` or `t_s,throttle_left`",
                ));
            }
        };
        let names: Vec<&str> = header.iter().map(str::trim).collect();
        let time_base = match names[0] {
            "tick" => TimeBase::Tick,
            "t_s" => TimeBase::Time,
            other => {
                return Err(err(
                    header_line,
                    "header",
                    format!("first column is `{other}`"),
                    "`tick` or `t_s` as the first column of the header",
                ));
            }
        };
        // Column index -> control index (None for an ignored `t_s` next to `tick`).
        let mut map: Vec<Option<usize>> = Vec::with_capacity(names.len());
        for (ci, name) in names.iter().enumerate().skip(1) {
            if *name == "t_s" && time_base == TimeBase::Tick && ci == 1 {
                map.push(None);
                continue;
            }
            match CONTROL_COLUMNS.iter().position(|c| c == name) {
                Some(k) => {
                    if map.contains(&Some(k)) {
                        return Err(err(
                            header_line,
                            name,
                            "column appears twice".into(),
                            "each control at most once",
                        ));
                    }
                    map.push(Some(k));
                }
                None => {
                    return Err(err(
                        header_line,
                        name,
                        "unknown column".into(),
                        &format!("one of: {}", CONTROL_COLUMNS.join(", ")),
                    ));
                }
            }
        }
        let mut rows: Vec<Row> = Vec::new();
        let mut last_line = header_line;
        for rec in records {
            let (n, rec) = rec.map_err(csv_err)?;
            let fields: Vec<&str> = rec.iter().map(str::trim).collect();
            if fields.len() != names.len() {
                return Err(err(
                    n,
                    "row",
                    format!(
                        "{} fields where the header has {} (a truncated or damaged line)",
                        fields.len(),
                        names.len()
                    ),
                    "one value per header column",
                ));
            }
            let key = match time_base {
                TimeBase::Tick => {
                    fields[0]
                        .trim()
                        .parse::<u64>()
                        .map(|t| t as f64)
                        .map_err(|_| {
                            err(
                                n,
                                "tick",
                                format!("`{}` is not a tick number", fields[0].trim()),
                                "a whole number >= 0",
                            )
                        })?
                }
                TimeBase::Time => parse_value(fields[0], false)
                    .filter(|t| *t >= 0.0)
                    .ok_or_else(|| {
                        err(
                            n,
                            "t_s",
                            format!("`{}` is not a time", fields[0].trim()),
                            "a finite number of seconds >= 0",
                        )
                    })?,
            };
            // Bounded here so that no tick count derived from the file can overflow; the run's
            // own rate is checked against MAX_DURATION_S by `span_ticks`.
            let (limit, what) = match time_base {
                TimeBase::Tick => (MAX_DURATION_S * MAX_RATE_HZ, "ticks"),
                TimeBase::Time => (MAX_DURATION_S, "s"),
            };
            if key > limit {
                return Err(err(
                    n,
                    names[0],
                    format!("{key} is beyond the longest run"),
                    &format!(
                        "at most {limit} {what} ({MAX_DURATION_S} s, the bound of sim.duration_s)"
                    ),
                ));
            }
            if let Some(prev) = rows.last().filter(|p| key <= p.key) {
                return Err(err(
                    n,
                    names[0],
                    format!("{key} does not increase (previous row {})", prev.key),
                    "strictly increasing values",
                ));
            }
            let mut values = [None; 12];
            for (ci, m) in map.iter().enumerate() {
                let raw = fields[ci + 1];
                let name = names[ci + 1];
                match m {
                    None => {
                        parse_value(raw, false).ok_or_else(|| {
                            err(
                                n,
                                name,
                                format!("`{}` is not a number", raw.trim()),
                                "a finite number",
                            )
                        })?;
                    }
                    Some(k) => {
                        let is_bool = matches!(CONTROL_COLUMNS[*k], "gear_down" | "yaw_damper_on");
                        let v = parse_value(raw, is_bool).ok_or_else(|| {
                            err(
                                n,
                                name,
                                format!(
                                    "`{}` is not {}",
                                    raw.trim(),
                                    if is_bool { "0 or 1" } else { "a finite number" }
                                ),
                                if is_bool {
                                    "0, 1, true or false"
                                } else {
                                    "a finite number (no NaN or infinity)"
                                },
                            )
                        })?;
                        let (lo, hi) = range(CONTROL_COLUMNS[*k]);
                        if v < lo || v > hi {
                            return Err(err(
                                n,
                                name,
                                format!("{v} is out of range"),
                                &format!("{lo} to {hi}"),
                            ));
                        }
                        values[*k] = Some(v);
                    }
                }
            }
            rows.push(Row { key, values });
            last_line = n;
        }
        if rows.is_empty() {
            return Err(err(
                header_line,
                "rows",
                "the file has a header but no rows".into(),
                "at least one row of control values",
            ));
        }
        Ok(InputSchedule {
            time_base,
            rows,
            origin: origin.to_string(),
            last_line,
        })
    }

    /// Number of ticks the schedule covers at a rate: its last tick + 1 (tick files) or its last
    /// time (time files). A schedule longer than `MAX_DURATION_S` at this rate is refused, naming
    /// the file and the line of its last row.
    pub fn span_ticks(&self, dt_s: f64) -> Result<u64, InputError> {
        let last = self.rows.last().map(|r| r.key).unwrap_or(0.0);
        let (ticks, field) = match self.time_base {
            TimeBase::Tick => (last + 1.0, "tick"),
            TimeBase::Time => ((last / dt_s).round() + 1.0, "t_s"),
        };
        let span_s = (ticks - 1.0) * dt_s;
        if !(span_s.is_finite() && span_s <= MAX_DURATION_S) {
            return Err(InputError {
                origin: self.origin.clone(),
                line: self.last_line,
                field: field.into(),
                problem: format!(
                    "the last row, {last}, makes a run of {span_s} s at {} Hz",
                    1.0 / dt_s
                ),
                expected: format!(
                    "a run of at most {MAX_DURATION_S} s (the bound of sim.duration_s)"
                ),
            });
        }
        Ok(ticks as u64)
    }

    /// A player that walks the schedule tick by tick.
    pub fn player(&self, dt_s: f64) -> InputPlayer<'_> {
        InputPlayer {
            schedule: self,
            dt_s,
            cursor: 0,
            held: [None; 12],
        }
    }
}

/// Physical range of each control column.
pub fn range(name: &str) -> (f64, f64) {
    match name {
        "column" | "wheel" | "pedals" | "pitch_trim" | "roll_trim" => (-1.0, 1.0),
        "flap_handle_deg" => (0.0, 40.0),
        _ => (0.0, 1.0),
    }
}

/// Walks an `InputSchedule`; rows apply from their tick (or the first tick at or after their
/// time) until the next row.
pub struct InputPlayer<'a> {
    schedule: &'a InputSchedule,
    dt_s: f64,
    cursor: usize,
    held: [Option<f64>; 12],
}

impl InputPlayer<'_> {
    /// The controls of `tick`, with columns never given taken from `base` (the trim).
    pub fn controls(&mut self, tick: u64, base: &PilotControls) -> PilotControls {
        let rows = &self.schedule.rows;
        while self.cursor < rows.len() {
            let r = &rows[self.cursor];
            let start_tick = match self.schedule.time_base {
                TimeBase::Tick => r.key as u64,
                TimeBase::Time => (r.key / self.dt_s - 1e-9).ceil().max(0.0) as u64,
            };
            if start_tick > tick {
                break;
            }
            for (h, v) in self.held.iter_mut().zip(r.values.iter()) {
                if v.is_some() {
                    *h = *v;
                }
            }
            self.cursor += 1;
        }
        apply(base, &self.held)
    }
}

fn apply(base: &PilotControls, v: &[Option<f64>; 12]) -> PilotControls {
    let g = |i: usize, d: f64| v[i].unwrap_or(d);
    let b = |i: usize, d: bool| v[i].map(|x| x >= 0.5).unwrap_or(d);
    PilotControls {
        column: g(0, base.column),
        wheel: g(1, base.wheel),
        pedals: g(2, base.pedals),
        throttle_left: g(3, base.throttle_left),
        throttle_right: g(4, base.throttle_right),
        pitch_trim: g(5, base.pitch_trim),
        roll_trim: g(6, base.roll_trim),
        flap_handle_deg: g(7, base.flap_handle_deg),
        gear_down: b(8, base.gear_down),
        spoilers: g(9, base.spoilers),
        brakes: g(10, base.brakes),
        yaw_damper_on: b(11, base.yaw_damper_on),
    }
}

/// Header of a recorded `inputs.csv`.
pub fn recorded_header() -> String {
    format!("tick,t_s,{}\n", CONTROL_COLUMNS.join(","))
}

/// One row of a recorded `inputs.csv` (every control, exactly as the model consumed it).
pub fn recorded_row(out: &mut String, tick: u64, t_s: f64, c: &PilotControls) {
    use std::fmt::Write;
    let b = |x: bool| if x { 1 } else { 0 };
    let _ = writeln!(
        out,
        "{tick},{t_s},{},{},{},{},{},{},{},{},{},{},{},{}",
        c.column,
        c.wheel,
        c.pedals,
        c.throttle_left,
        c.throttle_right,
        c.pitch_trim,
        c.roll_trim,
        c.flap_handle_deg,
        b(c.gear_down),
        c.spoilers,
        c.brakes,
        b(c.yaw_damper_on)
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recorded_rows_parse_back_exactly() {
        let c = PilotControls {
            column: 0.123456789,
            wheel: -0.3,
            throttle_left: 0.27609381754666,
            gear_down: true,
            ..PilotControls::NEUTRAL
        };
        let mut s = recorded_header();
        recorded_row(&mut s, 0, 0.0, &c);
        recorded_row(&mut s, 1, 0.005, &c);
        let sch = InputSchedule::parse(&s, "inputs.csv").unwrap();
        let mut p = sch.player(0.005);
        assert_eq!(p.controls(1, &PilotControls::NEUTRAL), c);
        assert_eq!(sch.span_ticks(0.005), Ok(2));
    }

    #[test]
    fn time_rows_hold_and_missing_columns_keep_trim() {
        let s = "# a doublet\nt_s,wheel\n0,0\n1.0,0.5\n2.0,0\n";
        let sch = InputSchedule::parse(s, "x.csv").unwrap();
        let base = PilotControls {
            throttle_left: 0.4,
            ..PilotControls::NEUTRAL
        };
        let mut p = sch.player(0.01);
        assert_eq!(p.controls(99, &base).wheel, 0.0);
        let c = p.controls(100, &base);
        assert_eq!(c.wheel, 0.5);
        assert_eq!(c.throttle_left, 0.4);
        assert_eq!(p.controls(200, &base).wheel, 0.0);
    }

    #[test]
    fn spreadsheet_csv_with_bom_crlf_and_quoted_header_reads_as_plain() {
        let plain = "tick,column,wheel\n0,0.1,-0.2\n5,0.2,0\n";
        let excel = "\u{feff}\"tick\",\"column\",\"wheel\"\r\n0,0.1,-0.2\r\n\r\n5,\"0.2\",0\r\n";
        let a = InputSchedule::parse(plain, "a.csv").unwrap();
        let b = InputSchedule::parse(excel, "b.csv").unwrap();
        assert_eq!(a, b);
        // Line numbers count the physical lines, blank ones and comments included.
        let e = InputSchedule::parse("# note\r\ntick,wheel\r\n\r\n0,abc\r\n", "c.csv").unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (4, "wheel"), "{e}");
        // An unterminated quote is a CSV error with its line, not a panic.
        let e = InputSchedule::parse("tick,wheel\n0,\"0.1\n", "d.csv").unwrap_err();
        assert_eq!(e.field, "row", "{e}");
    }

    #[test]
    fn a_schedule_longer_than_the_longest_run_is_refused_with_its_line() {
        // A last tick of u64::MAX used to wrap the run length to 0 ticks.
        let e =
            InputSchedule::parse("tick,wheel\n0,0\n18446744073709551615,0\n", "a.csv").unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (3, "tick"), "{e}");
        let e = InputSchedule::parse("t_s,wheel\n0,0\n1e300,0\n", "b.csv").unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (3, "t_s"), "{e}");
        // Within the tick bound but too long at a slow rate: refused by span_ticks.
        let sch = InputSchedule::parse("# long\ntick,wheel\n0,0\n20000000,0\n", "c.csv").unwrap();
        let e = sch.span_ticks(1.0 / 50.0).unwrap_err();
        assert_eq!(
            (e.origin.as_str(), e.line, e.field.as_str()),
            ("c.csv", 4, "tick"),
            "{e}"
        );
        assert_eq!(sch.span_ticks(1.0 / 1000.0), Ok(20_000_001));
        // The longest run itself is accepted.
        let sch = InputSchedule::parse("t_s,wheel\n0,0\n36000,0\n", "d.csv").unwrap();
        assert_eq!(sch.span_ticks(0.005), Ok(7_200_001));
    }

    #[test]
    fn errors_name_line_and_field() {
        let e = InputSchedule::parse("column,wheel\n0,0\n", "a.csv").unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (1, "header"));
        let e = InputSchedule::parse("tick,wheel\n0,abc\n", "a.csv").unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (2, "wheel"));
        let e = InputSchedule::parse("tick,wheel\n0,NaN\n", "a.csv").unwrap_err();
        assert_eq!(e.field, "wheel");
        let e = InputSchedule::parse("tick,wheel,column\n0,0,0\n1,0.1", "a.csv").unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (3, "row"));
        let e = InputSchedule::parse("tick,bogus\n0,0\n", "a.csv").unwrap_err();
        assert_eq!(e.field, "bogus");
        let e = InputSchedule::parse("tick,wheel\n0,2\n", "a.csv").unwrap_err();
        assert!(e.to_string().contains("out of range"));
        assert!(InputSchedule::parse("", "a.csv").is_err());
    }
}
