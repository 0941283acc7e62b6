//! The seed 001 Appendix B pilot questionnaire (figure 18) and hazard rating scale (figure 17),
//! asked in the terminal after each run and stored with it as `answers.json`.
//!
//! Seed 001 abandoned the 1-5 rating scale for the analysis ("no correlation between the direct
//! assessment of hazard (question 3) and the pilots' rating from the scale"); the hazard
//! boundary rests on question 3 alone. Both are still asked, as the seed did, so the data set is
//! complete. The scale's adjectival phrases (figure 17) are not in the seed's text: the 1 anchors
//! below are the text's own words ("aircraft control was not a factor, the demands on the pilot
//! were light, and the aircraft excursions were negligible"); the 5 anchors are this project's.

use serde::{Deserialize, Serialize};
use std::io::{BufRead, Write};

/// Question 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContinueOrAbort {
    Continued,
    Aborted,
}

/// Question 4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PrimaryHazard {
    GroundImpact,
    StructuralFailureDueToVortex,
    StructuralFailureDueToRecovery,
}

/// Figure 17: four columns, each 1 (least) to 5 (most).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rating {
    pub aircraft_control: u8,
    pub demands_on_pilot: u8,
    pub aircraft_excursions: u8,
    pub hazard: u8,
}

/// `answers.json` of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Answers {
    pub pilot: String,
    pub run_index: u64,
    /// When the answers were given (UTC, from the caller's clock; never used in results).
    pub answered_utc: String,
    /// Who flew the run: "pilot" (the cockpit), or the pilot model (`campaign fly --pilot-model`).
    pub flown_by: String,
    /// (1) Briefly describe the vortex encounter.
    pub description: String,
    /// (2) Would you have continued on normal flight or aborted the task if this encounter
    /// occurred in flight?
    pub continue_or_abort: ContinueOrAbort,
    /// (3) Did you consider the run hazardous?
    pub hazardous: bool,
    /// (4) If the upset was deemed as hazardous, was the primary hazard: ...
    pub primary_hazard: Option<PrimaryHazard>,
    /// (5) Other comments.
    pub comments: String,
    pub rating: Rating,
}

/// The rating scale's columns: (key, title, anchor of 1, anchor of 5).
pub const SCALE: [(&str, &str, &str, &str); 4] = [
    (
        "aircraft_control",
        "Aircraft control",
        "not a factor",
        "control lost",
    ),
    (
        "demands_on_pilot",
        "Demands on the pilot",
        "light",
        "beyond the pilot's capability",
    ),
    (
        "aircraft_excursions",
        "Aircraft excursions",
        "negligible",
        "extreme",
    ),
    ("hazard", "Hazard", "none", "extreme"),
];

/// Ask the questionnaire and the rating scale on a terminal. Each answer is re-asked until it is
/// valid. `Ok(None)`: the input ended (the pilot stopped; nothing is stored).
pub fn ask<R: BufRead, W: Write>(
    input: &mut R,
    out: &mut W,
    pilot: &str,
    run_index: u64,
    run_number: u64,
    flown_by: &str,
    answered_utc: &str,
) -> std::io::Result<Option<Answers>> {
    writeln!(out, "\nPILOT {pilot}    RUN NUMBER {run_number}")?;
    let Some(description) = free_text(input, out, "(1) Briefly describe the vortex encounter.")?
    else {
        return Ok(None);
    };
    let Some(c) = choice(
        input,
        out,
        "(2) Would you have continued on normal flight or aborted the task if this encounter occurred in flight? [c]ontinued / [a]borted",
        &[("c", 0), ("continued", 0), ("a", 1), ("aborted", 1)],
    )?
    else {
        return Ok(None);
    };
    let continue_or_abort = if c == 0 {
        ContinueOrAbort::Continued
    } else {
        ContinueOrAbort::Aborted
    };
    let Some(h) = choice(
        input,
        out,
        "(3) Did you consider the run hazardous? [y]es / [n]o",
        &[("y", 1), ("yes", 1), ("n", 0), ("no", 0)],
    )?
    else {
        return Ok(None);
    };
    let hazardous = h == 1;
    let primary_hazard = if hazardous {
        let Some(k) = choice(
            input,
            out,
            "(4) Was the primary hazard: [g]round impact / structural failure due to [v]ortex / structural failure due to [r]ecovery attempt?",
            &[("g", 0), ("v", 1), ("r", 2)],
        )?
        else {
            return Ok(None);
        };
        Some(
            [
                PrimaryHazard::GroundImpact,
                PrimaryHazard::StructuralFailureDueToVortex,
                PrimaryHazard::StructuralFailureDueToRecovery,
            ][k],
        )
    } else {
        None
    };
    let Some(comments) = free_text(input, out, "(5) Other comments:")? else {
        return Ok(None);
    };
    writeln!(
        out,
        "\nVortex hazard rating scale: rate each column 1 to 5."
    )?;
    let mut v = [0u8; 4];
    for (slot, (_, title, lo, hi)) in v.iter_mut().zip(SCALE) {
        let q = format!("  {title}: 1 = {lo} ... 5 = {hi}");
        let Some(k) = choice(
            input,
            out,
            &q,
            &[("1", 1), ("2", 2), ("3", 3), ("4", 4), ("5", 5)],
        )?
        else {
            return Ok(None);
        };
        *slot = k as u8;
    }
    Ok(Some(Answers {
        pilot: pilot.to_string(),
        run_index,
        answered_utc: answered_utc.to_string(),
        flown_by: flown_by.to_string(),
        description,
        continue_or_abort,
        hazardous,
        primary_hazard,
        comments,
        rating: Rating {
            aircraft_control: v[0],
            demands_on_pilot: v[1],
            aircraft_excursions: v[2],
            hazard: v[3],
        },
    }))
}

fn read_line<R: BufRead>(input: &mut R) -> std::io::Result<Option<String>> {
    let mut s = String::new();
    if input.read_line(&mut s)? == 0 {
        return Ok(None);
    }
    Ok(Some(s.trim().to_string()))
}

fn free_text<R: BufRead, W: Write>(
    input: &mut R,
    out: &mut W,
    q: &str,
) -> std::io::Result<Option<String>> {
    write!(out, "{q}\n> ")?;
    out.flush()?;
    read_line(input)
}

fn choice<R: BufRead, W: Write>(
    input: &mut R,
    out: &mut W,
    q: &str,
    options: &[(&str, usize)],
) -> std::io::Result<Option<usize>> {
    loop {
        write!(out, "{q}\n> ")?;
        out.flush()?;
        let Some(a) = read_line(input)? else {
            return Ok(None);
        };
        let a = a.to_lowercase();
        if let Some((_, k)) = options.iter().find(|(o, _)| *o == a) {
            return Ok(Some(*k));
        }
        let valid: Vec<&str> = options.iter().map(|(o, _)| *o).collect();
        writeln!(
            out,
            "  `{a}` is not an answer here: type one of {}",
            valid.join(", ")
        )?;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scripted_pilot_answers_everything_and_bad_answers_are_asked_again() {
        let script =
            "rolled hard left at 300 ft\nmaybe\na\ny\nv\nwheel to the stop\n6\n3\n2\n4\n3\n";
        let mut out = Vec::new();
        let a = ask(
            &mut script.as_bytes(),
            &mut out,
            "A",
            7,
            8,
            "pilot",
            "2026-01-01T00:00:00Z",
        )
        .unwrap()
        .unwrap();
        assert_eq!(a.description, "rolled hard left at 300 ft");
        assert_eq!(a.continue_or_abort, ContinueOrAbort::Aborted);
        assert!(a.hazardous);
        assert_eq!(
            a.primary_hazard,
            Some(PrimaryHazard::StructuralFailureDueToVortex)
        );
        assert_eq!(
            a.rating,
            Rating {
                aircraft_control: 3,
                demands_on_pilot: 2,
                aircraft_excursions: 4,
                hazard: 3
            }
        );
        let text = String::from_utf8(out).unwrap();
        assert!(
            text.contains("`maybe` is not an answer") && text.contains("`6` is not an answer"),
            "{text}"
        );
        let back: Answers = serde_json::from_str(&serde_json::to_string(&a).unwrap()).unwrap();
        assert_eq!(back, a);
    }

    #[test]
    fn a_non_hazardous_run_skips_question_4_and_the_end_of_input_stops() {
        let a = ask(
            &mut "mild\nc\nn\n\n1\n1\n1\n1\n".as_bytes(),
            &mut Vec::new(),
            "B",
            0,
            1,
            "pilot",
            "t",
        )
        .unwrap()
        .unwrap();
        assert!(!a.hazardous && a.primary_hazard.is_none());
        assert!(
            ask(
                &mut "mild\nc\n".as_bytes(),
                &mut Vec::new(),
                "B",
                0,
                1,
                "pilot",
                "t"
            )
            .unwrap()
            .is_none()
        );
    }
}
