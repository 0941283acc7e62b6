//! Tangential-velocity profiles of a single straight vortex, `v(r) = Gamma/(2 pi) f(r)`.
//!
//! Internally every profile is evaluated as `g(r^2) = f(r)/r` (unit 1/m^2): the induced velocity
//! vector is then `Gamma/(2 pi) g(r^2) (e x d)` with `d` the radial offset vector. `g` is finite at
//! `r = 0` for every core model, so a point on the axis gets a zero velocity instead of `0/0`, and
//! the hot loop needs no square root except inside the linear truncation ramp.

use serde::{Deserialize, Serialize};

use crate::error::{ConfigError, positive};

/// `x` solving `exp(x) = 1 + 2x`: the Lamb-Oseen peak lies at `r^2 = x * r_c^2` (a mathematical
/// constant, the 1.25643 of Devenport et al. 1996).
pub const LAMB_OSEEN_PEAK_X: f64 = 1.256_431_208_626_17;

/// `1 - exp(-x)` at the Lamb-Oseen peak: `v_max = 0.71533 Gamma / (2 pi r_peak)`.
pub fn lamb_oseen_peak_factor() -> f64 {
    -(-LAMB_OSEEN_PEAK_X).exp_m1()
}

/// Beyond this value of `r^2/r_c^2`, `1 - exp(-x)` rounds to exactly 1.0 in f64 (exp(-37) < 2^-53),
/// so skipping the exponential there gives bit-identical results (the exact potential far field).
const EXP_SATURATION_X: f64 = 40.0;

/// Below this value of `r^2/r_c^2` the series of `(1 - exp(-x))/x` is used (its truncation error
/// `x^5/720` is below 2e-18 there); above it `1 - exp(-x)` loses at most `1e-16/x` relative, and
/// `exp` is several times cheaper than `exp_m1`.
const EXP_SERIES_X: f64 = 1e-3;

/// `exp(x)` for `x` in `[-EXP_SATURATION_X, 0]`, within 2 ulp of the library function.
///
/// The Lamb-Oseen and Gaussian cores need one exponential per vortex and sample point near a
/// core, and the strip model samples 65 points at every RK4 stage, so the library call was a
/// sixth of the in-wake step. Range reduction `x = n ln2 + r` with `|r| <= ln2/2` (`ln2` split
/// in two so `n ln2` is exact), `exp(r) - 1` by its Taylor polynomial of degree 13 (truncation
/// below 5e-18) in Estrin's scheme, and `2^n` built in the exponent bits. No table and no
/// branch, so a loop around it vectorizes; plain IEEE-754 `+ * -` and integer bit moves only (no
/// fused multiply-add), so every platform and vector width gives the same bits. Inputs below
/// the range are clamped to it (the cores saturate there: `1 - exp(-40)` is 1.0 in f64); NaN
/// propagates.
#[inline(always)]
pub fn exp_neg(x: f64) -> f64 {
    // fdlibm's split of ln 2: `n * LN2_HI` is exact for |n| < 2^11.
    const LN2_HI: f64 = 0.693_147_180_369_123_8;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    // 1.5 * 2^52: adding it rounds to the nearest integer, which lands in the low mantissa bits.
    const SHIFTER: f64 = 6_755_399_441_055_744.0;
    // 1/k! for k = 2..=13.
    const C: [f64; 12] = [
        1.0 / 2.0,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5_040.0,
        1.0 / 40_320.0,
        1.0 / 362_880.0,
        1.0 / 3_628_800.0,
        1.0 / 39_916_800.0,
        1.0 / 479_001_600.0,
        1.0 / 6_227_020_800.0,
    ];
    // Selects that keep a NaN (every comparison with it is false).
    let x = if x < -EXP_SATURATION_X {
        -EXP_SATURATION_X
    } else {
        x
    };
    let x = if x > 0.0 { 0.0 } else { x };
    let t = x * std::f64::consts::LOG2_E + SHIFTER;
    let n = t - SHIFTER;
    let r = (x - n * LN2_HI) - n * LN2_LO;
    let r2 = r * r;
    let r4 = r2 * r2;
    let b0 = (C[0] + C[1] * r) + (C[2] + C[3] * r) * r2;
    let b1 = (C[4] + C[5] * r) + (C[6] + C[7] * r) * r2;
    let b2 = (C[8] + C[9] * r) + (C[10] + C[11] * r) * r2;
    let q = (b0 + b1 * r4) + b2 * (r4 * r4);
    let p = r + r2 * q;
    // n in [-58, 0] sits in the low bits of t; 2^n has the biased exponent n + 1023.
    let biased = t
        .to_bits()
        .wrapping_sub(SHIFTER.to_bits())
        .wrapping_add(1023);
    (1.0 + p) * f64::from_bits(biased << 52)
}

/// The core model of one vortex (its radial shape; the strength is given separately).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum CoreModel {
    /// Seed 001 eq. 1: `v = Gamma/(2 pi r) (1 - exp(-r^2 / (4 eps tau)))`; the core grows with age.
    LambOseen {
        /// Eddy viscosity `eps` (seed 001: `0.0002 Gamma0`), m^2/s.
        eddy_viscosity_m2ps: f64,
        /// Vortex age `tau`, s.
        age_s: f64,
    },
    /// Seed 000 eq. 3: `f = r / (r_c^2 + r^2)`; peak at `r_c`.
    BurnhamHallock {
        /// Core radius `r_c` (radius of peak tangential speed), m.
        core_radius_m: f64,
    },
    /// Seed 000 eq. 2: `f = (1 - exp(-r^2/a^2)) / r`.
    Gaussian {
        /// Gaussian radius `a`, m (the peak lies at `1.1209 a`).
        core_radius_m: f64,
    },
    /// Solid-body rotation inside `a`, potential vortex outside.
    Rankine {
        /// Core radius `a`, m.
        core_radius_m: f64,
    },
}

impl CoreModel {
    /// Lamb-Oseen core with the seed 001 eddy viscosity `eps = ratio * Gamma0`.
    pub fn lamb_oseen(gamma0_m2ps: f64, eddy_viscosity_ratio: f64, age_s: f64) -> Self {
        Self::LambOseen {
            eddy_viscosity_m2ps: eddy_viscosity_ratio * gamma0_m2ps,
            age_s,
        }
    }

    /// Lamb-Oseen age that puts the velocity peak at `peak_radius_m`:
    /// `tau = r_peak^2 / (1.25643 * 4 eps)`.
    pub fn lamb_oseen_age_for_peak_radius_s(eddy_viscosity_m2ps: f64, peak_radius_m: f64) -> f64 {
        peak_radius_m * peak_radius_m / (LAMB_OSEEN_PEAK_X * 4.0 * eddy_viscosity_m2ps)
    }

    /// Radius of peak tangential speed of the untruncated model, m.
    pub fn peak_radius_m(&self) -> f64 {
        match *self {
            Self::LambOseen {
                eddy_viscosity_m2ps,
                age_s,
            } => (LAMB_OSEEN_PEAK_X * 4.0 * eddy_viscosity_m2ps * age_s).sqrt(),
            Self::BurnhamHallock { core_radius_m } | Self::Rankine { core_radius_m } => {
                core_radius_m
            }
            Self::Gaussian { core_radius_m } => core_radius_m * LAMB_OSEEN_PEAK_X.sqrt(),
        }
    }

    /// Check the parameters; `field` is the config key prefix used in the error.
    pub fn validate(&self, field: &str) -> Result<(), ConfigError> {
        match *self {
            Self::LambOseen {
                eddy_viscosity_m2ps,
                age_s,
            } => {
                positive(&format!("{field}.eddy_viscosity_m2ps"), eddy_viscosity_m2ps)?;
                positive(&format!("{field}.age_s"), age_s)
            }
            Self::BurnhamHallock { core_radius_m }
            | Self::Gaussian { core_radius_m }
            | Self::Rankine { core_radius_m } => {
                positive(&format!("{field}.core_radius_m"), core_radius_m)
            }
        }
    }
}

/// Seed 001 truncation: the model holds out to `model_radius_m`, then the tangential speed falls
/// linearly to zero at `zero_radius_m` (35 ft and 70 ft in the seed), so the pilot cannot sense
/// the vortex from afar and the far field is exactly zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Truncation {
    /// Radius up to which the core model holds, m (seed 001: 35 ft = 10.668 m).
    pub model_radius_m: f64,
    /// Radius at and beyond which the tangential speed is zero, m (seed 001: 70 ft = 21.336 m).
    pub zero_radius_m: f64,
}

impl Truncation {
    /// Check `0 < model_radius_m < zero_radius_m`.
    pub fn validate(&self, field: &str) -> Result<(), ConfigError> {
        positive(&format!("{field}.model_radius_m"), self.model_radius_m)?;
        positive(&format!("{field}.zero_radius_m"), self.zero_radius_m)?;
        if self.zero_radius_m <= self.model_radius_m {
            return Err(ConfigError::new(
                format!("{field}.zero_radius_m"),
                format!(
                    "a radius larger than model_radius_m = {}",
                    self.model_radius_m
                ),
                self.zero_radius_m,
            ));
        }
        Ok(())
    }
}

/// `k (1 - e^-x) / x` near the axis by its series (finite at `x = 0`).
#[inline(always)]
fn exp_series(k_m2: f64, x: f64) -> f64 {
    k_m2 * (1.0 - x * (0.5 - x * (1.0 / 6.0 - x * (1.0 / 24.0 - x / 120.0))))
}

/// Which regions of a profile a batch of points can reach (see `VortexProfile::band_for`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Band {
    /// Every point is beyond the zero radius: the vortex adds exactly nothing.
    Zero,
    /// No point is close enough for `1 - exp(-x)` to differ from 1.0 (exponential cores).
    NoExp,
    /// Anything.
    Full,
}

/// The untruncated shape family, for loops that dispatch once per batch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ShapeKernel {
    /// Lamb-Oseen and Gaussian: `(1 - exp(-k r^2)) / r^2`.
    Exp,
    /// `1 / (r_c^2 + r^2)`.
    BurnhamHallock,
    /// `1/a^2` inside, `1/r^2` outside.
    Rankine,
}

/// A ready-to-evaluate profile: core model plus optional truncation, with the constants of the
/// hot loop precomputed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VortexProfile {
    core: CoreModel,
    truncation: Option<Truncation>,
    /// 1/r_c^2 of the exponential models (LO: 1/(4 eps tau); Gaussian: 1/a^2), BH: r_c^2,
    /// Rankine: a^2.
    k_m2: f64,
    /// Truncation constants: model_r^2, zero_r^2, and `g`-scaled ramp slope.
    model_r2_m2: f64,
    zero_r2_m2: f64,
    zero_r_m: f64,
    /// `f(R1) / (R2 - R1)`: the ramp is `f_t(r) = ramp (R2 - r)`, so `g_t = ramp (R2 - r) / r`.
    ramp_per_m2: f64,
}

impl VortexProfile {
    /// Build a profile; returns an error naming the bad parameter.
    pub fn new(core: CoreModel, truncation: Option<Truncation>) -> Result<Self, ConfigError> {
        core.validate("core")?;
        if let Some(t) = truncation {
            t.validate("truncation")?;
        }
        Ok(Self::new_unchecked(core, truncation))
    }

    /// Build without validation (callers have validated the parameters).
    pub(crate) fn new_unchecked(core: CoreModel, truncation: Option<Truncation>) -> Self {
        let k_m2 = match core {
            CoreModel::LambOseen {
                eddy_viscosity_m2ps,
                age_s,
            } => 1.0 / (4.0 * eddy_viscosity_m2ps * age_s),
            CoreModel::Gaussian { core_radius_m } => 1.0 / (core_radius_m * core_radius_m),
            CoreModel::BurnhamHallock { core_radius_m } | CoreModel::Rankine { core_radius_m } => {
                core_radius_m * core_radius_m
            }
        };
        let mut p = Self {
            core,
            truncation,
            k_m2,
            model_r2_m2: f64::INFINITY,
            zero_r2_m2: f64::INFINITY,
            zero_r_m: f64::INFINITY,
            ramp_per_m2: 0.0,
        };
        if let Some(t) = truncation {
            let r1 = t.model_radius_m;
            let r2 = t.zero_radius_m;
            p.model_r2_m2 = r1 * r1;
            p.zero_r2_m2 = r2 * r2;
            p.zero_r_m = r2;
            // f(R1) = R1 g(R1^2)
            p.ramp_per_m2 = r1 * p.shape_untruncated(r1 * r1) / (r2 - r1);
        }
        p
    }

    /// The core model.
    pub fn core(&self) -> CoreModel {
        self.core
    }

    /// The truncation, if any.
    pub fn truncation(&self) -> Option<Truncation> {
        self.truncation
    }

    /// Radius beyond which the induced speed is exactly zero (infinite when untruncated), m.
    pub fn influence_radius_m(&self) -> f64 {
        self.truncation.map_or(f64::INFINITY, |t| t.zero_radius_m)
    }

    /// `f(r)/r` of the untruncated model as a function of `r^2`, 1/m^2.
    #[inline]
    fn shape_untruncated(&self, r2_m2: f64) -> f64 {
        self.untruncated(self.shape_kernel(), r2_m2)
    }

    /// The untruncated `g(r^2)` of shape family `kind` with this profile's constant. The
    /// exponential cores take the exact potential `1/r^2` where `1 - exp(-x)` rounds to 1, the
    /// series `k (1 - x/2 + x^2/6 - x^3/24 + x^4/120)` near the axis (finite at `r = 0`), and
    /// the inlined `exp_neg` in between. Branches, not selects: across a body most points are
    /// far enough from a core to skip the exponential, and a point stays in its region from one
    /// RK4 stage to the next, so the branches predict well.
    #[inline(always)]
    fn untruncated(&self, kind: ShapeKernel, r2_m2: f64) -> f64 {
        let k_m2 = self.k_m2;
        match kind {
            ShapeKernel::Exp => {
                let x = r2_m2 * k_m2;
                if x > EXP_SATURATION_X {
                    1.0 / r2_m2
                } else if x < EXP_SERIES_X {
                    exp_series(k_m2, x)
                } else {
                    (1.0 - exp_neg(-x)) / r2_m2
                }
            }
            ShapeKernel::BurnhamHallock => 1.0 / (k_m2 + r2_m2),
            ShapeKernel::Rankine => {
                if r2_m2 < k_m2 {
                    1.0 / k_m2
                } else {
                    1.0 / r2_m2
                }
            }
        }
    }

    /// The untruncated shape family, so batch loops can dispatch once per call, not per point.
    #[inline]
    pub(crate) fn shape_kernel(&self) -> ShapeKernel {
        match self.core {
            CoreModel::LambOseen { .. } | CoreModel::Gaussian { .. } => ShapeKernel::Exp,
            CoreModel::BurnhamHallock { .. } => ShapeKernel::BurnhamHallock,
            CoreModel::Rankine { .. } => ShapeKernel::Rankine,
        }
    }

    /// `shape_per_m2` for the shape family `kind` (from `shape_kernel()`): the one implementation
    /// behind the single-point and the batch queries, so both give the same bits.
    #[inline(always)]
    pub(crate) fn shape_of(&self, kind: ShapeKernel, r2_m2: f64) -> f64 {
        if r2_m2 <= self.model_r2_m2 {
            self.untruncated(kind, r2_m2)
        } else if r2_m2 < self.zero_r2_m2 {
            let r = r2_m2.sqrt();
            self.ramp_per_m2 * (self.zero_r_m - r) / r
        } else {
            0.0
        }
    }

    /// How much of the profile points at least `r_min_m` from the axis can need: the batch
    /// loop then skips the exponential (or the whole vortex) where it cannot change a bit.
    pub(crate) fn band_for(&self, r_min_m: f64) -> Band {
        // A micrometre of margin covers the rounding of the points' own distances.
        let r_min_m = r_min_m - 1e-6;
        if r_min_m >= self.zero_r_m {
            return Band::Zero;
        }
        if self.shape_kernel() == ShapeKernel::Exp && r_min_m > 0.0 {
            let r2 = r_min_m * r_min_m;
            // `1 - exp(-x)` is exactly 1.0 from x = 37.4 on, and beyond the model radius only
            // the ramp is used.
            if r2 * self.k_m2 >= EXP_SATURATION_X || r2 > self.model_r2_m2 {
                return Band::NoExp;
            }
        }
        Band::Full
    }

    /// Whether points up to `r_max_m` from the axis can lie beyond the model radius, where the
    /// truncation ramp (a square root) is needed.
    pub(crate) fn ramp_needed(&self, r_max_m: f64) -> bool {
        self.truncation.is_some() && r_max_m + 1e-6 > self.model_r2_m2.sqrt()
    }

    /// `om[i] = scale * g(r_i^2)` for the points `(y[i], z[i])` of a cross plane whose vortex
    /// axis is at `(yc, 0)`: the batch form of `shape_of`, bit for bit the same. Branch-free
    /// (every region is computed and the right one selected), so the loop vectorizes; `band`
    /// (from `band_for`) drops the regions no point can reach, and `Band::Zero` just zeroes `om`;
    /// `ramp` false (from `ramp_needed`) drops the truncation where every point is inside the
    /// model radius.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn scaled_shape_batch(
        &self,
        band: Band,
        ramp: bool,
        yc: f64,
        scale: f64,
        y: &[f64],
        z: &[f64],
        om: &mut [f64],
    ) {
        let kind = self.shape_kernel();
        let trunc = ramp && self.truncation.is_some();
        // One inlined copy of the loop per case, each with its case constant; only the
        // exponential cores have a band without the exponential.
        match (band, kind) {
            (Band::Zero, _) => om.fill(0.0),
            (Band::NoExp, ShapeKernel::Exp) => {
                self.shape_loop_trunc::<false>(trunc, ShapeKernel::Exp, yc, scale, y, z, om)
            }
            (_, ShapeKernel::Exp) => {
                self.shape_loop_trunc::<true>(trunc, ShapeKernel::Exp, yc, scale, y, z, om)
            }
            (_, ShapeKernel::BurnhamHallock) => self.shape_loop_trunc::<false>(
                trunc,
                ShapeKernel::BurnhamHallock,
                yc,
                scale,
                y,
                z,
                om,
            ),
            (_, ShapeKernel::Rankine) => {
                self.shape_loop_trunc::<false>(trunc, ShapeKernel::Rankine, yc, scale, y, z, om)
            }
        }
    }

    /// `shape_loop` with the truncation made a constant.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn shape_loop_trunc<const EXP: bool>(
        &self,
        trunc: bool,
        kind: ShapeKernel,
        yc: f64,
        scale: f64,
        y: &[f64],
        z: &[f64],
        om: &mut [f64],
    ) {
        if trunc {
            self.shape_loop::<EXP, true>(kind, yc, scale, y, z, om)
        } else {
            self.shape_loop::<EXP, false>(kind, yc, scale, y, z, om)
        }
    }

    /// The loop of `scaled_shape_batch`. Each region gives `g` as `num / den`, so one division
    /// serves all of them: the exponential cores `(1 - e^-x) / r^2` (`EXP` false: `1 / r^2`),
    /// Burnham-Hallock `1 / (r_c^2 + r^2)`, Rankine `1 / max(a^2, r^2)`, the truncation ramp
    /// `ramp (R2 - r) / r` and the zero field `0 / 1`; the series near the axis needs none.
    #[inline(always)]
    fn shape_loop<const EXP: bool, const TRUNC: bool>(
        &self,
        kind: ShapeKernel,
        yc: f64,
        scale: f64,
        y: &[f64],
        z: &[f64],
        om: &mut [f64],
    ) {
        let n = om.len();
        let (y, z) = (&y[..n], &z[..n]);
        let k_m2 = self.k_m2;
        let (r1_sq, r2_sq, r_zero, ramp) = (
            self.model_r2_m2,
            self.zero_r2_m2,
            self.zero_r_m,
            self.ramp_per_m2,
        );
        for i in 0..n {
            let dy = y[i] - yc;
            let r2_m2 = dy * dy + z[i] * z[i];
            let (num, den) = match kind {
                ShapeKernel::Exp => {
                    if EXP {
                        (1.0 - exp_neg(-(r2_m2 * k_m2)), r2_m2)
                    } else {
                        (1.0, r2_m2)
                    }
                }
                ShapeKernel::BurnhamHallock => (1.0, k_m2 + r2_m2),
                ShapeKernel::Rankine => (1.0, if r2_m2 < k_m2 { k_m2 } else { r2_m2 }),
            };
            let (num, den) = if TRUNC {
                let r = r2_m2.sqrt();
                let inside = r2_m2 <= r1_sq;
                let ramped = r2_m2 < r2_sq;
                (
                    if inside {
                        num
                    } else if ramped {
                        ramp * (r_zero - r)
                    } else {
                        0.0
                    },
                    if inside {
                        den
                    } else if ramped {
                        r
                    } else {
                        1.0
                    },
                )
            } else {
                (num, den)
            };
            let g = num / den;
            let g = if EXP && kind == ShapeKernel::Exp {
                let x = r2_m2 * k_m2;
                if x < EXP_SERIES_X {
                    exp_series(k_m2, x)
                } else {
                    g
                }
            } else {
                g
            };
            om[i] = scale * g;
        }
    }

    /// `g(r^2) = f(r)/r` including truncation, 1/m^2. Zero at and beyond the zero radius.
    #[inline]
    pub fn shape_per_m2(&self, r2_m2: f64) -> f64 {
        self.shape_of(self.shape_kernel(), r2_m2)
    }

    /// Tangential speed at radius `r_m` for circulation `gamma_m2ps`, m/s (sign follows Gamma).
    pub fn tangential_speed_mps(&self, gamma_m2ps: f64, r_m: f64) -> f64 {
        let r = r_m.abs();
        gamma_m2ps / std::f64::consts::TAU * r * self.shape_per_m2(r * r)
    }

    /// Radius of peak tangential speed of the untruncated model, m.
    pub fn peak_radius_m(&self) -> f64 {
        self.core.peak_radius_m()
    }

    /// Peak tangential speed for `gamma_m2ps` (evaluated at the model's peak radius), m/s.
    pub fn peak_speed_mps(&self, gamma_m2ps: f64) -> f64 {
        self.tangential_speed_mps(gamma_m2ps, self.peak_radius_m())
    }
}
