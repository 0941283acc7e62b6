//! Phase unwrapping: a measured or computed phase comes in (-180, 180] deg; drawn as given it
//! jumps by 360 deg wherever the true phase crosses +-180, which reads as a discontinuity of
//! the system rather than of the angle's representation.

/// The phase `phase_deg` made continuous: wherever two successive finite samples differ by
/// more than 180 deg, the later ones are shifted by the multiple of 360 deg that brings the
/// step within +-180 deg. The first finite sample keeps its value; NaN/infinite samples are
/// kept as they are and skipped (the next finite one is compared with the last finite one).
///
/// Correct when the true phase changes by less than 180 deg between samples (sample densely
/// enough in frequency).
pub fn unwrap_phase_deg(phase_deg: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(phase_deg.len());
    let mut last: Option<f64> = None;
    let mut shift = 0.0;
    for &v in phase_deg {
        if !v.is_finite() {
            out.push(v);
            continue;
        }
        let mut u = v + shift;
        if let Some(prev) = last {
            let k = ((prev - u) / 360.0).round();
            if k != 0.0 {
                shift += 360.0 * k;
                u += 360.0 * k;
            }
        }
        out.push(u);
        last = Some(u);
    }
    out
}

/// `phase_deg` shifted by the whole turns that bring its first finite sample nearest
/// `reference_deg` (a measured response onto the branch of the analytic line it follows).
pub(crate) fn align_to(phase_deg: &[f64], reference_deg: f64) -> Vec<f64> {
    let Some(first) = phase_deg.iter().copied().find(|v| v.is_finite()) else {
        return phase_deg.to_vec();
    };
    if !reference_deg.is_finite() {
        return phase_deg.to_vec();
    }
    let k = ((reference_deg - first) / 360.0).round();
    phase_deg.iter().map(|v| v + 360.0 * k).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Wraps into (-180, 180] as atan2 does.
    fn wrap(deg: f64) -> f64 {
        let r = deg.to_radians();
        r.sin().atan2(r.cos()).to_degrees()
    }

    #[test]
    fn a_first_order_lag_reaches_minus_90_without_a_jump() {
        // 1 / (s + 1): phase -atan(w), sampled over four decades.
        let w: Vec<f64> = (0..=80)
            .map(|i| 10f64.powf(-2.0 + i as f64 / 20.0))
            .collect();
        let wrapped: Vec<f64> = w.iter().map(|w| wrap(-w.atan().to_degrees())).collect();
        let u = unwrap_phase_deg(&wrapped);
        for (w, u) in w.iter().zip(&u) {
            assert!((u + w.atan().to_degrees()).abs() < 1e-9, "w {w}: {u}");
        }
        assert!(u.windows(2).all(|p| p[1] <= p[0] && p[0] - p[1] < 10.0));
        let end = *u.last().unwrap_or(&0.0);
        assert!(end > -90.0 && end < -89.0, "{end}");
    }

    #[test]
    fn a_delay_continues_past_minus_180() {
        // e^{-sT}: phase -w T, wrapped at every half turn; unwrapped it is the straight line.
        let t_s = 0.2;
        let w: Vec<f64> = (0..=400).map(|i| 0.25 * i as f64).collect();
        let wrapped: Vec<f64> = w.iter().map(|w| wrap(-(w * t_s).to_degrees())).collect();
        assert!(
            wrapped
                .iter()
                .all(|v| *v > -180.0 - 1e-9 && *v <= 180.0 + 1e-9)
        );
        let u = unwrap_phase_deg(&wrapped);
        for (w, u) in w.iter().zip(&u) {
            assert!((u + (w * t_s).to_degrees()).abs() < 1e-6, "w {w}: {u}");
        }
        assert!(*u.last().unwrap_or(&0.0) < -1000.0);
    }

    #[test]
    fn missing_samples_are_kept_and_skipped() {
        let u = unwrap_phase_deg(&[170.0, f64::NAN, -170.0, -150.0]);
        assert_eq!(u[0], 170.0);
        assert!(u[1].is_nan());
        assert!((u[2] - 190.0).abs() < 1e-12 && (u[3] - 210.0).abs() < 1e-12);
        assert!(unwrap_phase_deg(&[]).is_empty());
    }

    #[test]
    fn alignment_moves_whole_turns_only() {
        let a = align_to(&[-350.0, -340.0], 5.0);
        assert!((a[0] - 10.0).abs() < 1e-12 && (a[1] - 20.0).abs() < 1e-12);
        assert_eq!(align_to(&[f64::NAN], 0.0).len(), 1);
    }
}
