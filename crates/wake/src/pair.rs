//! A pair of straight counter-rotating vortices in the runway-fixed NED frame.
//!
//! Sign convention (the project's): seen from behind, looking along the axis direction (the
//! generator's flight direction), the generator's RIGHT vortex turns counter-clockwise: downwash
//! on its inboard side, upwash outboard; between the cores the flow goes down.

use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

use crate::error::{
    ConfigError, WakeError, check_finite, check_finite_vec, non_negative, positive,
};
use crate::profile::{CoreModel, Truncation, VortexProfile};
use crate::transport::{CrossState, Evolution, integrate};

/// Sub-step cap of `step`: 10^7 RK4 steps of 0.05 s cover 5.8 days of wake life.
const MAX_STEP_SUBSTEPS: u32 = 10_000_000;

/// Which vortex of the pair: the generator's left or right one, seen from behind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VortexSide {
    /// The generator's left (port) vortex: turns clockwise seen from behind.
    Left,
    /// The generator's right (starboard) vortex: turns counter-clockwise seen from behind.
    #[default]
    Right,
}

impl VortexSide {
    /// +1 for the right core (at `+b/2` along the wake frame's right axis), -1 for the left.
    pub fn lateral_sign(self) -> f64 {
        match self {
            Self::Left => -1.0,
            Self::Right => 1.0,
        }
    }
}

/// Orthonormal wake frame: `axis` (the generator's flight direction), `right` (horizontal, to the
/// generator's right) and `down = axis x right`; like the generator's body axes with wings level.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WakeFrame {
    /// Unit vector along the vortex axes, NED.
    pub axis_ned: DVec3,
    /// Unit horizontal vector from the left to the right core, NED.
    pub right_ned: DVec3,
    /// Unit vector completing the right-handed frame (down-ish), NED.
    pub down_ned: DVec3,
}

impl WakeFrame {
    /// Frame with the given axis heading (from north, towards east) and elevation (up positive).
    pub fn from_heading_elevation(heading_rad: f64, elevation_rad: f64) -> Self {
        let (sc, cc) = heading_rad.sin_cos();
        let (sg, cg) = elevation_rad.sin_cos();
        Self {
            axis_ned: DVec3::new(cg * cc, cg * sc, -sg),
            right_ned: DVec3::new(-sc, cc, 0.0),
            down_ned: DVec3::new(sg * cc, sg * sc, cg),
        }
    }

    /// Frame from an axis direction (need not be unit); errors for a (near) vertical axis, where
    /// "right" is undefined.
    pub fn from_axis(axis_ned: DVec3) -> Result<Self, WakeError> {
        check_finite_vec("axis_ned", axis_ned)?;
        let horiz = axis_ned.x.hypot(axis_ned.y);
        if horiz <= 1e-9 * axis_ned.length() || horiz == 0.0 {
            return Err(WakeError::Input {
                what: "axis_ned",
                expected: "a non-vertical, non-zero direction",
                got: format!("{axis_ned}"),
            });
        }
        let heading = axis_ned.y.atan2(axis_ned.x);
        let elevation = (-axis_ned.z).atan2(horiz);
        Ok(Self::from_heading_elevation(heading, elevation))
    }

    /// Express an NED vector in wake axes `(along axis, right, down)`.
    pub fn wake_from_ned(&self, v_ned: DVec3) -> DVec3 {
        DVec3::new(
            v_ned.dot(self.axis_ned),
            v_ned.dot(self.right_ned),
            v_ned.dot(self.down_ned),
        )
    }

    /// Express a wake-axes vector in NED.
    pub fn ned_from_wake(&self, v_wake: DVec3) -> DVec3 {
        self.axis_ned * v_wake.x + self.right_ned * v_wake.y + self.down_ned * v_wake.z
    }
}

/// The physical description of a pair, independent of where it is placed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairSpec {
    /// Circulation at generation (the decay reference), m^2/s; the right vortex turns
    /// counter-clockwise seen from behind for a positive value.
    pub gamma0_m2ps: f64,
    /// Distance between the core axes at t = 0, m.
    pub spacing_m: f64,
    /// Core model of both vortices.
    pub core: CoreModel,
    /// Optional seed 001 truncation.
    pub truncation: Option<Truncation>,
    /// Time evolution options.
    pub evolution: Evolution,
    /// Wake age at t = 0 (the decay clock), s.
    pub initial_age_s: f64,
}

impl PairSpec {
    /// Check every value.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("gamma0_m2ps", self.gamma0_m2ps)?;
        positive("spacing_m", self.spacing_m)?;
        self.core.validate("core")?;
        if let Some(t) = self.truncation {
            t.validate("truncation")?;
        }
        self.evolution.validate("evolution")?;
        non_negative("initial_age_s", self.initial_age_s)
    }
}

/// Anything that induces air velocity at points of the runway frame (the same shape as
/// `flight::wind::WindField`, so an adapter between the two is one line per method).
pub trait WindField {
    /// Fill `out[i]` with the induced air velocity at `points_ned_m[i]` (NED, m/s). Entries of
    /// `out` beyond `points_ned_m.len()` are set to zero; extra points are ignored.
    fn wind_ned_mps(&self, points_ned_m: &[DVec3], out: &mut [DVec3]);

    /// False when the field is exactly zero everywhere within `radius_m` of `center_ned_m`, so a
    /// body of that radius can skip its per-point work.
    fn reaches(&self, center_ned_m: DVec3, radius_m: f64) -> bool {
        let _ = (center_ned_m, radius_m);
        true
    }
}

/// A pair of straight vortices with a placement, a strength and (optionally) a time evolution.
#[derive(Debug, Clone, PartialEq)]
pub struct VortexPair {
    spec: PairSpec,
    /// Midpoint between the core axes, NED, m. It is also the reference station for the height
    /// used by ground effect.
    centre_ned_m: DVec3,
    frame: WakeFrame,
    half_spacing_m: f64,
    gamma_m2ps: f64,
    age_s: f64,
    elapsed_s: f64,
    profile: VortexProfile,
    /// Gamma / (2 pi), cached for the hot loop.
    gamma_over_tau: f64,
    /// Square of the influence radius (infinite without truncation), m^2.
    zero_r2_m2: f64,
}

impl VortexPair {
    /// Build a pair with its midpoint at `centre_ned_m` and axis along `axis_ned`.
    pub fn new(spec: PairSpec, centre_ned_m: DVec3, axis_ned: DVec3) -> Result<Self, WakeError> {
        spec.validate()?;
        check_finite_vec("centre_ned_m", centre_ned_m)?;
        let frame = WakeFrame::from_axis(axis_ned)?;
        let mut pair = Self {
            spec,
            centre_ned_m,
            frame,
            half_spacing_m: 0.5 * spec.spacing_m,
            gamma_m2ps: spec.gamma0_m2ps,
            age_s: spec.initial_age_s,
            elapsed_s: 0.0,
            profile: VortexProfile::new_unchecked(spec.core, spec.truncation),
            gamma_over_tau: 0.0,
            zero_r2_m2: f64::INFINITY,
        };
        pair.refresh();
        Ok(pair)
    }

    /// Recompute strength-dependent caches from the age.
    fn refresh(&mut self) {
        let ev = self.spec.evolution;
        self.gamma_m2ps = self.spec.gamma0_m2ps
            * ev.decay
                .circulation_ratio(self.age_s, self.spec.gamma0_m2ps, self.spec.spacing_m);
        let core = match self.spec.core {
            CoreModel::LambOseen {
                eddy_viscosity_m2ps,
                age_s,
            } if ev.core_aging => CoreModel::LambOseen {
                eddy_viscosity_m2ps,
                age_s: age_s + (self.age_s - self.spec.initial_age_s),
            },
            c => c,
        };
        self.profile = VortexProfile::new_unchecked(core, self.spec.truncation);
        self.gamma_over_tau = self.gamma_m2ps / TAU;
        let r = self.profile.influence_radius_m();
        self.zero_r2_m2 = r * r;
    }

    /// The physical description.
    pub fn spec(&self) -> &PairSpec {
        &self.spec
    }

    /// Current circulation (after decay), m^2/s.
    pub fn gamma_m2ps(&self) -> f64 {
        self.gamma_m2ps
    }

    /// Current spacing between the core axes, m.
    pub fn spacing_m(&self) -> f64 {
        2.0 * self.half_spacing_m
    }

    /// Current wake age, s.
    pub fn age_s(&self) -> f64 {
        self.age_s
    }

    /// Time stepped since construction, s.
    pub fn elapsed_s(&self) -> f64 {
        self.elapsed_s
    }

    /// Current single-vortex profile (core grown if aging).
    pub fn profile(&self) -> &VortexProfile {
        &self.profile
    }

    /// The wake frame.
    pub fn frame(&self) -> &WakeFrame {
        &self.frame
    }

    /// Midpoint between the cores, NED, m.
    pub fn centre_ned_m(&self) -> DVec3 {
        self.centre_ned_m
    }

    /// Height of the pair above the runway at its reference station, m.
    pub fn height_m(&self) -> f64 {
        -self.centre_ned_m.z
    }

    /// A point on the axis of one core (at the reference station), NED, m.
    pub fn core_ned_m(&self, side: VortexSide) -> DVec3 {
        self.centre_ned_m + self.frame.right_ned * (side.lateral_sign() * self.half_spacing_m)
    }

    /// Move the pair: midpoint and frame.
    pub fn place(&mut self, centre_ned_m: DVec3, frame: WakeFrame) {
        self.centre_ned_m = centre_ned_m;
        self.frame = frame;
    }

    /// Move the pair so that the axis of core `side` passes through `core_ned_m`.
    pub fn place_core(&mut self, side: VortexSide, core_ned_m: DVec3, frame: WakeFrame) {
        self.frame = frame;
        self.centre_ned_m =
            core_ned_m - frame.right_ned * (side.lateral_sign() * self.half_spacing_m);
    }

    /// Move the pair by `delta_ned_m`, keeping its frame and evolution state.
    pub fn translate(&mut self, delta_ned_m: DVec3) {
        self.centre_ned_m += delta_ned_m;
    }

    /// Advance the evolution by `dt_s` (deterministic; a no-op for the stationary pair except for
    /// the clocks).
    pub fn step(&mut self, dt_s: f64) -> Result<(), WakeError> {
        self.advance(dt_s, MAX_STEP_SUBSTEPS)
    }

    /// `step` with a cap on the number of RK4 sub-steps (predictions use a coarser cap).
    pub(crate) fn advance(&mut self, dt_s: f64, max_substeps: u32) -> Result<(), WakeError> {
        check_finite("dt_s", dt_s)?;
        if dt_s < 0.0 {
            return Err(WakeError::Input {
                what: "dt_s",
                expected: "a value >= 0",
                got: format!("{dt_s}"),
            });
        }
        let ev = self.spec.evolution;
        if !ev.is_stationary() {
            let spec = self.spec;
            let s = integrate(
                ev.transport,
                CrossState {
                    half_spacing_m: self.half_spacing_m,
                    height_m: self.height_m(),
                },
                self.age_s,
                dt_s,
                max_substeps,
                |age| {
                    spec.gamma0_m2ps
                        * ev.decay
                            .circulation_ratio(age, spec.gamma0_m2ps, spec.spacing_m)
                },
            );
            self.half_spacing_m = s.half_spacing_m;
            self.centre_ned_m.z = -s.height_m;
        }
        self.age_s += dt_s;
        self.elapsed_s += dt_s;
        if !ev.is_stationary() {
            self.refresh();
        }
        Ok(())
    }

    /// A copy of this pair evolved by `horizon_s` (same integrator as `step`).
    pub fn at_time(&self, horizon_s: f64) -> Result<Self, WakeError> {
        let mut p = self.clone();
        p.step(horizon_s)?;
        Ok(p)
    }

    /// Radius about each core axis beyond which that core induces exactly nothing
    /// (infinite without truncation), m.
    pub fn influence_radius_m(&self) -> f64 {
        self.profile.influence_radius_m()
    }

    /// Cross-plane coordinates `(right, down)` of a point relative to the pair midpoint, m.
    #[inline]
    fn cross(&self, p: DVec3) -> (f64, f64) {
        let rel = p - self.centre_ned_m;
        (rel.dot(self.frame.right_ned), rel.dot(self.frame.down_ned))
    }

    /// Perpendicular distance from `point_ned_m` to the axis of core `side`, m.
    pub fn distance_to_core_m(&self, side: VortexSide, point_ned_m: DVec3) -> f64 {
        let (y, z) = self.cross(point_ned_m);
        let dy = y - side.lateral_sign() * self.half_spacing_m;
        (dy * dy + z * z).sqrt()
    }

    /// Distance from `point_ned_m` to the nearer core axis, m: the cheap bounding test (if it
    /// exceeds `influence_radius_m()` plus the body's radius, the whole body sees no wake).
    pub fn distance_to_axes_m(&self, point_ned_m: DVec3) -> f64 {
        self.distance_to_axes_sq_m2(point_ned_m).sqrt()
    }

    #[inline]
    fn distance_to_axes_sq_m2(&self, point_ned_m: DVec3) -> f64 {
        let (y, z) = self.cross(point_ned_m);
        let dy = y.abs() - self.half_spacing_m;
        dy * dy + z * z
    }

    /// False when the field is exactly zero within `radius_m` of `centre_ned_m` (no square root:
    /// one call per aircraft step decides whether any strip work is needed). Always true without
    /// truncation.
    #[inline]
    pub fn reaches(&self, centre_ned_m: DVec3, radius_m: f64) -> bool {
        let reach = self.influence_radius_m() + radius_m;
        self.distance_to_axes_sq_m2(centre_ned_m) < reach * reach
    }

    /// Induced velocity at one point, NED, m/s.
    #[inline]
    pub fn velocity_at_ned_mps(&self, point_ned_m: DVec3) -> DVec3 {
        let (y, z) = self.cross(point_ned_m);
        let hs = self.half_spacing_m;
        let z2 = z * z;
        let dy_r = y - hs;
        let dy_l = y + hs;
        // Rotation rates about +axis: right core negative (counter-clockwise seen from behind).
        let r2_r = dy_r * dy_r + z2;
        let r2_l = dy_l * dy_l + z2;
        let zero_r2 = self.zero_r2_m2;
        if r2_r >= zero_r2 && r2_l >= zero_r2 {
            // Outside both truncated fields: exactly nothing (the far-field early-out).
            return DVec3::ZERO;
        }
        let om_r = -self.gamma_over_tau * self.profile.shape_per_m2(r2_r);
        let om_l = self.gamma_over_tau * self.profile.shape_per_m2(r2_l);
        // v = om (axis x d), d = dy right + z down, axis x right = down, axis x down = -right.
        let v_right = -z * (om_r + om_l);
        let v_down = om_r * dy_r + om_l * dy_l;
        self.frame.right_ned * v_right + self.frame.down_ned * v_down
    }

    /// Induced velocity in body axes (m/s) at points fixed in a rigid body at `origin_ned_m`
    /// with attitude `ned_from_body`, points and results as structure-of-arrays in body axes
    /// (the strip model's query at every RK4 stage). Only the two cross-plane coordinates of each
    /// point are needed. Every point must lie within `points_radius_m` of the origin (an upper
    /// bound; `f64::INFINITY` when unknown): a vortex that cannot reach that sphere is skipped,
    /// and one too far for its exponential to matter is evaluated without it; neither changes a
    /// bit of the result. The loops are branch-free so that they vectorize; per vortex they do
    /// the arithmetic of `velocity_at_ned_mps` (the profile's `shape_of`), so the two agree to
    /// rounding of the points' coordinates. Entries of the outputs beyond the shortest input are
    /// set to zero.
    ///
    /// Runs with the widest vector instruction set the CPU has (`simd_dispatch`; its
    /// `set_baseline_only` selects the baseline copy), with the same bits as the baseline.
    pub fn wind_rigid_mps(
        &self,
        origin_ned_m: DVec3,
        ned_from_body: &DMat3,
        points_body_m: [&[f64]; 3],
        points_radius_m: f64,
        out_body_mps: [&mut [f64]; 3],
    ) {
        simd_dispatch::run(RigidQuery {
            pair: self,
            origin_ned_m,
            ned_from_body,
            points_body_m,
            points_radius_m,
            out_body_mps,
        });
    }

    /// The body of `wind_rigid_mps` (its arguments in `q`), inlined into each instruction
    /// set's copy.
    #[inline(always)]
    fn rigid_batch(&self, q: RigidQuery<'_>) {
        let RigidQuery {
            origin_ned_m,
            ned_from_body,
            points_body_m,
            points_radius_m,
            out_body_mps,
            ..
        } = q;
        let [px, py, pz] = points_body_m;
        let [ox, oy, oz] = out_body_mps;
        let n = px
            .len()
            .min(py.len())
            .min(pz.len())
            .min(ox.len())
            .min(oy.len())
            .min(oz.len());
        for o in [&mut *ox, &mut *oy, &mut *oz] {
            o[n..].fill(0.0);
        }
        let body_from_ned = ned_from_body.transpose();
        let right_b = body_from_ned * self.frame.right_ned;
        let down_b = body_from_ned * self.frame.down_ned;
        let rel = origin_ned_m - self.centre_ned_m;
        let (y0, z0) = (rel.dot(self.frame.right_ned), rel.dot(self.frame.down_ned));
        let hs = self.half_spacing_m;
        let radius = if points_radius_m >= 0.0 {
            points_radius_m
        } else {
            f64::INFINITY
        };
        let plan = |yc: f64| {
            let dy = y0 - yc;
            let d = (dy * dy + z0 * z0).sqrt();
            (
                self.profile.band_for(d - radius),
                self.profile.ramp_needed(d + radius),
            )
        };
        let ((band_r, ramp_r), (band_l, ramp_l)) = (plan(hs), plan(-hs));
        let got = self.gamma_over_tau;
        let (r, d) = (right_b, down_b);
        // In chunks on the stack: cross-plane coordinates, then each vortex's rotation rate,
        // then the sum rotated to body axes.
        const CHUNK: usize = 32;
        let mut start = 0;
        while start < n {
            let m = (n - start).min(CHUNK);
            let end = start + m;
            let (cx, cy, cz) = (&px[start..end], &py[start..end], &pz[start..end]);
            let mut y = [0.0; CHUNK];
            let mut z = [0.0; CHUNK];
            let (y, z) = (&mut y[..m], &mut z[..m]);
            for i in 0..m {
                y[i] = y0 + (r.x * cx[i] + r.y * cy[i] + r.z * cz[i]);
                z[i] = z0 + (d.x * cx[i] + d.y * cy[i] + d.z * cz[i]);
            }
            // As `velocity_at_ned_mps`: right core negative, v = om (axis x d).
            let mut om_r = [0.0; CHUNK];
            let mut om_l = [0.0; CHUNK];
            let (om_r, om_l) = (&mut om_r[..m], &mut om_l[..m]);
            self.profile
                .scaled_shape_batch(band_r, ramp_r, hs, -got, y, z, om_r);
            self.profile
                .scaled_shape_batch(band_l, ramp_l, -hs, got, y, z, om_l);
            let (ox, oy, oz) = (
                &mut ox[start..end],
                &mut oy[start..end],
                &mut oz[start..end],
            );
            for i in 0..m {
                let v_right = -z[i] * (om_r[i] + om_l[i]);
                let v_down = om_r[i] * (y[i] - hs) + om_l[i] * (y[i] + hs);
                ox[i] = r.x * v_right + d.x * v_down;
                oy[i] = r.y * v_right + d.y * v_down;
                oz[i] = r.z * v_right + d.z * v_down;
            }
            start = end;
        }
    }

    /// Batch query with a length check.
    pub fn try_wind_ned_mps(
        &self,
        points_ned_m: &[DVec3],
        out: &mut [DVec3],
    ) -> Result<(), WakeError> {
        if points_ned_m.len() != out.len() {
            return Err(WakeError::LengthMismatch {
                points: points_ned_m.len(),
                out: out.len(),
            });
        }
        self.wind_ned_mps(points_ned_m, out);
        Ok(())
    }

    /// Fill `out[i]` with the induced air velocity at `points_ned_m[i]` (NED, m/s).
    pub fn wind_ned_mps(&self, points_ned_m: &[DVec3], out: &mut [DVec3]) {
        let n = points_ned_m.len().min(out.len());
        for (p, o) in points_ned_m.iter().zip(out.iter_mut()) {
            *o = self.velocity_at_ned_mps(*p);
        }
        for o in out.iter_mut().skip(n) {
            *o = DVec3::ZERO;
        }
    }
}

/// The arguments of `wind_rigid_mps`, for `simd_dispatch::run`.
struct RigidQuery<'a> {
    pair: &'a VortexPair,
    origin_ned_m: DVec3,
    ned_from_body: &'a DMat3,
    points_body_m: [&'a [f64]; 3],
    points_radius_m: f64,
    out_body_mps: [&'a mut [f64]; 3],
}

impl simd_dispatch::WithSimd for RigidQuery<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: simd_dispatch::Simd>(self, _simd: S) {
        self.pair.rigid_batch(self);
    }
}

impl WindField for VortexPair {
    fn wind_ned_mps(&self, points_ned_m: &[DVec3], out: &mut [DVec3]) {
        VortexPair::wind_ned_mps(self, points_ned_m, out);
    }

    fn reaches(&self, center_ned_m: DVec3, radius_m: f64) -> bool {
        VortexPair::reaches(self, center_ned_m, radius_m)
    }
}
