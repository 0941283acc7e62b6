//! Absurd finite values: a number that parses and passes a sign check but describes nothing
//! (`span_ft = 1e300`, `cm_qhat = 1e300`) is refused here, with its file, line and field, before
//! any physics sees it. The per-field range checks of each crate say what a value must be; these
//! bounds only say what no value of its kind can be.

use crate::LoadError;
use toml::de::{DeTable, DeValue};

/// No real number in a configuration file (lengths in m or ft, forces in N or lbf, inertias in
/// slug ft^2, coefficients, times, rates) comes near a billion: the heaviest aircraft's inertia
/// is about 5e7 slug ft^2, and integers (seeds, counts) are not bounded by this.
pub const MAX_MAGNITUDE: f64 = 1e9;

/// Tighter bounds by where a key sits in an aircraft's data (also inline, under
/// `aircraft_data.` in a scenario): the key's path starts with the prefix and ends with the
/// suffix.
struct Rule {
    prefix: &'static str,
    suffix: &'static str,
    max_abs: f64,
    what: &'static str,
}

const RULES: &[Rule] = &[
    Rule {
        prefix: "geometry.",
        suffix: "_ft",
        max_abs: 1000.0,
        what: "an aircraft dimension or position within 1000 ft (the largest aircraft ever built spans 385 ft)",
    },
    Rule {
        prefix: "geometry.",
        suffix: "_ft2",
        max_abs: 1e5,
        what: "an area within 1e5 ft^2 (the largest wing has about 1e4 ft^2)",
    },
    Rule {
        prefix: "mass.",
        suffix: "_lbf",
        max_abs: 2e6,
        what: "a weight within 2e6 lbf (the heaviest aircraft, the An-225, weighed 1.4e6 lbf)",
    },
    Rule {
        prefix: "aero.",
        suffix: "",
        max_abs: 1e3,
        what: "an aerodynamic coefficient, derivative or angle within 1000 (real ones are below 100)",
    },
    Rule {
        prefix: "f16.",
        suffix: "_per_rad",
        max_abs: 1e3,
        what: "an aerodynamic derivative within 1000 per rad",
    },
];

/// Refuse any float in `text` that is not finite or beyond `MAX_MAGNITUDE`, or beyond the
/// tighter bound of its kind (`RULES`), naming the file, line and field.
pub fn check_magnitudes(text: &str, origin: &str) -> Result<(), LoadError> {
    // A text that does not parse is left to the typed parse, whose error is better.
    let Ok(doc) = DeTable::parse(text) else {
        return Ok(());
    };
    let mut path = String::new();
    walk_table(doc.get_ref(), &mut path, text, origin)
}

fn walk_table(t: &DeTable, path: &mut String, text: &str, origin: &str) -> Result<(), LoadError> {
    for (k, v) in t.iter() {
        let len = path.len();
        if !path.is_empty() {
            path.push('.');
        }
        path.push_str(k.get_ref());
        walk_value(v.get_ref(), v.span().start, path, text, origin)?;
        path.truncate(len);
    }
    Ok(())
}

fn walk_value(
    v: &DeValue,
    offset: usize,
    path: &mut String,
    text: &str,
    origin: &str,
) -> Result<(), LoadError> {
    match v {
        DeValue::Table(t) => walk_table(t, path, text, origin),
        DeValue::Array(items) => {
            for it in items.iter() {
                walk_value(it.get_ref(), it.span().start, path, text, origin)?;
            }
            Ok(())
        }
        DeValue::Float(f) => {
            let x: f64 = f.as_str().parse().unwrap_or(f64::NAN);
            check(x, path, offset, text, origin)
        }
        _ => Ok(()),
    }
}

fn check(x: f64, path: &str, offset: usize, text: &str, origin: &str) -> Result<(), LoadError> {
    let key = path.strip_prefix("aircraft_data.").unwrap_or(path);
    let rule = RULES
        .iter()
        .find(|r| key.starts_with(r.prefix) && key.ends_with(r.suffix));
    let (max_abs, what) = match rule {
        Some(r) => (r.max_abs, r.what),
        None => (
            MAX_MAGNITUDE,
            "a finite number within 1e9 (no configuration value comes near it)",
        ),
    };
    if x.is_finite() && x.abs() <= max_abs {
        return Ok(());
    }
    Err(LoadError::Invalid {
        origin: origin.to_string(),
        line: Some(crate::line_at(text, offset)),
        source: Box::new(Absurd {
            field: path.to_string(),
            value: x,
            expected: what,
        }),
    })
}

/// A value no configuration can mean.
#[derive(Debug, thiserror::Error)]
#[error("`{field}` is {}: expected {expected}", short(*value))]
pub struct Absurd {
    pub field: String,
    pub value: f64,
    pub expected: &'static str,
}

/// 1e300 as `1e300`, not three hundred digits.
fn short(x: f64) -> String {
    if x.is_finite() && x != 0.0 && !(1e-4..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        check_magnitudes(text, "a.toml").unwrap_err().full_message()
    }

    #[test]
    fn absurd_values_are_refused_with_line_and_field() {
        let m = err("[geometry]\nwing_area_ft2 = 232.0\nspan_ft = 1e300\n");
        assert!(
            m.starts_with("a.toml:3: `geometry.span_ft` is 1e300"),
            "{m}"
        );
        let m = err("[aero]\ncl_alpha_per_rad = 5.0\ncm_qhat = 1e300\n");
        assert!(m.starts_with("a.toml:3: `aero.cm_qhat`"), "{m}");
        let m = err("[aircraft_data.geometry]\nspan_ft = 2000.0\n");
        assert!(m.contains("within 1000 ft"), "{m}");
        let m = err("[engines]\nspool = [[1.0, 2.0], [3.0, 4e12]]\n");
        assert!(m.starts_with("a.toml:2: `engines.spool`"), "{m}");
        let m = err("x = nan\n");
        assert!(m.contains("finite"), "{m}");
        // Integers (seeds) are not bounded; the shipped aircraft and scenarios pass.
        assert!(check_magnitudes("seed = 18446744073709551615\n", "a.toml").is_ok());
        for (name, text) in sim::presets::SCENARIOS {
            assert!(check_magnitudes(text, name).is_ok(), "{name}");
        }
        for t in [sim::presets::LEARJET23_TOML, sim::presets::F16_TOML] {
            if let Err(e) = check_magnitudes(t, "aircraft") {
                panic!("{}", e.full_message());
            }
        }
    }
}
