//! The wake map (`sim::wake_map`, what `wakesim wake-map` draws) against a strip closed form:
//! sign and magnitude of the rolling moment coefficient with the wing centred on one core and
//! offset by +-b/4 from it (derivation in docs/interaction.md, "The wake map against a strip
//! integral").
//!
//! Closed form: a wing strip at span station `y` (right positive) with chord `c(y)` in an upwash
//! `w(y)` carries, to first order in `w/V`, the normal force `(rho/2) V (a + cd0) c(y) w(y)` per
//! unit span (`a` the section lift slope with Prandtl-Glauert, `cd0` the section drag turned
//! with the flow), and rolls the aircraft by `-y` times it. Over both exposed semispans of the
//! trapezoid (`c(y) = c_0 (1 - (1 - lambda) |y| / s)`, `c_0 = 2 S / (b (1 + lambda))`):
//!
//! `Cl = -(a + cd0) / (V S b) * integral c(y) w(y) y dy`
//!
//! with `w(y)` the pair's upwash on the wing's span line (the same vortex profile, both cores),
//! integrated by Simpson's rule on 4000 intervals per semispan: independent of the strip
//! layout, the three-quarter-chord sampling, the local stall limit and the tails.

use crate::check::{Check, Group};
use glam::DVec3;
use sim::wake_map::WakeMapper;
use wake::VortexSide;

/// The map's default scenario (`wakesim wake-map`): seed 001's 1500 ft^2/s Table V vortex.
const SCENARIO: &str = "table5-g1500-r15-300ft";
const SOURCE: &str =
    "strip integral of the same vortex profile over the trapezoidal wing (docs/interaction.md)";

fn mapper(side: VortexSide) -> Result<WakeMapper, String> {
    let mut sc = sim::presets::scenario(SCENARIO).map_err(|e| e.to_string())?;
    if let Some(e) = sc.encounter.as_mut() {
        e.vortex = side;
    }
    WakeMapper::new(sc).map_err(|e| e.to_string())
}

/// Simpson's rule of `f` on `[a, b]` with `n` (even) intervals.
fn simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        s += w * f(a + i as f64 * h);
    }
    s * h / 3.0
}

/// The closed-form rolling moment coefficient at the c.g. offset (dy right, dz below the core).
fn closed_form_cl(m: &mut WakeMapper, dy_m: f64, dz_m: f64) -> Result<f64, String> {
    let p = m.params();
    let g = &p.data.geometry;
    let ic = &p.data.interaction;
    let (b, s_area, lambda) = (p.span_m, p.wing_area_m2, g.taper_ratio);
    let semi = 0.5 * b;
    // Exposed root and the wing's height: where the layout puts the wing (geometry, not the
    // physics under test): the innermost strip's inner edge and the strips' mean height.
    let layout = flight::strip::Layout::new(p).map_err(|e| e.to_string())?;
    let wing: Vec<&flight::strip::Strip> = layout
        .strips
        .iter()
        .filter(|s| {
            matches!(
                s.surface,
                flight::strip::Surface::LeftWing | flight::strip::Surface::RightWing
            )
        })
        .collect();
    let inner = wing
        .iter()
        .filter(|s| s.surface == flight::strip::Surface::RightWing)
        .min_by(|a, b| a.force_point_body_m.y.total_cmp(&b.force_point_body_m.y))
        .ok_or("no right wing strip")?;
    let y_root = inner.force_point_body_m.y - 0.5 * inner.area_m2 / inner.chord_m;
    let z_wing = wing.iter().map(|s| s.control_point_body_m.z).sum::<f64>() / wing.len() as f64;
    let c0 = 2.0 * s_area / (b * (1.0 + lambda));
    let chord = |y: f64| c0 * (1.0 - (1.0 - lambda) * y.abs() / semi);
    let v = m.tas_mps;
    let mach = v / m.air.speed_of_sound_mps;
    let a = ic.wing_section_lift_slope_per_rad / (1.0 - mach * mach).sqrt() + ic.section_cd0;
    let n = 4000;
    let ys = |lo: f64, hi: f64| -> Vec<f64> {
        (0..=n)
            .map(|i| lo + (hi - lo) * i as f64 / n as f64)
            .collect()
    };
    let mut total = 0.0;
    for (lo, hi) in [(-semi, -y_root), (y_root, semi)] {
        let pts: Vec<DVec3> = ys(lo, hi)
            .iter()
            .map(|y| DVec3::new(0.0, *y, z_wing))
            .collect();
        let w = m.upwash_mps(dy_m, dz_m, &pts);
        let h = (hi - lo) / n as f64;
        let f = |y: f64| {
            let i = (((y - lo) / h).round() as usize).min(n);
            chord(y) * w[i] * y
        };
        total += simpson(&f, lo, hi, n);
    }
    Ok(-a / (v * s_area * b) * total)
}

pub fn checks() -> Vec<Check> {
    let g = Group::Interaction;
    let (mut right, mut left) = match (mapper(VortexSide::Right), mapper(VortexSide::Left)) {
        (Ok(r), Ok(l)) => (r, l),
        (Err(e), _) | (_, Err(e)) => {
            return vec![Check::holds(
                "wake_map.built",
                g,
                "the wake map's scenario trims and builds its pair",
                SCENARIO,
                "built",
                e,
                false,
            )];
        }
    };
    let b = right.params().span_m;
    let cl_r = right.at(0.0, 0.0).cl_roll;
    let cl_l = left.at(0.0, 0.0).cl_roll;
    let mut v = vec![
        Check::holds(
            "wake_map.sign_right_core",
            g,
            "wing centred on the right core: rolling moment coefficient",
            "wake-physics.md conventions: centred on the right vortex the follower rolls left",
            "Cl < 0",
            format!("Cl {cl_r:.4}"),
            cl_r < 0.0,
        ),
        Check::holds(
            "wake_map.sign_left_core",
            g,
            "wing centred on the left core: rolling moment coefficient",
            "wake-physics.md conventions: centred on the left vortex it rolls right",
            "Cl > 0",
            format!("Cl {cl_l:.4}"),
            cl_l > 0.0,
        ),
        Check::rel(
            "wake_map.mirror",
            g,
            "left-core Cl against minus the right-core Cl",
            "mirror symmetry of the airframe and the pair",
            -cl_l,
            cl_r,
            1e-9,
            "",
        ),
    ];
    for (id, dy, what) in [
        ("core", 0.0, "centred on the right core"),
        ("plus_b4", 0.25 * b, "c.g. b/4 right of the right core"),
        ("minus_b4", -0.25 * b, "c.g. b/4 left of the right core"),
    ] {
        let cf = match closed_form_cl(&mut right, dy, 0.0) {
            Ok(c) => c,
            Err(e) => {
                v.push(Check::holds(
                    &format!("wake_map.{id}_closed_form"),
                    g,
                    what,
                    SOURCE,
                    "a closed form",
                    e,
                    false,
                ));
                continue;
            }
        };
        let wing = right.wing_cl_roll_at(dy, 0.0);
        let total = right.at(dy, 0.0).cl_roll;
        v.push(
            Check::rel(
                &format!("wake_map.{id}_wing"),
                g,
                &format!("{what}: wing strips' rolling moment coefficient"),
                SOURCE,
                wing,
                cf,
                WING_TOL,
                "",
            )
            .with_note(WING_NOTE),
        );
        v.push(
            Check::rel(
                &format!("wake_map.{id}_total"),
                g,
                &format!("{what}: the map's rolling moment coefficient (wing, tails, fuselage)"),
                SOURCE,
                total,
                cf,
                TOTAL_TOL,
                "",
            )
            .with_note(TOTAL_NOTE),
        );
    }
    v
}

const WING_TOL: f64 = 0.15;
const TOTAL_TOL: f64 = 0.2;
const WING_NOTE: &str = "first order in w/V, no local stall, no dihedral: within a metre or two of the 1 m core the upwash reaches a quarter of the flight speed (about 14 deg), beyond the flapped sections' stall limit, and the strips' arctangent and stall limit cut the lift the linear form keeps; worst with the core on the wing (b/4 off, measured 13 % low)";
const TOTAL_NOTE: &str = "the wing tolerance plus the tails and fuselage, which the closed form leaves out (a few per cent of the wing's moment, docs/interaction.md)";
