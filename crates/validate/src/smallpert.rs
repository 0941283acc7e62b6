//! An independent small-perturbation model of the aircraft: the classical dimensional stability
//! derivatives (Etkin & Reid, *Dynamics of Flight: Stability and Control*, 3rd ed., 1996,
//! ch. 4 and 6), computed by hand from the aircraft file's non-dimensional coefficients, mass,
//! inertia and a trim condition, assembled into the longitudinal and lateral A matrices of
//! Etkin & Reid's body-axis equations, and solved by a QR eigenvalue routine written here.
//!
//! It shares no code with `flight::linear` (which differentiates the nonlinear model
//! numerically and finds roots of the characteristic polynomial): agreement between the two
//! says the simulator's equations of motion, force model and linearization are what the
//! classical theory says they should be. Validation-only code; the simulator never calls it.

use flight::config::AircraftData;
use thiserror::Error;

#[derive(Debug, Error, PartialEq)]
pub enum SmallPertError {
    #[error("QR iteration did not converge (eigenvalue {index} of a {n}x{n} matrix)")]
    NoConvergence { index: usize, n: usize },
    #[error(
        "the trim angle of attack {alpha_deg:.2} deg is in the lift break (from {break_deg:.2} deg): the linear coefficient model does not hold"
    )]
    NonlinearLift { alpha_deg: f64, break_deg: f64 },
}

/// An eigenvalue, (real, imaginary), 1/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eigen {
    pub re: f64,
    pub im: f64,
}

impl Eigen {
    pub fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }
}

/// All eigenvalues of a real square matrix: Householder reduction to Hessenberg form, then
/// Francis double-shift QR steps with deflation (Golub & Van Loan, *Matrix Computations*,
/// alg. 7.4.2 and 7.5.1). Complex pairs come out together, the positive imaginary part first.
pub fn eigenvalues(a: &[Vec<f64>]) -> Result<Vec<Eigen>, SmallPertError> {
    let n = a.len();
    let mut h: Vec<Vec<f64>> = a.to_vec();
    hessenberg(&mut h);
    let mut out = Vec::with_capacity(n);
    let mut hi = n as isize - 1;
    let mut iter = 0;
    while hi >= 0 {
        let hu = hi as usize;
        // Start of the unreduced block that ends at hi.
        let mut l = hu;
        while l > 0 {
            let s = h[l - 1][l - 1].abs() + h[l][l].abs();
            let scale = if s == 0.0 { 1.0 } else { s };
            if h[l][l - 1].abs() <= f64::EPSILON * scale {
                h[l][l - 1] = 0.0;
                break;
            }
            l -= 1;
        }
        if l == hu {
            out.push(Eigen {
                re: h[hu][hu],
                im: 0.0,
            });
            hi -= 1;
            iter = 0;
            continue;
        }
        if l + 1 == hu {
            out.extend(eig2(h[l][l], h[l][hu], h[hu][l], h[hu][hu]));
            hi -= 2;
            iter = 0;
            continue;
        }
        iter += 1;
        if iter > 60 {
            return Err(SmallPertError::NoConvergence { index: hu, n });
        }
        francis_step(&mut h, l, hu, iter);
    }
    Ok(out)
}

/// Eigenvalues of [[a, b], [c, d]].
fn eig2(a: f64, b: f64, c: f64, d: f64) -> [Eigen; 2] {
    let mean = 0.5 * (a + d);
    let half = 0.5 * (a - d);
    let disc = half * half + b * c;
    if disc >= 0.0 {
        let r = disc.sqrt();
        // The larger root without cancellation, the other from the determinant.
        let big = if mean >= 0.0 { mean + r } else { mean - r };
        let det = a * d - b * c;
        let small = if big != 0.0 { det / big } else { 0.0 };
        [Eigen { re: big, im: 0.0 }, Eigen { re: small, im: 0.0 }]
    } else {
        let w = (-disc).sqrt();
        [Eigen { re: mean, im: w }, Eigen { re: mean, im: -w }]
    }
}

/// Reduce to upper Hessenberg form in place by Householder similarity transforms.
fn hessenberg(h: &mut [Vec<f64>]) {
    let n = h.len();
    for k in 0..n.saturating_sub(2) {
        let x: Vec<f64> = (k + 1..n).map(|i| h[i][k]).collect();
        if let Some((v, beta)) = reflector(&x) {
            apply_left(h, &v, beta, k + 1, 0, n - 1);
            apply_right(h, &v, beta, k + 1, 0, n - 1);
            for row in h.iter_mut().skip(k + 2) {
                row[k] = 0.0;
            }
        }
    }
}

/// Householder vector v and beta with (I - beta v v^T) x = (-+|x|, 0, ...); None for x = 0.
fn reflector(x: &[f64]) -> Option<(Vec<f64>, f64)> {
    let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    if norm == 0.0 {
        return None;
    }
    let alpha = if x[0] >= 0.0 { -norm } else { norm };
    let mut v = x.to_vec();
    v[0] -= alpha;
    let vv: f64 = v.iter().map(|e| e * e).sum();
    if vv == 0.0 {
        return None;
    }
    Some((v, 2.0 / vv))
}

/// Rows r0.. r0+len(v)-1 of h, columns c0..=c1, premultiplied by (I - beta v v^T).
// A column runs across several rows: an index reads plainer than zipped row iterators.
#[allow(clippy::needless_range_loop)]
fn apply_left(h: &mut [Vec<f64>], v: &[f64], beta: f64, r0: usize, c0: usize, c1: usize) {
    for j in c0..=c1 {
        let s: f64 = v.iter().enumerate().map(|(i, vi)| vi * h[r0 + i][j]).sum();
        for (i, vi) in v.iter().enumerate() {
            h[r0 + i][j] -= beta * vi * s;
        }
    }
}

/// Columns c0.. c0+len(v)-1 of h, rows r0..=r1, postmultiplied by (I - beta v v^T).
fn apply_right(h: &mut [Vec<f64>], v: &[f64], beta: f64, c0: usize, r0: usize, r1: usize) {
    for row in h.iter_mut().take(r1 + 1).skip(r0) {
        let s: f64 = v.iter().enumerate().map(|(j, vj)| row[c0 + j] * vj).sum();
        for (j, vj) in v.iter().enumerate() {
            row[c0 + j] -= beta * s * vj;
        }
    }
}

/// One implicit double-shift QR step on the unreduced block l..=hi (at least 3x3), shifts the
/// eigenvalues of its trailing 2x2 block (an exceptional shift every tenth step breaks cycles).
fn francis_step(h: &mut [Vec<f64>], l: usize, hi: usize, iter: usize) {
    let m = hi - 1;
    let (s, t) = if iter.is_multiple_of(10) {
        let ex = h[hi][m].abs() + h[m][m - 1].abs();
        (1.5 * ex, ex * ex)
    } else {
        (
            h[m][m] + h[hi][hi],
            h[m][m] * h[hi][hi] - h[m][hi] * h[hi][m],
        )
    };
    let mut x = h[l][l] * h[l][l] + h[l][l + 1] * h[l + 1][l] - s * h[l][l] + t;
    let mut y = h[l + 1][l] * (h[l][l] + h[l + 1][l + 1] - s);
    let mut z = h[l + 1][l] * h[l + 2][l + 1];
    for k in l..=hi - 2 {
        if let Some((v, beta)) = reflector(&[x, y, z]) {
            let c0 = if k > l { k - 1 } else { l };
            apply_left(h, &v, beta, k, c0, hi);
            apply_right(h, &v, beta, k, l, (k + 3).min(hi));
            if k > l {
                h[k + 1][k - 1] = 0.0;
                h[k + 2][k - 1] = 0.0;
            }
        }
        x = h[k + 1][k];
        y = h[k + 2][k];
        if k + 3 <= hi {
            z = h[k + 3][k];
        }
    }
    if let Some((v, beta)) = reflector(&[x, y]) {
        apply_left(h, &v, beta, hi - 1, hi - 2, hi);
        apply_right(h, &v, beta, hi - 1, l, hi);
        h[hi][hi - 2] = 0.0;
    }
}

/// Longitudinal dimensional derivatives, body axes: forces N per (m/s) or per (rad/s) or per
/// (m/s^2), moments N m per the same.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LonDerivatives {
    pub x_u: f64,
    pub x_w: f64,
    pub x_q: f64,
    pub z_u: f64,
    pub z_w: f64,
    pub z_q: f64,
    pub z_wdot: f64,
    pub m_u: f64,
    pub m_w: f64,
    pub m_q: f64,
    pub m_wdot: f64,
}

/// Lateral dimensional derivatives, body axes (v in m/s, p and r in rad/s, rudder in rad).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LatDerivatives {
    pub y_v: f64,
    pub y_p: f64,
    pub y_r: f64,
    pub l_v: f64,
    pub l_p: f64,
    pub l_r: f64,
    pub n_v: f64,
    pub n_p: f64,
    pub n_r: f64,
    pub y_dr: f64,
    pub l_dr: f64,
    pub n_dr: f64,
}

/// The reference flight condition in the axes of the derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    pub mass_kg: f64,
    pub ixx_kgm2: f64,
    pub iyy_kgm2: f64,
    pub izz_kgm2: f64,
    /// Product of inertia as tabulated: the tensor carries -Ixz off the diagonal, so
    /// Ix p' - Ixz r' = L and Iz r' - Ixz p' = N.
    pub ixz_kgm2: f64,
    /// Reference velocity components along body x and z, m/s.
    pub u0_mps: f64,
    pub w0_mps: f64,
    /// Pitch attitude of the reference x axis, rad.
    pub theta0_rad: f64,
    pub g_mps2: f64,
}

/// A yaw damper: rudder = gain (r - r_lowpass) + ay_gain a_y, r_lowpass' = (r - r_lowpass)/tau,
/// a_y the lateral specific force at the c.g. (which itself depends on the rudder).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct YawDamper {
    /// Rudder per yaw rate, rad per rad/s (the sign the aircraft file uses).
    pub gain: f64,
    pub washout_tau_s: f64,
    /// Rudder per lateral specific force, rad per m/s^2.
    pub ay_gain: f64,
}

/// Longitudinal A matrix, states (u, w, q, theta): Etkin & Reid eq. (4.9,18) in general body
/// axes, with the w-dot derivatives (X_wdot taken as zero).
pub fn lon_matrix(d: &LonDerivatives, r: &Reference) -> Vec<Vec<f64>> {
    let m = r.mass_kg;
    let g = r.g_mps2;
    let (st, ct) = r.theta0_rad.sin_cos();
    let mz = m - d.z_wdot;
    let wdot = [
        d.z_u / mz,
        d.z_w / mz,
        (d.z_q + m * r.u0_mps) / mz,
        -m * g * st / mz,
    ];
    let iy = r.iyy_kgm2;
    vec![
        vec![d.x_u / m, d.x_w / m, d.x_q / m - r.w0_mps, -g * ct],
        wdot.to_vec(),
        vec![
            (d.m_u + d.m_wdot * wdot[0]) / iy,
            (d.m_w + d.m_wdot * wdot[1]) / iy,
            (d.m_q + d.m_wdot * wdot[2]) / iy,
            d.m_wdot * wdot[3] / iy,
        ],
        vec![0.0, 0.0, 1.0, 0.0],
    ]
}

/// Lateral A matrix, states (v, p, r, phi[, r_lowpass]): Etkin & Reid eq. (4.9,19) in general
/// body axes, phi' = p + r tan(theta0); the yaw damper adds its filter state.
pub fn lat_matrix(d: &LatDerivatives, r: &Reference, yd: Option<YawDamper>) -> Vec<Vec<f64>> {
    let m = r.mass_kg;
    let (ix, iz, ixz) = (r.ixx_kgm2, r.izz_kgm2, r.ixz_kgm2);
    let det = ix * iz - ixz * ixz;
    // [p'; r'] = inv([[Ix, -Ixz], [-Ixz, Iz]]) [L; N]
    let pr = |l: f64, n: f64| ((iz * l + ixz * n) / det, (ixz * l + ix * n) / det);
    let (pv, rv) = pr(d.l_v, d.n_v);
    let (pp, rp) = pr(d.l_p, d.n_p);
    let (p_r, r_r) = pr(d.l_r, d.n_r);
    let (p_dr, r_dr) = pr(d.l_dr, d.n_dr);
    let g_ct = r.g_mps2 * r.theta0_rad.cos();
    let tan_t = r.theta0_rad.tan();
    let mut a = vec![
        vec![d.y_v / m, d.y_p / m + r.w0_mps, d.y_r / m - r.u0_mps, g_ct],
        vec![pv, pp, p_r, 0.0],
        vec![rv, rp, r_r, 0.0],
        vec![0.0, 1.0, tan_t, 0.0],
    ];
    if let Some(y) = yd {
        // rudder = K (r - x) + K_a (Y_v v + Y_p p + Y_r r + Y_dr rudder)/m, solved for the
        // rudder: each state's column gains its rudder coefficient times the rudder column.
        let den = 1.0 - y.ay_gain * d.y_dr / m;
        let per_state = [
            y.ay_gain * d.y_v / (m * den),
            y.ay_gain * d.y_p / (m * den),
            (y.gain + y.ay_gain * d.y_r / m) / den,
            0.0,
        ];
        let col = [d.y_dr / m, p_dr, r_dr, 0.0];
        for (row, c) in a.iter_mut().zip(col) {
            for (j, k) in per_state.iter().enumerate() {
                row[j] += k * c;
            }
            row.push(-y.gain / den * c);
        }
        let mut last = vec![0.0; 5];
        last[2] = 1.0 / y.washout_tau_s;
        last[4] = -1.0 / y.washout_tau_s;
        a.push(last);
    }
    a
}

/// A trim condition, as the simulator's trim found it (the model checks that it balances).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimPoint {
    pub density_kgpm3: f64,
    pub tas_mps: f64,
    pub alpha_rad: f64,
    pub theta_rad: f64,
    pub stabilizer_rad: f64,
    pub elevator_rad: f64,
    pub flaps_deg: f64,
    pub gear_down: bool,
    pub yaw_damper_on: bool,
}

/// Non-dimensional coefficients and their derivatives at a trim point, from the aircraft file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    pub cl: f64,
    pub cd: f64,
    pub cm: f64,
    pub cl_alpha: f64,
    pub cd_alpha: f64,
    pub cl_qhat: f64,
    pub cd_qhat: f64,
    pub cm_alpha: f64,
    pub cm_qhat: f64,
    pub cy_beta: f64,
    pub cy_rhat: f64,
    pub cl_roll_beta: f64,
    pub cl_roll_phat: f64,
    pub cl_roll_rhat: f64,
    pub cn_beta: f64,
    pub cn_phat: f64,
    pub cn_rhat: f64,
    pub cy_dr: f64,
    pub cl_roll_dr: f64,
    pub cn_dr: f64,
}

/// The coefficients of the aircraft file's linear model (STENGEL's terms with flap and gear
/// increments) at a trim point, written out again from the file's definitions.
pub fn coefficients(data: &AircraftData, t: &TrimPoint) -> Result<Coefficients, SmallPertError> {
    let a = &data.aero;
    let f = &a.flaps;
    let ff = t.flaps_deg / f.reference_deg;
    let gear = if t.gear_down { 1.0 } else { 0.0 };
    let cl0 = a.cl0 + ff * f.cl0 + gear * a.gear_down.cl0;
    let cla = a.cl_alpha_per_rad + ff * f.cl_alpha_per_rad;
    // Where the rounding into CLmax starts: below it the lift is linear in alpha.
    let cl_max = a.stall.cl_max_clean + ff * a.stall.cl_max_flaps_increment;
    let alpha_break = (cl_max - cl0) / cla - a.stall.break_width_deg.to_radians();
    if t.alpha_rad >= alpha_break {
        return Err(SmallPertError::NonlinearLift {
            alpha_deg: t.alpha_rad.to_degrees(),
            break_deg: alpha_break.to_degrees(),
        });
    }
    let cl = cl0
        + cla * t.alpha_rad
        + (a.cl_de_per_rad + ff * f.cl_de_per_rad) * t.elevator_rad
        + (a.cl_ds_per_rad + ff * f.cl_ds_per_rad) * t.stabilizer_rad;
    let k = a.cd_k + ff * f.cd_k;
    let cd = a.cd0 + ff * f.cd0 + gear * a.gear_down.cd0 + k * cl * cl;
    // The T-tail pitch-up table: its value and slope at the trim angle (zero well below stall).
    let alpha_deg = t.alpha_rad.to_degrees();
    let tab = &a.stall.cm_pitchup_table_deg;
    let h_deg = 1e-3;
    let pitchup = tab.eval(alpha_deg);
    let pitchup_slope_per_rad =
        (tab.eval(alpha_deg + h_deg) - tab.eval(alpha_deg - h_deg)) / (2.0 * h_deg).to_radians();
    let cm = a.cm0
        + ff * f.cm0
        + gear * a.gear_down.cm0
        + (a.cm_alpha_per_rad + ff * f.cm_alpha_per_rad) * t.alpha_rad
        + (a.cm_de_per_rad + ff * f.cm_de_per_rad) * t.elevator_rad
        + (a.cm_ds_per_rad + ff * f.cm_ds_per_rad) * t.stabilizer_rad
        + pitchup;
    Ok(Coefficients {
        cl,
        cd,
        cm,
        cl_alpha: cla,
        cd_alpha: 2.0 * k * cl * cla,
        cl_qhat: a.cl_qhat,
        cd_qhat: 2.0 * k * cl * a.cl_qhat,
        cm_alpha: a.cm_alpha_per_rad + ff * f.cm_alpha_per_rad + pitchup_slope_per_rad,
        cm_qhat: a.cm_qhat,
        cy_beta: a.cy_beta_per_rad + ff * f.cy_beta_per_rad,
        cy_rhat: a.cy_rhat,
        cl_roll_beta: a.cl_roll_beta_per_rad + ff * f.cl_roll_beta_per_rad,
        cl_roll_phat: a.cl_roll_phat,
        cl_roll_rhat: a.cl_roll_rhat_per_cl * cl,
        cn_beta: a.cn_beta_per_rad + ff * f.cn_beta_per_rad,
        cn_phat: a.cn_phat_per_cl * cl,
        cn_rhat: a.cn_rhat0 + a.cn_rhat_per_cl2 * cl * cl,
        cy_dr: a.cy_dr_per_rad + ff * f.cy_dr_per_rad,
        cl_roll_dr: a.cl_roll_dr_per_rad + ff * f.cl_roll_dr_per_rad,
        cn_dr: a.cn_dr_per_rad + ff * f.cn_dr_per_rad,
    })
}

/// Reference geometry in SI: wing area, span, chord.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    pub wing_area_m2: f64,
    pub span_m: f64,
    pub chord_m: f64,
}

/// Longitudinal derivatives in body axes at angle of attack alpha: lift and drag rotated into
/// body x and z, aerodynamic loads scaling with V^2 (no Mach terms, thrust independent of
/// speed, q and alpha-dot lumped into Cm_q as the aircraft file does, so no w-dot terms).
/// At alpha = 0 these are Etkin & Reid's Table 4.4 stability-axis forms.
pub fn lon_derivatives(
    c: &Coefficients,
    g: &Geometry,
    rho: f64,
    v: f64,
    alpha: f64,
) -> LonDerivatives {
    let qs = 0.5 * rho * v * v * g.wing_area_m2;
    let (sa, ca) = alpha.sin_cos();
    // Body-axis force coefficients and their alpha and q-hat slopes.
    let cx = c.cl * sa - c.cd * ca;
    let cz = -c.cl * ca - c.cd * sa;
    let cx_a = c.cl_alpha * sa + c.cl * ca - c.cd_alpha * ca + c.cd * sa;
    let cz_a = -c.cl_alpha * ca + c.cl * sa - c.cd_alpha * sa - c.cd * ca;
    let cx_q = c.cl_qhat * sa - c.cd_qhat * ca;
    let cz_q = -c.cl_qhat * ca - c.cd_qhat * sa;
    // d/du = cos(alpha) d/dV - sin(alpha)/V d/dalpha; d/dw = sin(alpha) d/dV + cos(alpha)/V d/dalpha.
    let dv = rho * v * g.wing_area_m2; // d(qbar S)/dV
    let qhat = g.chord_m / (2.0 * v);
    LonDerivatives {
        x_u: dv * cx * ca - qs * cx_a * sa / v,
        x_w: dv * cx * sa + qs * cx_a * ca / v,
        x_q: qs * cx_q * qhat,
        z_u: dv * cz * ca - qs * cz_a * sa / v,
        z_w: dv * cz * sa + qs * cz_a * ca / v,
        z_q: qs * cz_q * qhat,
        z_wdot: 0.0,
        m_u: dv * g.chord_m * c.cm * ca - qs * g.chord_m * c.cm_alpha * sa / v,
        m_w: dv * g.chord_m * c.cm * sa + qs * g.chord_m * c.cm_alpha * ca / v,
        m_q: qs * g.chord_m * c.cm_qhat * qhat,
        m_wdot: 0.0,
    }
}

/// Lateral derivatives in body axes (beta = v/V; the drag turns with the velocity, so a sideslip
/// also gives -D v/V of side force; p-hat and r-hat on the span).
pub fn lat_derivatives(c: &Coefficients, g: &Geometry, rho: f64, v: f64) -> LatDerivatives {
    let qs = 0.5 * rho * v * v * g.wing_area_m2;
    let qsb = qs * g.span_m;
    let hat = g.span_m / (2.0 * v);
    LatDerivatives {
        y_v: qs * (c.cy_beta - c.cd) / v,
        y_p: 0.0,
        y_r: qs * c.cy_rhat * hat,
        l_v: qsb * c.cl_roll_beta / v,
        l_p: qsb * c.cl_roll_phat * hat,
        l_r: qsb * c.cl_roll_rhat * hat,
        n_v: qsb * c.cn_beta / v,
        n_p: qsb * c.cn_phat * hat,
        n_r: qsb * c.cn_rhat * hat,
        y_dr: qs * c.cy_dr,
        l_dr: qsb * c.cl_roll_dr,
        n_dr: qsb * c.cn_dr,
    }
}

/// The aircraft file's numbers in SI (the conversions written out here, not taken from
/// `flight::params`).
pub fn geometry_and_reference(data: &AircraftData, t: &TrimPoint) -> (Geometry, Reference) {
    const FT: f64 = 0.3048;
    const LBF: f64 = 4.448_221_615_260_5;
    const SLUGFT2: f64 = 14.593_902_937_206_4 * FT * FT;
    const G: f64 = 9.806_65;
    let geo = Geometry {
        wing_area_m2: data.geometry.wing_area_ft2 * FT * FT,
        span_m: data.geometry.span_ft * FT,
        chord_m: data.geometry.mac_ft * FT,
    };
    let m = &data.mass;
    let r = Reference {
        mass_kg: m.weight_lbf * LBF / G,
        ixx_kgm2: m.ixx_slugft2 * SLUGFT2,
        iyy_kgm2: m.iyy_slugft2 * SLUGFT2,
        izz_kgm2: m.izz_slugft2 * SLUGFT2,
        ixz_kgm2: m.ixz_slugft2 * SLUGFT2,
        u0_mps: t.tas_mps * t.alpha_rad.cos(),
        w0_mps: t.tas_mps * t.alpha_rad.sin(),
        theta0_rad: t.theta_rad,
        g_mps2: G,
    };
    (geo, r)
}

/// Both A matrices of the aircraft at a trim point.
pub struct Model {
    pub coefficients: Coefficients,
    pub lon: LonDerivatives,
    pub lat: LatDerivatives,
    pub reference: Reference,
    pub a_lon: Vec<Vec<f64>>,
    pub a_lat: Vec<Vec<f64>>,
}

/// `ay_feed`: whether the yaw damper's lateral-acceleration term is modelled (the simulated
/// aircraft has it, one tick late; `flight::linear` holds a_y at zero and leaves it out).
pub fn build(data: &AircraftData, t: &TrimPoint, ay_feed: bool) -> Result<Model, SmallPertError> {
    let c = coefficients(data, t)?;
    let (geo, r) = geometry_and_reference(data, t);
    let lon = lon_derivatives(&c, &geo, t.density_kgpm3, t.tas_mps, t.alpha_rad);
    let lat = lat_derivatives(&c, &geo, t.density_kgpm3, t.tas_mps);
    let k = &data.controls;
    let yd = t.yaw_damper_on.then_some(YawDamper {
        // deg of rudder per deg/s is also rad per rad/s.
        gain: k.yaw_damper_gain_deg_per_dps,
        washout_tau_s: k.yaw_damper_washout_tau_s,
        ay_gain: if ay_feed {
            k.yaw_damper_lateral_accel_gain_deg_per_g.to_radians() / r.g_mps2
        } else {
            0.0
        },
    });
    Ok(Model {
        coefficients: c,
        a_lon: lon_matrix(&lon, &r),
        a_lat: lat_matrix(&lat, &r, yd),
        lon,
        lat,
        reference: r,
    })
}

/// The classical modes, named from the eigenvalues' pattern.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Modes {
    pub short_period: Eigen,
    pub phugoid: Eigen,
    pub dutch_roll: Eigen,
    pub roll: Eigen,
    pub spiral: Eigen,
}

/// Name the modes: two longitudinal pairs (the faster is the short period); one lateral pair
/// (Dutch roll), the fastest real root (roll subsidence) and the slowest (spiral). None when
/// the roots do not fall into that pattern.
pub fn classify(lon: &[Eigen], lat: &[Eigen]) -> Option<Modes> {
    let mut lon_osc: Vec<Eigen> = lon.iter().copied().filter(|e| e.im > 0.0).collect();
    if lon_osc.len() != 2 {
        return None;
    }
    lon_osc.sort_by(|a, b| b.abs().total_cmp(&a.abs()));
    let dutch_roll = lat.iter().copied().find(|e| e.im > 0.0)?;
    let mut reals: Vec<Eigen> = lat.iter().copied().filter(|e| e.im == 0.0).collect();
    if reals.len() < 2 {
        return None;
    }
    reals.sort_by(|a, b| b.abs().total_cmp(&a.abs()));
    Some(Modes {
        short_period: lon_osc[0],
        phugoid: lon_osc[1],
        dutch_roll,
        roll: reals[0],
        spiral: reals[reals.len() - 1],
    })
}

/// Period of an oscillatory root, s.
pub fn period_s(e: Eigen) -> f64 {
    2.0 * std::f64::consts::PI / e.im.abs()
}

/// Damping ratio of an oscillatory root.
pub fn damping_ratio(e: Eigen) -> f64 {
    -e.re / e.abs()
}

/// Time to half amplitude (stable) or to double (unstable) of a root, s.
pub fn time_to_half_or_double_s(e: Eigen) -> f64 {
    std::f64::consts::LN_2 / e.re.abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn has(roots: &[Eigen], re: f64, im: f64, rel: f64) -> bool {
        roots.iter().any(|e| {
            (e.re - re).abs() <= rel * re.abs().max(1e-12)
                && (e.im - im).abs() <= rel * im.abs().max(1e-12)
        })
    }

    #[test]
    fn qr_finds_the_eigenvalues_of_a_similarity_transformed_block_matrix() {
        // B = diag([[-1, 2], [-2, -1]], -3, 0.5, [[0.1, 5], [-0.2, 0.1]]): eigenvalues
        // -1 +- 2i, -3, 0.5, 0.1 +- 1i. A = T B T^-1 with T = I + N, N strictly upper
        // triangular (T^-1 = I - N + N^2 - ...), so A is full and its eigenvalues are B's.
        let n = 6;
        let mut b = vec![vec![0.0; n]; n];
        b[0][0] = -1.0;
        b[0][1] = 2.0;
        b[1][0] = -2.0;
        b[1][1] = -1.0;
        b[2][2] = -3.0;
        b[3][3] = 0.5;
        b[4][4] = 0.1;
        b[4][5] = 5.0;
        b[5][4] = -0.2;
        b[5][5] = 0.1;
        let mut nn = vec![vec![0.0; n]; n];
        for (i, row) in nn.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate().skip(i + 1) {
                *e = 0.3 + 0.1 * (i + 2 * j) as f64;
            }
        }
        let mul = |x: &Vec<Vec<f64>>, y: &Vec<Vec<f64>>| -> Vec<Vec<f64>> {
            (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| (0..n).map(|k| x[i][k] * y[k][j]).sum())
                        .collect()
                })
                .collect()
        };
        let eye: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
            .collect();
        let t: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..n).map(|j| eye[i][j] + nn[i][j]).collect())
            .collect();
        // T^-1 = sum_k (-N)^k, finite because N is nilpotent.
        let mut tinv = eye.clone();
        let mut pow = eye.clone();
        for k in 1..n {
            pow = mul(&pow, &nn);
            let sign = if k % 2 == 1 { -1.0 } else { 1.0 };
            for i in 0..n {
                for j in 0..n {
                    tinv[i][j] += sign * pow[i][j];
                }
            }
        }
        let a = mul(&mul(&t, &b), &tinv);
        let e = eigenvalues(&a).unwrap();
        assert_eq!(e.len(), 6);
        for (re, im) in [
            (-1.0, 2.0),
            (-1.0, -2.0),
            (-3.0, 0.0),
            (0.5, 0.0),
            (0.1, 1.0),
            (0.1, -1.0),
        ] {
            assert!(has(&e, re, im, 1e-8), "{re} {im}i not in {e:?}");
        }
    }

    /// The reference condition of Etkin & Reid's 747 examples (40,000 ft, M 0.8, their ch. 6).
    fn boeing_747_cruise() -> Reference {
        let g = 9.81;
        Reference {
            mass_kg: 2.83176e6 / g,
            ixx_kgm2: 0.247e8,
            iyy_kgm2: 0.449e8,
            izz_kgm2: 0.673e8,
            ixz_kgm2: -0.212e7,
            u0_mps: 235.9,
            w0_mps: 0.0,
            theta0_rad: 0.0,
            g_mps2: g,
        }
    }

    /// Etkin & Reid (1996), ch. 6: the Boeing 747 at 40,000 ft, M 0.8 (u0 = 235.9 m/s, W =
    /// 2.83176e6 N, Iy = 0.449e8 kg m^2), dimensional derivatives of their Table 6.1. The book's
    /// roots: short period -0.3719 +- 0.8875i, phugoid -0.003289 +- 0.06723i (1/s).
    #[test]
    fn boeing_747_longitudinal_roots_match_etkin_and_reid() {
        let r = boeing_747_cruise();
        let d = LonDerivatives {
            x_u: -1.982e3,
            x_w: 4.025e3,
            x_q: 0.0,
            z_u: -2.595e4,
            z_w: -9.030e4,
            z_q: -4.524e5,
            z_wdot: 1.909e3,
            m_u: 1.593e4,
            m_w: -1.563e5,
            m_q: -1.521e7,
            m_wdot: -1.702e4,
        };
        let a = lon_matrix(&d, &r);
        // The book's A matrix (its eq. 6.2,1, in ft and s): A[0][0] -0.006868, A[1][1] -0.3151,
        // A[2][2] -0.4285, A[1][2] 773.98 ft/s.
        assert!((a[0][0] + 0.006868).abs() < 5e-6, "{}", a[0][0]);
        assert!((a[1][1] + 0.3151).abs() < 5e-4, "{}", a[1][1]);
        assert!((a[2][2] + 0.4285).abs() < 5e-4, "{}", a[2][2]);
        assert!((a[1][2] / 0.3048 - 773.98).abs() < 0.5, "{}", a[1][2]);
        let e = eigenvalues(&a).unwrap();
        // The table's derivatives are rounded to four figures: 0.2 % on the roots.
        assert!(has(&e, -0.3719, 0.8875, 2e-3), "{e:?}");
        assert!(has(&e, -0.003289, 0.06723, 2e-3), "{e:?}");
    }

    /// Etkin & Reid (1996), ch. 6: the same 747, lateral dimensional derivatives (stability
    /// axes, Ix 0.247e8, Iz 0.673e8, Izx -0.212e7 kg m^2). The book's roots: roll -0.5633,
    /// spiral -0.00730, Dutch roll -0.03313 +- 0.9470i.
    #[test]
    fn boeing_747_lateral_roots_match_etkin_and_reid() {
        let r = boeing_747_cruise();
        let d = LatDerivatives {
            y_v: -1.610e4,
            y_p: 0.0,
            y_r: 0.0,
            l_v: -3.062e5,
            l_p: -1.076e7,
            l_r: 9.925e6,
            n_v: 2.131e5,
            n_p: -1.330e6,
            n_r: -8.934e6,
            ..Default::default()
        };
        let e = eigenvalues(&lat_matrix(&d, &r, None)).unwrap();
        assert!(has(&e, -0.5633, 0.0, 2e-3), "{e:?}");
        assert!(has(&e, -0.03313, 0.9470, 5e-3), "{e:?}");
        // The spiral root is a small difference of large terms: 1 % for four-figure data.
        assert!(has(&e, -0.00730, 0.0, 1e-2), "{e:?}");
    }

    fn learjet() -> AircraftData {
        toml::from_str(include_str!("../../../config/aircraft/learjet23.toml")).unwrap()
    }

    fn approach_point(alpha_deg: f64) -> TrimPoint {
        TrimPoint {
            density_kgpm3: 1.19,
            tas_mps: 62.0,
            alpha_rad: alpha_deg.to_radians(),
            theta_rad: (alpha_deg - 3.0).to_radians(),
            stabilizer_rad: -0.06,
            elevator_rad: 0.0,
            flaps_deg: 40.0,
            gear_down: true,
            yaw_damper_on: false,
        }
    }

    #[test]
    fn at_zero_alpha_the_derivatives_are_etkin_and_reids_stability_axis_forms() {
        // Table 4.4 (constant thrust, no Mach or alpha-dot terms): X_u = -rho V S CD,
        // X_w = qbar S (CL - CD_alpha)/V, Z_u = -rho V S CL, Z_w = -qbar S (CL_alpha + CD)/V,
        // Z_q = -qbar S c CL_q/(2V), M_u = rho V S c Cm, M_w = qbar S c Cm_alpha/V,
        // M_q = qbar S c^2 Cm_q/(2V).
        let data = learjet();
        let t = approach_point(0.0);
        let c = coefficients(&data, &t).unwrap();
        let (geo, _) = geometry_and_reference(&data, &t);
        let (rho, v, s, cbar) = (t.density_kgpm3, t.tas_mps, geo.wing_area_m2, geo.chord_m);
        let qs = 0.5 * rho * v * v * s;
        let d = lon_derivatives(&c, &geo, rho, v, 0.0);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
        assert!(close(d.x_u, -rho * v * s * c.cd));
        assert!(close(d.x_w, qs * (c.cl - c.cd_alpha) / v));
        assert!(close(d.z_u, -rho * v * s * c.cl));
        assert!(close(d.z_w, -qs * (c.cl_alpha + c.cd) / v));
        assert!(close(d.z_q, -qs * cbar * c.cl_qhat / (2.0 * v)));
        assert!(close(d.m_u, rho * v * s * cbar * c.cm));
        assert!(close(d.m_w, qs * cbar * c.cm_alpha / v));
        assert!(close(d.m_q, qs * cbar * cbar * c.cm_qhat / (2.0 * v)));
    }

    #[test]
    fn body_axis_roots_do_not_depend_on_the_angle_between_body_and_velocity() {
        // The same flight condition in body axes (alpha 5 deg) and in stability axes (alpha 0,
        // coefficients unchanged, theta0 = gamma): a change of axes is a similarity transform
        // of the longitudinal state, so the roots agree to rounding.
        let data = learjet();
        let t = approach_point(5.0);
        let c = coefficients(&data, &t).unwrap();
        let (geo, r_body) = geometry_and_reference(&data, &t);
        let body = lon_matrix(
            &lon_derivatives(&c, &geo, t.density_kgpm3, t.tas_mps, t.alpha_rad),
            &r_body,
        );
        let r_stab = Reference {
            u0_mps: t.tas_mps,
            w0_mps: 0.0,
            theta0_rad: t.theta_rad - t.alpha_rad,
            ..r_body
        };
        let stab = lon_matrix(
            &lon_derivatives(&c, &geo, t.density_kgpm3, t.tas_mps, 0.0),
            &r_stab,
        );
        let eb = eigenvalues(&body).unwrap();
        for e in eigenvalues(&stab).unwrap() {
            assert!(has(&eb, e.re, e.im, 1e-9), "{e:?} not in {eb:?}");
        }
    }

    #[test]
    fn phugoid_approaches_its_closed_form() {
        // Lanchester's phugoid (Etkin & Reid sec. 6.3): wn = sqrt(2) g/V, zeta = CD/(sqrt(2) CL)
        // at constant thrust, from u' = X_u u - g theta, theta' = -Z_u u/u0. Holding the short
        // period quasi-static (q' = 0, M_u = 0 at Cm = 0: w = -(M_q/M_w) q) turns u0 into
        // U = u0 - Z_w M_q/M_w in the frequency: wn^2 = -g Z_u/(m U). The damping stays
        // Lanchester's to within 0.01.
        // The clean aircraft in level flight, coefficients at alpha 4 deg, stability axes.
        let data = learjet();
        let mut t = approach_point(4.0);
        t.flaps_deg = 0.0;
        t.gear_down = false;
        t.theta_rad = 0.0;
        let mut c = coefficients(&data, &t).unwrap();
        // Trimmed: lift equals weight at this speed, no aerodynamic pitching moment.
        c.cm = 0.0;
        let (geo, mut r) = geometry_and_reference(&data, &t);
        t.tas_mps =
            (2.0 * r.mass_kg * r.g_mps2 / (t.density_kgpm3 * geo.wing_area_m2 * c.cl)).sqrt();
        r.u0_mps = t.tas_mps;
        r.w0_mps = 0.0;
        r.theta0_rad = 0.0;
        let d = lon_derivatives(&c, &geo, t.density_kgpm3, t.tas_mps, 0.0);
        let e = eigenvalues(&lon_matrix(&d, &r)).unwrap();
        let ph = e
            .iter()
            .copied()
            .filter(|e| e.im > 0.0)
            .min_by(|a, b| a.abs().total_cmp(&b.abs()))
            .unwrap();
        let (m, g, u0) = (r.mass_kg, r.g_mps2, r.u0_mps);
        // Lanchester's own numbers from the derivatives: Z_u = -2 W/u0 makes them equal.
        let lanchester_wn = std::f64::consts::SQRT_2 * g / u0;
        assert!((-g * d.z_u / (m * u0)).sqrt() / lanchester_wn - 1.0 < 1e-12);
        let a = d.m_q / d.m_w;
        let u_eff = u0 - d.z_w * a / m;
        let wn = (-g * d.z_u / (m * u_eff)).sqrt();
        let zeta = c.cd / (std::f64::consts::SQRT_2 * c.cl);
        assert!(
            (ph.abs() / wn - 1.0).abs() < 0.02,
            "wn {} vs {wn}",
            ph.abs()
        );
        assert!(
            (damping_ratio(ph) - zeta).abs() < 0.01,
            "zeta {} vs {zeta}",
            damping_ratio(ph)
        );
        // Lanchester alone is 10 % fast here: the pitch damping's share of U is that large.
        assert!(lanchester_wn > wn && lanchester_wn / wn < 1.2);
    }

    #[test]
    fn the_lift_break_is_refused() {
        let data = learjet();
        assert!(matches!(
            coefficients(&data, &approach_point(12.0)),
            Err(SmallPertError::NonlinearLift { .. })
        ));
    }
}
