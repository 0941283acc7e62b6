//! The analysis draws the boundary the data imply.

mod common;

use campaign::RunPlan;
use campaign::analysis::{AnalysisRun, Point, analyze, fit_boundary};
use campaign::config::{FT_M, FlightRules};
use campaign::hazard::{HazardClass, Outcome};
use campaign::matrix::Encounter;
use campaign::metrics::Metrics;
use campaign::runner::RunResult;
use wake::VortexSide;
use wake::turbulence::TurbulenceLevel;

/// The boundary behind the synthetic pilots: 10 deg at 200 ft, 28 deg at 500 ft.
fn truth(h_ft: f64) -> f64 {
    10.0 + 0.06 * (h_ft - 200.0)
}

fn grid() -> Vec<Point> {
    let mut v = Vec::new();
    for k in 0..=6 {
        let h = 200.0 + 50.0 * k as f64;
        for j in 1..=30 {
            let bank = 2.0 * j as f64;
            v.push(Point {
                h_ft: h,
                value: bank,
                hazardous: bank > truth(h),
            });
        }
    }
    v
}

#[test]
fn the_fit_lies_between_the_true_boundary_and_the_next_hazardous_run() {
    let pts = grid();
    let f = fit_boundary(&pts, 200.0, 500.0).unwrap();
    for p in &pts {
        let b = f.at(p.h_ft);
        // Between the truth and the smallest hazardous bank flown at that altitude (2 deg steps).
        assert!(
            b >= truth(p.h_ft) - 1e-9 && b <= truth(p.h_ft) + 2.0 + 1e-9,
            "{} ft: fit {b}, truth {}",
            p.h_ft,
            truth(p.h_ft)
        );
        if p.hazardous {
            assert!(
                p.value >= b - 1e-9,
                "hazardous run below the boundary: {p:?} (boundary {b})"
            );
        } else {
            assert!(p.value <= b + 1e-9, "{p:?}");
        }
    }
    assert!(
        (f.at_lo - 10.0).abs() <= 2.0 && (f.at_hi() - 28.0).abs() <= 2.0,
        "{f:?}"
    );
    assert_eq!(f.nonhazardous_below, f.nonhazardous);
    assert!(!f.level_only);
}

#[test]
fn the_fit_is_the_lower_hull_at_the_mean_altitude() {
    // Hazardous runs at (200, 10), (350, 30), (500, 25): the mean altitude is 350 ft, where the
    // hull edge from (200, 10) to (500, 25) passes below (350, 30): the boundary is that edge.
    let p = |h, v, hz| Point {
        h_ft: h,
        value: v,
        hazardous: hz,
    };
    let pts = [
        p(200.0, 10.0, true),
        p(350.0, 30.0, true),
        p(500.0, 25.0, true),
        p(300.0, 5.0, false),
        p(450.0, 40.0, false),
    ];
    let f = fit_boundary(&pts, 200.0, 500.0).unwrap();
    assert!(
        (f.at_lo - 10.0).abs() < 1e-12 && (f.slope_per_ft - 0.05).abs() < 1e-12,
        "{f:?}"
    );
    assert_eq!(
        (f.hazardous, f.nonhazardous, f.nonhazardous_below),
        (3, 2, 1)
    );
    // A hazardous run at a smaller upset lowers it; one above changes nothing.
    let mut more = pts.to_vec();
    more.push(p(350.0, 35.0, true));
    assert_eq!(
        fit_boundary(&more, 200.0, 500.0).unwrap().at(350.0),
        f.at(350.0)
    );
    more.push(p(350.0, 12.0, true));
    assert!(fit_boundary(&more, 200.0, 500.0).unwrap().at(350.0) <= 12.0 + 1e-12);
    // Outside the altitude range nothing counts; no hazardous run, no boundary.
    assert!(fit_boundary(&[p(100.0, 1.0, true), p(300.0, 5.0, false)], 200.0, 500.0).is_none());
    // All hazardous runs at one altitude: a level line through the smallest.
    let f = fit_boundary(&[p(300.0, 20.0, true), p(300.0, 15.0, true)], 200.0, 500.0).unwrap();
    assert!(f.level_only && f.at(200.0) == 15.0 && f.at(500.0) == 15.0);
}

fn run(
    i: u64,
    h_ft: f64,
    bank: f64,
    hazardous: bool,
    rules: FlightRules,
    gamma: f64,
    psi: f64,
) -> AnalysisRun {
    let plan = RunPlan {
        index: i,
        seed: i,
        encounter: Some(Encounter {
            gamma0_m2ps: gamma,
            psi_wv_deg: psi,
            theta_wv_deg: -10.0,
            vortex: VortexSide::Left,
        }),
        nominal_height_ft: h_ft,
        turbulence: TurbulenceLevel::None,
        rules,
        replicate: 0,
        lead_time_s: 10.0,
    };
    let metrics = Metrics {
        encounter_h_m: Some(h_ft * FT_M),
        vortex_met: true,
        max_bank_deg: Some(bank),
        max_roll_rate_dps: Some(2.0 * bank),
        max_wake_roll_accel_dps2: Some(4.0 * bank),
        roll_control_ratio: Some(bank / 20.0),
        alt_loss_m: Some(1.0),
        min_h_m: Some(h_ft * FT_M - 10.0),
        time_to_wings_level_s: Some(bank / 10.0),
    };
    let hazard = if hazardous {
        HazardClass::Hazardous
    } else {
        HazardClass::Nonhazardous
    };
    AnalysisRun {
        source: "pilot S".into(),
        result: RunResult {
            plan,
            metrics,
            outcome: Outcome::Continued,
            hazard,
            duration_s: 20.0,
        },
        rated: true,
    }
}

#[test]
fn a_synthetic_rated_set_gives_its_boundary_and_the_figures() {
    let mut runs = Vec::new();
    let mut i = 0;
    for p in grid() {
        // Two strengths and two entry angles, so the constant-angle and constant-strength
        // figures have several groups.
        let (gamma, psi) =
            [(92.9, 10.0), (139.4, 10.0), (92.9, -7.0), (185.8, 10.0)][i as usize % 4];
        runs.push(run(
            i,
            p.h_ft,
            p.value,
            p.hazardous,
            FlightRules::Vfr,
            gamma,
            psi,
        ));
        i += 1;
        // IFR pilots: hazardous above half the VFR boundary.
        runs.push(run(
            i,
            p.h_ft,
            p.value,
            p.value > 0.5 * truth(p.h_ft),
            FlightRules::Ifr,
            gamma,
            psi,
        ));
        i += 1;
    }
    let report = analyze(&runs, None, &[]).unwrap();
    let vfr = report
        .boundaries
        .iter()
        .find(|b| b.rated && b.rules == FlightRules::Vfr)
        .unwrap()
        .fit
        .unwrap();
    let ifr = report
        .boundaries
        .iter()
        .find(|b| b.rated && b.rules == FlightRules::Ifr)
        .unwrap()
        .fit
        .unwrap();
    for h in [200.0, 350.0, 500.0] {
        assert!(
            vfr.at(h) >= truth(h) - 1e-9 && vfr.at(h) <= truth(h) + 2.0,
            "VFR at {h}: {}",
            vfr.at(h)
        );
        assert!(
            ifr.at(h) >= 0.5 * truth(h) - 1e-9 && ifr.at(h) <= 0.5 * truth(h) + 2.0,
            "IFR at {h}: {}",
            ifr.at(h)
        );
    }
    let names: Vec<&str> = report.figures.iter().map(|f| f.name.as_str()).collect();
    for n in [
        "fig07_bank_vfr.png",
        "fig08a_bank_constant_angle_vfr.png",
        "fig08b_bank_constant_strength_vfr.png",
        "fig09_roll_rate_vfr.png",
        "fig10_roll_accel_vfr.png",
        "fig11a_bank_vs_accel_constant_strength.png",
        "fig11b_bank_vs_accel_constant_angle.png",
        "fig12_roll_accel_constant_angle_vfr.png",
        "fig13_bank_ifr.png",
    ] {
        assert!(names.contains(&n), "{n} missing from {names:?}");
    }
    for f in &report.figures {
        assert!(f.png.starts_with(b"\x89PNG"), "{}", f.name);
        assert!(report.markdown.contains(&format!("]({})", f.name)));
    }
    assert!(
        report.markdown.contains("VFR rated runs: max bank"),
        "{}",
        report.markdown
    );
    // The printed boundary names its numbers.
    let line = report
        .boundaries
        .iter()
        .find(|b| b.rated && b.rules == FlightRules::Vfr)
        .unwrap()
        .describe();
    assert!(
        line.contains(&format!("{:.1} deg at 200 ft", vfr.at_lo)),
        "{line}"
    );
}

#[test]
fn analysis_needs_encounter_runs() {
    assert!(analyze(&[], None, &[]).is_err());
}

/// Unmanned runs: classified by the shipped criteria, reported with their sources, their metrics
/// drawn against height with the seed's boundary, and no boundary fitted to them.
#[test]
fn unmanned_runs_are_reported_against_the_named_criteria_with_their_sources() {
    let campaign = campaign::config::CampaignConfig::from_toml(
        include_str!("../../../config/campaigns/table5.toml"),
        "config/campaigns/table5.toml",
    )
    .unwrap();
    let assessment =
        campaign::HazardAssessment::new(&campaign.hazard_criteria, &campaign.hazard_boundary);
    let mut runs = Vec::new();
    let mut i = 0;
    for h in [150.0, 250.0, 350.0, 450.0] {
        for bank in [10.0, 30.0, 50.0] {
            for rules in [FlightRules::Vfr, FlightRules::Ifr] {
                let mut r = run(i, h, bank, false, rules, 139.4, 10.0);
                r.rated = false;
                r.source = "pilot model".into();
                r.result.hazard = assessment.classify(r.result.outcome, &r.result.metrics);
                runs.push(r);
                i += 1;
            }
        }
    }
    // A planned encounter whose vortex was never felt: counted apart, in no figure or table.
    let mut not_met = run(i, 300.0, 0.0, false, FlightRules::Vfr, 139.4, 10.0);
    not_met.rated = false;
    not_met.result.metrics = Metrics {
        vortex_met: false,
        max_bank_deg: None,
        max_roll_rate_dps: None,
        max_wake_roll_accel_dps2: None,
        roll_control_ratio: None,
        alt_loss_m: None,
        time_to_wings_level_s: None,
        ..not_met.result.metrics
    };
    not_met.result.hazard = HazardClass::VortexNotMet;
    runs.push(not_met);
    // The crafted metrics give roll control ratio bank / 20: 50 deg is hazardous (bank 45, ratio
    // 1), 30 deg is hazardous by the ratio alone (1.5), 10 deg at any height is not, even at 150 ft
    // where seed 001's boundary calls every encounter hazardous.
    for r in &runs[..runs.len() - 1] {
        let bank = r.result.metrics.max_bank_deg.unwrap();
        assert_eq!(
            r.result.hazard == HazardClass::Hazardous,
            bank > 20.0,
            "{bank} deg at {} ft",
            r.h_ft()
        );
    }
    let report = analyze(&runs, Some(&assessment), &[]).unwrap();
    assert!(
        report.boundaries.iter().all(|b| b.rated),
        "a boundary was fitted to unmanned runs"
    );
    let md = &report.markdown;
    for c in &campaign.hazard_criteria.criteria {
        assert!(
            md.contains(&c.source),
            "source of {} missing:\n{md}",
            c.name
        );
        assert!(md.contains(&c.rule()), "rule of {} missing", c.name);
    }
    assert!(md.contains(&campaign.hazard_criteria.outcomes_source));
    assert!(md.contains("ICAO Doc 10011"));
    assert!(md.contains("1 planned encounters whose vortex was never felt"));
    assert!(md.contains("cannot be disoriented"), "{md}");
    assert!(md.contains("not a finding"), "{md}");
    let names: Vec<&str> = report.figures.iter().map(|f| f.name.as_str()).collect();
    for stem in [
        "unmanned_max_bank",
        "unmanned_max_roll_rate",
        "unmanned_roll_control_ratio",
        "unmanned_alt_loss",
        "unmanned_min_height",
    ] {
        for r in ["vfr", "ifr"] {
            let n = format!("{stem}_{r}.png");
            assert!(names.contains(&n.as_str()), "{n} missing from {names:?}");
        }
    }
}
