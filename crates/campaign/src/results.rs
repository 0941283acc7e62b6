//! `results.csv`: one row per run, conditions then metrics then outcome, and a CRC-32 of the row
//! so a damaged row is found rather than trusted. Numbers are written with Rust's shortest
//! round-trip formatting, so a row reads back to the same bits and the file is identical on every
//! machine. Empty fields mean "not applicable" (no encounter, no vortex felt).

use crate::config::{FlightRules, parse_turbulence, parse_vortex, turbulence_str, vortex_str};
use crate::error::{CampaignError, Result};
use crate::hazard::{HazardClass, Outcome};
use crate::matrix::{Encounter, RunPlan};
use crate::metrics::Metrics;
use crate::runner::RunResult;
use std::fmt::Write;

/// The columns, in order.
pub const COLUMNS: [&str; 25] = [
    "index",
    "seed",
    "encounter",
    "vortex",
    "gamma0_m2ps",
    "psi_wv_deg",
    "theta_wv_deg",
    "nominal_height_ft",
    "turbulence",
    "rules",
    "replicate",
    "lead_time_s",
    "encounter_h_m",
    "vortex_met",
    "max_bank_deg",
    "max_roll_rate_dps",
    "max_wake_roll_accel_dps2",
    "roll_control_ratio",
    "alt_loss_m",
    "min_h_m",
    "time_to_wings_level_s",
    "outcome",
    "hazard",
    "duration_s",
    "crc32",
];

pub fn header() -> String {
    let mut s = COLUMNS.join(",");
    s.push('\n');
    s
}

/// One cell of a row, typed: the CSV text and the Parquet column are both made from it, so the
/// two files cannot disagree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell {
    U64(u64),
    F64(Option<f64>),
    Bool(Option<bool>),
    Text(Option<&'static str>),
}

impl Cell {
    fn write(&self, s: &mut String) {
        match *self {
            Cell::U64(v) => {
                let _ = write!(s, "{v}");
            }
            Cell::F64(Some(v)) => {
                let _ = write!(s, "{v}");
            }
            Cell::Bool(Some(b)) => s.push_str(if b { "true" } else { "false" }),
            Cell::Text(Some(t)) => s.push_str(t),
            Cell::F64(None) | Cell::Bool(None) | Cell::Text(None) => {}
        }
    }
}

/// The cells of a run's row, in [`COLUMNS`] order (without the CRC). Empty cells are quantities
/// that do not apply: no encounter, or a vortex never felt.
pub fn cells(r: &RunResult) -> [Cell; 24] {
    let p = &r.plan;
    let m = &r.metrics;
    let e = p.encounter;
    [
        Cell::U64(p.index),
        Cell::U64(p.seed),
        Cell::Bool(Some(e.is_some())),
        Cell::Text(e.map(|e| vortex_str(e.vortex))),
        Cell::F64(e.map(|e| e.gamma0_m2ps)),
        Cell::F64(e.map(|e| e.psi_wv_deg)),
        Cell::F64(e.map(|e| e.theta_wv_deg)),
        Cell::F64(Some(p.nominal_height_ft)),
        Cell::Text(Some(turbulence_str(p.turbulence))),
        Cell::Text(Some(p.rules.as_str())),
        Cell::U64(u64::from(p.replicate)),
        Cell::F64(Some(p.lead_time_s)),
        Cell::F64(m.encounter_h_m),
        Cell::Bool(e.map(|_| m.vortex_met)),
        Cell::F64(m.max_bank_deg),
        Cell::F64(m.max_roll_rate_dps),
        Cell::F64(m.max_wake_roll_accel_dps2),
        Cell::F64(m.roll_control_ratio),
        Cell::F64(m.alt_loss_m),
        Cell::F64(m.min_h_m),
        Cell::F64(m.time_to_wings_level_s),
        Cell::Text(Some(r.outcome.as_str())),
        Cell::Text(Some(r.hazard.as_str())),
        Cell::F64(Some(r.duration_s)),
    ]
}

/// One line of `results.csv`, newline included.
pub fn row(r: &RunResult) -> String {
    let mut s = String::with_capacity(256);
    for (i, c) in cells(r).iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        c.write(&mut s);
    }
    let crc = crc32fast::hash(s.as_bytes());
    let _ = writeln!(s, ",{crc:08x}");
    s
}

/// The rows as a Parquet table (`results.parquet`): the columns of `results.csv` with their
/// types (whole numbers, floats, flags, text; empty cells are nulls) and each number's unit in
/// its field's metadata; `crc32` is the CSV row's checksum, so a row can be traced to its line.
pub fn table(results: &[RunResult], file_metadata: String) -> columnar::Table {
    use columnar::{Column, Values};
    let rows: Vec<[Cell; 24]> = results.iter().map(cells).collect();
    let mut columns: Vec<Column> = COLUMNS[..24]
        .iter()
        .zip(KINDS)
        .enumerate()
        .map(|(k, (name, kind))| {
            let values = match kind {
                Kind::U64 => Values::U64(
                    rows.iter()
                        .map(|r| match r[k] {
                            Cell::U64(v) => Some(v),
                            _ => None,
                        })
                        .collect(),
                ),
                Kind::F64 => Values::F64(
                    rows.iter()
                        .map(|r| match r[k] {
                            Cell::F64(v) => v,
                            _ => None,
                        })
                        .collect(),
                ),
                Kind::Bool => Values::Bool(
                    rows.iter()
                        .map(|r| match r[k] {
                            Cell::Bool(v) => v,
                            _ => None,
                        })
                        .collect(),
                ),
                Kind::Text => Values::Text(
                    rows.iter()
                        .map(|r| match r[k] {
                            Cell::Text(v) => v.map(str::to_string),
                            _ => None,
                        })
                        .collect(),
                ),
            };
            let unit = match kind {
                Kind::U64 | Kind::F64 => Some(columnar::unit_of(name).to_string()),
                Kind::Bool | Kind::Text => None,
            };
            Column {
                name: name.to_string(),
                unit,
                values,
            }
        })
        .collect();
    columns.push(Column {
        name: "crc32".into(),
        unit: None,
        values: Values::Text(
            results
                .iter()
                .map(|r| {
                    let line = row(r);
                    line.trim_end().rsplit_once(',').map(|(_, c)| c.to_string())
                })
                .collect(),
        ),
    });
    columnar::Table {
        columns,
        file_metadata,
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    U64,
    F64,
    Bool,
    Text,
}

/// The type of each cell of [`cells`], in order (a test checks they agree).
const KINDS: [Kind; 24] = {
    use Kind::*;
    [
        U64, U64, Bool, Text, F64, F64, F64, F64, Text, Text, U64, F64, F64, Bool, F64, F64, F64,
        F64, F64, F64, F64, Text, Text, F64,
    ]
};

/// A parsed row and the line it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct ParsedRow {
    pub line: usize,
    pub result: RunResult,
}

/// A parsed results file.
#[derive(Debug, Clone, PartialEq)]
pub struct ParsedResults {
    pub rows: Vec<ParsedRow>,
    /// Byte length of the complete lines: a last line without its newline (a write cut off by a
    /// kill) is not a row, and a resumed sweep truncates the file here.
    pub complete_len: usize,
    /// True when such a cut-off line was found.
    pub partial_tail: bool,
}

fn parse_row(text: &str, origin: &str, line: usize) -> Result<RunResult> {
    let err = |field: &str, problem: String| CampaignError::row(origin, line, field, problem);
    let fields: Vec<&str> = text.split(',').collect();
    if fields.len() != COLUMNS.len() {
        return Err(err(
            "row",
            format!(
                "{} fields where the header has {} (a damaged line)",
                fields.len(),
                COLUMNS.len()
            ),
        ));
    }
    let (body, crc_text) = text
        .rsplit_once(',')
        .ok_or_else(|| err("crc32", "missing".into()))?;
    let crc = u32::from_str_radix(crc_text, 16)
        .map_err(|_| err("crc32", format!("`{crc_text}` is not 8 hex digits")))?;
    if crc != crc32fast::hash(body.as_bytes()) || crc_text.len() != 8 {
        return Err(err(
            "crc32",
            "does not match the row: the line is corrupted".into(),
        ));
    }
    let f = |i: usize| fields[i];
    let num = |i: usize| -> Result<f64> {
        f(i).parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| err(COLUMNS[i], format!("`{}` is not a finite number", f(i))))
    };
    let opt_num = |i: usize| -> Result<Option<f64>> {
        if f(i).is_empty() {
            Ok(None)
        } else {
            num(i).map(Some)
        }
    };
    let int = |i: usize| -> Result<u64> {
        f(i).parse::<u64>()
            .map_err(|_| err(COLUMNS[i], format!("`{}` is not a whole number", f(i))))
    };
    let encounter = match f(2) {
        "true" => {
            let vortex = parse_vortex(f(3))
                .ok_or_else(|| err("vortex", format!("`{}`: expected left or right", f(3))))?;
            Some(Encounter {
                vortex,
                gamma0_m2ps: num(4)?,
                psi_wv_deg: num(5)?,
                theta_wv_deg: num(6)?,
            })
        }
        "false" => {
            if let Some(i) = (3..=6).find(|&i| !f(i).is_empty()) {
                return Err(err(
                    COLUMNS[i],
                    "must be empty for a run without an encounter".into(),
                ));
            }
            None
        }
        other => {
            return Err(err(
                "encounter",
                format!("`{other}`: expected true or false"),
            ));
        }
    };
    let plan = RunPlan {
        index: int(0)?,
        seed: int(1)?,
        encounter,
        nominal_height_ft: num(7)?,
        turbulence: parse_turbulence(f(8)).ok_or_else(|| {
            err(
                "turbulence",
                format!("`{}`: expected none, moderate or high", f(8)),
            )
        })?,
        rules: FlightRules::parse(f(9))
            .ok_or_else(|| err("rules", format!("`{}`: expected vfr or ifr", f(9))))?,
        replicate: u32::try_from(int(10)?).map_err(|_| err("replicate", "too large".into()))?,
        lead_time_s: num(11)?,
    };
    let vortex_met = match (plan.encounter.is_some(), f(13)) {
        (true, "true") => true,
        (true, "false") => false,
        (false, "") => false,
        (true, other) => {
            return Err(err(
                "vortex_met",
                format!("`{other}`: expected true or false for an encounter run"),
            ));
        }
        (false, other) => {
            return Err(err(
                "vortex_met",
                format!("`{other}`: must be empty for a run without an encounter"),
            ));
        }
    };
    let metrics = Metrics {
        encounter_h_m: opt_num(12)?,
        vortex_met,
        max_bank_deg: opt_num(14)?,
        max_roll_rate_dps: opt_num(15)?,
        max_wake_roll_accel_dps2: opt_num(16)?,
        roll_control_ratio: opt_num(17)?,
        alt_loss_m: opt_num(18)?,
        min_h_m: opt_num(19)?,
        time_to_wings_level_s: opt_num(20)?,
    };
    if !vortex_met && let Some(i) = (14..=18).chain([20]).find(|&i| !f(i).is_empty()) {
        return Err(err(
            COLUMNS[i],
            "must be empty for a run that never met its vortex".into(),
        ));
    }
    Ok(RunResult {
        plan,
        metrics,
        outcome: Outcome::parse(f(21))
            .ok_or_else(|| err("outcome", format!("`{}` is not an outcome", f(21))))?,
        hazard: HazardClass::parse(f(22)).ok_or_else(|| {
            err(
                "hazard",
                format!(
                    "`{}`: expected no_encounter, vortex_not_met, nonhazardous or hazardous",
                    f(22)
                ),
            )
        })?,
        duration_s: num(23)?,
    })
}

/// Parse a results file; `origin` names it in errors (with the line and the field).
pub fn parse(text: &str, origin: &str) -> Result<ParsedResults> {
    let mut rows = Vec::new();
    let mut offset = 0;
    let mut complete_len = 0;
    let mut partial_tail = false;
    for (i, raw) in text.split_inclusive('\n').enumerate() {
        let line_no = i + 1;
        offset += raw.len();
        let Some(line) = raw.strip_suffix('\n') else {
            partial_tail = true;
            break;
        };
        let line = line.strip_suffix('\r').unwrap_or(line);
        complete_len = offset;
        if line_no == 1 {
            if line != header().trim_end() {
                return Err(CampaignError::row(
                    origin,
                    1,
                    "header",
                    format!(
                        "`{line}` is not the results header (expected `{}`)",
                        header().trim_end()
                    ),
                ));
            }
            continue;
        }
        if line.is_empty() {
            return Err(CampaignError::row(origin, line_no, "row", "an empty line"));
        }
        rows.push(ParsedRow {
            line: line_no,
            result: parse_row(line, origin, line_no)?,
        });
    }
    if text.is_empty() {
        return Err(CampaignError::row(origin, 1, "header", "the file is empty"));
    }
    if complete_len == 0 {
        // Not even the header is complete.
        partial_tail = true;
    }
    Ok(ParsedResults {
        rows,
        complete_len,
        partial_tail,
    })
}

/// The whole file, rows sorted by run index.
pub fn sorted_text(results: &mut [RunResult]) -> String {
    results.sort_by_key(|r| r.plan.index);
    let mut s = header();
    for r in results.iter() {
        s.push_str(&row(r));
    }
    s
}
