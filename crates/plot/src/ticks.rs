//! Axis mapping, automatic ranges and tick placement/labelling (pure arithmetic, no drawing).

use crate::Scale;

/// Which "round" steps an axis prefers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StepFamily {
    /// 1, 2, 2.5, 5 x 10^k.
    Decimal,
    /// Angles in degrees: 1, 2, 5, 10, 15, 30, 45, 90, 180, 360 (phase plots read in 45/90 deg).
    Degrees,
}

/// One resolved axis: scale and the data values at both ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AxisMap {
    pub scale: Scale,
    pub lo: f64,
    pub hi: f64,
}

impl AxisMap {
    /// The value in the axis' linear working space (log10 on log axes); `None` if unplottable.
    pub fn t(scale: Scale, v: f64) -> Option<f64> {
        match scale {
            Scale::Linear => v.is_finite().then_some(v),
            Scale::Log10 => (v.is_finite() && v > 0.0).then(|| v.log10()),
        }
    }

    /// Fraction 0..1 of the way from `lo` to `hi` (outside for out-of-range values).
    pub fn frac(&self, v: f64) -> Option<f64> {
        let a = Self::t(self.scale, self.lo)?;
        let b = Self::t(self.scale, self.hi)?;
        // Halved so that ranges near f64::MAX do not overflow.
        let f = (Self::t(self.scale, v)? * 0.5 - a * 0.5) / (b * 0.5 - a * 0.5);
        f.is_finite().then_some(f)
    }
}

/// A tick on an axis.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Tick {
    pub value: f64,
    /// `None` for unlabelled minor ticks.
    pub label: Option<String>,
    pub major: bool,
}

/// The most ticks any axis generates; a guard against absurd user tick steps.
pub(crate) const MAX_TICKS: usize = 400;

/// Smallest round step >= `raw` in the family.
pub(crate) fn nice_step(raw: f64, family: StepFamily) -> f64 {
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    if family == StepFamily::Degrees && raw > 0.5 && raw <= 360.0 {
        const DEG: [f64; 10] = [1.0, 2.0, 5.0, 10.0, 15.0, 30.0, 45.0, 90.0, 180.0, 360.0];
        if let Some(s) = DEG.iter().copied().find(|s| *s >= raw * (1.0 - 1e-9)) {
            return s;
        }
    }
    let base = 10f64.powf(raw.log10().floor());
    let m = raw / base;
    let nm = if m <= 1.0 + 1e-9 {
        1.0
    } else if m <= 2.0 + 1e-9 {
        2.0
    } else if m <= 2.5 + 1e-9 {
        2.5
    } else if m <= 5.0 + 1e-9 {
        5.0
    } else {
        10.0
    };
    nm * base
}

/// Data extent to use when all data sit at one value: a symmetric pad that keeps the value
/// centred and visibly away from the frame.
pub(crate) fn widen_degenerate(lo: f64, hi: f64) -> (f64, f64) {
    if hi - lo > f64::EPSILON * lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE) * 16.0 {
        return (lo, hi);
    }
    let pad = if lo.abs() > 0.0 { lo.abs() * 0.1 } else { 1.0 };
    (lo - pad, hi + pad)
}

/// A linear axis range fitted to the data extent `lo..=hi`: `margin_frac` of the span added
/// on each side (a constant series is first padded around its value), so every point is
/// inside and the axis is no wider than the data need.
pub(crate) fn fit_linear(lo: f64, hi: f64, margin_frac: f64) -> (f64, f64) {
    let (lo, hi) = widen_degenerate(lo, hi);
    // Halved before the difference so that extents near f64::MAX do not overflow.
    let m = (hi * 0.5 - lo * 0.5) * 2.0 * margin_frac;
    let (a, b) = (lo - m, hi + m);
    if a.is_finite() && b.is_finite() && a < b {
        (a, b)
    } else {
        (lo, hi)
    }
}

/// A log axis range fitted to the positive extent `lo..=hi`: `margin_frac` of the span in
/// decades added on each side (a single value gets half a decade each way).
pub(crate) fn fit_log(lo: f64, hi: f64, margin_frac: f64) -> (f64, f64) {
    let (mut a, mut b) = (lo.log10(), hi.log10());
    if b - a <= 1e-9 || (b - a).is_nan() {
        a -= 0.5;
        b += 0.5;
    }
    let m = (b - a) * margin_frac;
    let (x, y) = (10f64.powf(a - m), 10f64.powf(b + m));
    if x.is_finite() && y.is_finite() && x > 0.0 && x < y {
        (x, y)
    } else {
        (lo, hi)
    }
}

/// Decimal places needed to print multiples of `step` exactly.
pub(crate) fn decimals_for(step: f64) -> usize {
    for d in 0..=12usize {
        let s = step * 10f64.powi(d as i32);
        if (s - s.round()).abs() < 1e-6 * s.abs().max(1.0) {
            return d;
        }
    }
    12
}

const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];

/// `10` followed by the exponent in superscript digits, e.g. `10⁻³`.
fn power_of_ten(exp: i32) -> String {
    let mut s = String::from("10");
    if exp < 0 {
        s.push('⁻');
    }
    for c in exp.unsigned_abs().to_string().chars() {
        let d = c.to_digit(10).unwrap_or(0) as usize;
        s.push(SUPERSCRIPT[d]);
    }
    s
}

/// Replace a leading ASCII hyphen with a typographic minus and drop the sign of zero.
fn tidy_sign(s: String) -> String {
    if let Some(rest) = s.strip_prefix('-') {
        if rest.chars().all(|c| c == '0' || c == '.') {
            return rest.to_string();
        }
        return format!("\u{2212}{rest}");
    }
    s
}

/// Label for a linear tick `v` on an axis ticked every `step` with largest magnitude `mag`.
pub(crate) fn format_linear(v: f64, step: f64, mag: f64) -> String {
    if mag >= 1e6 || step < 1e-5 {
        // Scientific with one exponent for the whole axis (that of its largest magnitude),
        // so mantissas line up and share their number of decimals.
        if v == 0.0 {
            return "0".to_string();
        }
        let exp = mag.log10().floor() as i32;
        let m = v / 10f64.powi(exp);
        let d = decimals_for(step / 10f64.powi(exp)).min(4);
        return tidy_sign(format!("{m:.d$}×{}", power_of_ten(exp)));
    }
    let d = decimals_for(step);
    tidy_sign(format!("{v:.d$}"))
}

/// Label for a value on a log axis.
pub(crate) fn format_log(v: f64) -> String {
    let exp = v.log10().round() as i32;
    let is_decade = (v / 10f64.powi(exp) - 1.0).abs() < 1e-9;
    if is_decade && !(-3..=4).contains(&exp) {
        return power_of_ten(exp);
    }
    if (1e-3..1e5).contains(&v) {
        let d = (-(v.log10().floor() as i32)).max(0) as usize;
        return format!("{v:.d$}");
    }
    let e = v.log10().floor() as i32;
    format!("{:.0}×{}", v / 10f64.powi(e), power_of_ten(e))
}

/// Ticks of a linear axis over `lo..=hi` every `step`.
pub(crate) fn linear_ticks(lo: f64, hi: f64, step: f64) -> Vec<Tick> {
    let k0 = (lo / step - 1e-9).ceil();
    let k1 = (hi / step + 1e-9).floor();
    if !(k0.is_finite() && k1.is_finite()) || k1 < k0 || k1 - k0 > MAX_TICKS as f64 {
        return Vec::new();
    }
    let mag = lo.abs().max(hi.abs());
    let n = (k1 - k0) as usize;
    (0..=n)
        .map(|i| {
            let v = (k0 + i as f64) * step;
            // Snap values that should be zero (e.g. -1e-17) to zero.
            let v = if v.abs() < step * 1e-9 { 0.0 } else { v };
            Tick {
                value: v,
                label: Some(format_linear(v, step, mag)),
                major: true,
            }
        })
        .collect()
}

/// Step for a linear axis `lo..hi` drawn `len_px` long with ticks at least `spacing_px` apart.
pub(crate) fn linear_step(
    lo: f64,
    hi: f64,
    len_px: f64,
    spacing_px: f64,
    family: StepFamily,
) -> f64 {
    let max_ticks = (len_px / spacing_px.max(1.0)).floor().clamp(1.0, 12.0);
    nice_step(hi / max_ticks - lo / max_ticks, family)
}

/// Ticks of a log axis over `lo..=hi` (both > 0): decades labelled (every `stride`-th when
/// crowded), minor 2..9 ticks unlabelled, except that short ranges also label 2 and 5.
pub(crate) fn log_ticks(lo: f64, hi: f64, max_labels: usize) -> Vec<Tick> {
    let (a, b) = (lo.log10(), hi.log10());
    if !(a.is_finite() && b.is_finite()) || b <= a {
        return Vec::new();
    }
    let d0 = (a - 1e-9).floor() as i64;
    let d1 = (b + 1e-9).ceil() as i64;
    let span = b - a;
    let decades_inside = ((b + 1e-9).floor() - (a - 1e-9).ceil() + 1.0).max(0.0) as usize;
    let stride = decades_inside.div_ceil(max_labels.max(1)).max(1);
    let inside = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);
    if d1 - d0 > MAX_TICKS as i64 / 9 {
        // Very many decades: labelled decades only, no minor ticks.
        return (d0..=d1)
            .filter(|d| d.rem_euclid(stride as i64) == 0)
            .map(|d| 10f64.powi(d as i32))
            .filter(|&v| v.is_finite() && v > 0.0 && inside(v))
            .map(|v| Tick {
                value: v,
                label: Some(format_log(v)),
                major: true,
            })
            .collect();
    }
    let label_25 = span < 1.6;
    let label_all_minor = decades_inside == 0 && span < 0.7;
    let mut ticks = Vec::new();
    for d in d0..=d1 {
        let decade = 10f64.powi(d as i32);
        for m in 1..=9u32 {
            let v = decade * f64::from(m);
            if !inside(v) {
                continue;
            }
            let labelled = if m == 1 {
                d.rem_euclid(stride as i64) == 0
            } else {
                label_all_minor || (label_25 && (m == 2 || m == 5))
            };
            ticks.push(Tick {
                value: v,
                label: labelled.then(|| format_log(v)),
                major: m == 1,
            });
        }
    }
    ticks
}

/// A resolved axis as a plotters coordinate: the range mapping and ticks chosen here (plotters'
/// own key points know neither degree steps nor log minor ticks), with plotters drawing the
/// axis, grid, tick marks and labels from them.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct AxisCoord {
    pub map: AxisMap,
    pub ticks: Vec<Tick>,
}

impl AxisCoord {
    /// The label of the tick at `v` (plotters hands back the key points given to it), or an
    /// empty string for an unlabelled one.
    pub fn label(&self, v: f64) -> String {
        self.ticks
            .iter()
            .find(|t| t.value == v)
            .and_then(|t| t.label.clone())
            .unwrap_or_default()
    }
}

impl plotters::coord::ranged1d::Ranged for AxisCoord {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    /// Pixel of `v` for plotters' inclusive pixel range `limit` (first to last pixel; reversed
    /// for y). The continuous position runs over the whole pixels, edge to edge, as
    /// [`crate::PanelFrame::to_pixel`] reports it.
    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let (a, b) = if limit.0 <= limit.1 {
            (f64::from(limit.0), f64::from(limit.1) + 1.0)
        } else {
            (f64::from(limit.0) + 1.0, f64::from(limit.1))
        };
        let Some(f) = self.map.frac(*v) else {
            return limit.0;
        };
        let p = (a + f * (b - a)).floor();
        let (lo, hi) = (limit.0.min(limit.1), limit.0.max(limit.1));
        if p.is_finite() {
            (p.clamp(f64::from(lo), f64::from(hi))) as i32
        } else {
            limit.0
        }
    }

    fn key_points<H: plotters::coord::ranged1d::KeyPointHint>(&self, hint: H) -> Vec<f64> {
        let bold_only = !hint.weight().allow_light_points();
        self.ticks
            .iter()
            .filter(|t| !bold_only || t.major || t.label.is_some())
            .map(|t| t.value)
            .collect()
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.map.lo..self.map.hi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_are_round() {
        assert_eq!(nice_step(0.13, StepFamily::Decimal), 0.2);
        assert_eq!(nice_step(2.2, StepFamily::Decimal), 2.5);
        assert_eq!(nice_step(3.0, StepFamily::Decimal), 5.0);
        assert_eq!(nice_step(7.0, StepFamily::Decimal), 10.0);
        assert_eq!(nice_step(40.0, StepFamily::Degrees), 45.0);
        assert_eq!(nice_step(20.0, StepFamily::Degrees), 30.0);
        assert_eq!(nice_step(1000.0, StepFamily::Degrees), 1000.0);
    }

    #[test]
    fn fitted_linear_range_adds_the_margin_and_no_more() {
        let (lo, hi) = fit_linear(0.3, 9.7, 0.05);
        assert!((lo - (0.3 - 0.47)).abs() < 1e-12 && (hi - (9.7 + 0.47)).abs() < 1e-12);
        // Constant data get a pad around the value, then the margin.
        let (lo, hi) = fit_linear(5.0, 5.0, 0.0);
        assert!(lo < 5.0 && hi > 5.0 && (lo + hi - 10.0).abs() < 1e-12);
        let (lo, hi) = fit_linear(0.0, 0.0, 0.0);
        assert!(lo <= -1.0 && hi >= 1.0);
        // Near f64::MAX the margin is dropped rather than overflowing.
        let (lo, hi) = fit_linear(-f64::MAX, f64::MAX, 0.05);
        assert_eq!((lo, hi), (-f64::MAX, f64::MAX));
    }

    #[test]
    fn fitted_log_range_adds_the_margin_in_decades() {
        let (lo, hi) = fit_log(0.1, 100.0, 0.1);
        assert!((lo.log10() + 1.3).abs() < 1e-12 && (hi.log10() - 2.3).abs() < 1e-12);
        let (lo, hi) = fit_log(10.0, 10.0, 0.0);
        assert!((lo.log10() - 0.5).abs() < 1e-12 && (hi.log10() - 1.5).abs() < 1e-12);
    }

    #[test]
    fn linear_tick_labels_use_the_step_decimals() {
        let t = linear_ticks(-0.5, 0.5, 0.25);
        let labels: Vec<_> = t.iter().filter_map(|t| t.label.clone()).collect();
        assert_eq!(
            labels,
            ["\u{2212}0.50", "\u{2212}0.25", "0.00", "0.25", "0.50"]
        );
        let t = linear_ticks(0.0, 30.0, 10.0);
        let labels: Vec<_> = t.iter().filter_map(|t| t.label.clone()).collect();
        assert_eq!(labels, ["0", "10", "20", "30"]);
    }

    #[test]
    fn tiny_steps_switch_to_scientific() {
        assert_eq!(format_linear(2e-6, 1e-6, 5e-6), "2×10⁻⁶");
        assert_eq!(format_linear(-3.0e7, 1e7, 5e7), "\u{2212}3×10⁷");
        // One exponent per axis: 2.5e6 on an axis reaching 1e7 reads 0.25×10⁷.
        assert_eq!(format_linear(2.5e6, 2.5e6, 1e7), "0.25×10⁷");
    }

    #[test]
    fn log_ticks_label_decades() {
        let t = log_ticks(0.01, 100.0, 10);
        let labels: Vec<_> = t.iter().filter_map(|t| t.label.clone()).collect();
        assert_eq!(labels, ["0.01", "0.1", "1", "10", "100"]);
        // 4 decades x 8 minor ticks plus 5 decades.
        assert_eq!(t.len(), 4 * 9 + 1);
        let t = log_ticks(1e-6, 1e6, 4);
        let labels: Vec<_> = t.iter().filter_map(|t| t.label.clone()).collect();
        assert_eq!(labels, ["10⁻⁴", "1", "10000"]);
        let t = log_ticks(1.0, 10.0, 10);
        let labels: Vec<_> = t.iter().filter_map(|t| t.label.clone()).collect();
        assert_eq!(labels, ["1", "2", "5", "10"]);
    }

    #[test]
    fn log_ticks_over_hundreds_of_decades_label_a_few() {
        let t = log_ticks(1e-300, 1e300, 4);
        assert!((2..=6).contains(&t.len()), "{}", t.len());
        assert!(t.iter().all(|t| t.label.is_some() && t.major));
    }

    #[test]
    fn ranges_near_f64_max_do_not_overflow() {
        let m = AxisMap {
            scale: Scale::Linear,
            lo: -1e308,
            hi: 1e308,
        };
        assert!((m.frac(0.0).unwrap_or(f64::NAN) - 0.5).abs() < 1e-12);
        let step = linear_step(-1e308, 1e308, 500.0, 50.0, StepFamily::Decimal);
        let t = linear_ticks(-1e308, 1e308, step);
        assert!(t.len() >= 3, "{}", t.len());
    }

    #[test]
    fn axis_map_fractions() {
        let m = AxisMap {
            scale: Scale::Log10,
            lo: 0.1,
            hi: 10.0,
        };
        assert!((m.frac(1.0).unwrap_or(f64::NAN) - 0.5).abs() < 1e-12);
        assert_eq!(m.frac(-1.0), None);
        let m = AxisMap {
            scale: Scale::Linear,
            lo: -2.0,
            hi: 2.0,
        };
        assert!((m.frac(1.0).unwrap_or(f64::NAN) - 0.75).abs() < 1e-12);
    }
}
