//! Stewart-platform (hexapod) inverse kinematics for the washout's 6-DOF commands, with a
//! reach clamp that scales all six degrees of freedom together (binary search on one
//! common factor) so that the cab keeps the direction of its motion cue when a leg would
//! leave its range. Legs are never clamped one by one: that would move the cab in a
//! direction nobody commanded.

use serde::Deserialize;
use thiserror::Error;

use crate::types::MotionOutput;

/// Hexapod geometry as written in `config/platforms/*.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HexapodConfig {
    /// A label.
    pub name: String,
    /// Base joint positions, base frame (x forward, y right, z down) (m).
    pub base_joints_m: [[f64; 3]; 6],
    /// Platform joint positions, platform frame (m); leg i joins base joint i to platform joint i.
    pub platform_joints_m: [[f64; 3]; 6],
    /// Platform frame origin in the base frame at neutral (m).
    pub neutral_platform_position_m: [f64; 3],
    /// The point the washout commands refer to (pilot's head), platform frame (m).
    pub eyepoint_in_platform_m: [f64; 3],
    /// Shortest leg (m).
    pub min_leg_length_m: f64,
    /// Longest leg (m).
    pub max_leg_length_m: f64,
    /// Leg lengths at neutral, a check on the joint coordinates (m).
    pub neutral_leg_lengths_m: [f64; 6],
}

/// Why a hexapod geometry was refused.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum HexapodError {
    /// TOML did not parse into the structure.
    #[error("hexapod config does not parse: {0}")]
    Parse(String),
    /// A value is impossible.
    #[error("hexapod config: `{field}` = {value}: expected {expected}")]
    Invalid {
        /// Key path.
        field: String,
        /// Offending value.
        value: f64,
        /// What is expected.
        expected: String,
    },
}

/// Tolerance of the neutral-length check: the joint coordinates are given to 1 um, so a
/// mismatch beyond 1 mm is a typo in the file.
const NEUTRAL_CHECK_M: f64 = 1e-3;

impl HexapodConfig {
    /// Parse TOML text and validate it.
    pub fn from_toml_str(text: &str) -> Result<Self, HexapodError> {
        let c: HexapodConfig =
            toml::from_str(text).map_err(|e| HexapodError::Parse(e.to_string()))?;
        c.validate()?;
        Ok(c)
    }

    /// Refuse impossible geometry.
    pub fn validate(&self) -> Result<(), HexapodError> {
        let bad = |field: String, value: f64, expected: &str| HexapodError::Invalid {
            field,
            value,
            expected: expected.to_string(),
        };
        let vectors = [
            ("base_joints_m", &self.base_joints_m[..]),
            ("platform_joints_m", &self.platform_joints_m[..]),
            (
                "neutral_platform_position_m",
                std::slice::from_ref(&self.neutral_platform_position_m),
            ),
            (
                "eyepoint_in_platform_m",
                std::slice::from_ref(&self.eyepoint_in_platform_m),
            ),
        ];
        for (name, list) in vectors {
            for (i, v) in list.iter().enumerate() {
                for (k, c) in v.iter().enumerate() {
                    if !c.is_finite() {
                        return Err(bad(format!("{name}[{i}][{k}]"), *c, "a finite coordinate"));
                    }
                }
            }
        }
        if !(self.min_leg_length_m.is_finite() && self.min_leg_length_m > 0.0) {
            return Err(bad(
                "min_leg_length_m".into(),
                self.min_leg_length_m,
                "a finite value > 0",
            ));
        }
        if !(self.max_leg_length_m.is_finite() && self.max_leg_length_m > self.min_leg_length_m) {
            return Err(bad(
                "max_leg_length_m".into(),
                self.max_leg_length_m,
                "a finite value > min_leg_length_m",
            ));
        }
        let legs = Hexapod::raw(self).leg_lengths(&Pose::NEUTRAL);
        for (i, (got, want)) in legs.iter().zip(&self.neutral_leg_lengths_m).enumerate() {
            if !(*got > self.min_leg_length_m && *got < self.max_leg_length_m) {
                return Err(bad(
                    format!("neutral leg {i} (from the joint coordinates)"),
                    *got,
                    "strictly inside [min_leg_length_m, max_leg_length_m]",
                ));
            }
            if (got - want).abs() > NEUTRAL_CHECK_M || got.is_nan() {
                return Err(bad(
                    format!("neutral_leg_lengths_m[{i}]"),
                    *want,
                    &format!("{got:.6} as the joint coordinates give (within 1 mm)"),
                ));
            }
        }
        Ok(())
    }
}

/// A 6-DOF cab pose relative to neutral: eyepoint displacement (cab frame, m) and attitude
/// roll, pitch, yaw (rad, 3-2-1 Euler).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// x forward, y right, z down (m).
    pub position_m: [f64; 3],
    /// Roll, pitch, yaw (rad).
    pub angles_rad: [f64; 3],
}

impl Pose {
    /// Neutral.
    pub const NEUTRAL: Pose = Pose {
        position_m: [0.0; 3],
        angles_rad: [0.0; 3],
    };

    /// The commanded pose of a washout output.
    pub fn from_output(o: &MotionOutput) -> Self {
        Pose {
            position_m: o.position_m,
            angles_rad: o.angle_rad,
        }
    }

    /// Every component multiplied by `k`.
    pub fn scaled(&self, k: f64) -> Pose {
        Pose {
            position_m: self.position_m.map(|v| v * k),
            angles_rad: self.angles_rad.map(|v| v * k),
        }
    }

    fn is_finite(&self) -> bool {
        self.position_m
            .iter()
            .chain(&self.angles_rad)
            .all(|v| v.is_finite())
    }
}

/// The result of inverse kinematics with the reach clamp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// Leg lengths (m), all within range.
    pub legs_m: [f64; 6],
    /// The pose delivered: `scale` times the commanded pose.
    pub pose: Pose,
    /// Common scale factor applied to all six degrees of freedom, in [0, 1].
    pub scale: f64,
    /// Whether the clamp acted (scale < 1, or the command was not finite).
    pub clamped: bool,
}

/// A hexapod ready for inverse kinematics.
#[derive(Debug, Clone, PartialEq)]
pub struct Hexapod {
    base: [[f64; 3]; 6],
    platform: [[f64; 3]; 6],
    origin0: [f64; 3],
    eye: [f64; 3],
    min_m: f64,
    max_m: f64,
}

/// `base_from_platform` rotation for roll, pitch, yaw (3-2-1): Rz(yaw) Ry(pitch) Rx(roll).
fn base_from_platform(angles: [f64; 3]) -> [[f64; 3]; 3] {
    let (sr, cr) = angles[0].sin_cos();
    let (sp, cp) = angles[1].sin_cos();
    let (sy, cy) = angles[2].sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

fn rotate(m: &[[f64; 3]; 3], v: &[f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

impl Hexapod {
    /// Validate the geometry and build.
    pub fn new(config: &HexapodConfig) -> Result<Self, HexapodError> {
        config.validate()?;
        Ok(Self::raw(config))
    }

    fn raw(c: &HexapodConfig) -> Self {
        Self {
            base: c.base_joints_m,
            platform: c.platform_joints_m,
            origin0: c.neutral_platform_position_m,
            eye: c.eyepoint_in_platform_m,
            min_m: c.min_leg_length_m,
            max_m: c.max_leg_length_m,
        }
    }

    /// Leg lengths for a pose, without any clamp (may be outside the range).
    pub fn leg_lengths(&self, pose: &Pose) -> [f64; 6] {
        let r = base_from_platform(pose.angles_rad);
        // The eyepoint moves by the commanded displacement: origin = eye0 + d - R e.
        let re = rotate(&r, &self.eye);
        let origin: [f64; 3] =
            std::array::from_fn(|k| self.origin0[k] + self.eye[k] + pose.position_m[k] - re[k]);
        std::array::from_fn(|i| {
            let p = rotate(&r, &self.platform[i]);
            let d: [f64; 3] = std::array::from_fn(|k| origin[k] + p[k] - self.base[i][k]);
            (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
        })
    }

    fn in_range(&self, legs: &[f64; 6]) -> bool {
        legs.iter().all(|l| *l >= self.min_m && *l <= self.max_m)
    }

    /// Whether every leg of `pose` is inside the actuator range.
    pub fn reachable(&self, pose: &Pose) -> bool {
        pose.is_finite() && self.in_range(&self.leg_lengths(pose))
    }

    /// The workspace along one degree of freedom: the largest excursion `e` in [0, `limit`]
    /// such that the pose with degree of freedom `dof` (0, 1, 2: x, y, z in m; 3, 4, 5: roll,
    /// pitch, yaw in rad) at `sign * e`, all others zero, keeps every leg in range. Bisection
    /// to 1e-12 of `limit` on the first boundary from neutral (neutral is inside the range);
    /// `limit` itself when the whole ray is reachable.
    pub fn reach(&self, dof: usize, sign: f64, limit: f64) -> f64 {
        let pose = |e: f64| {
            let mut p = Pose::NEUTRAL;
            if dof < 3 {
                p.position_m[dof] = sign * e;
            } else {
                p.angles_rad[dof - 3] = sign * e;
            }
            p
        };
        if dof >= 6 || !(limit.is_finite() && limit > 0.0) {
            return 0.0;
        }
        if self.reachable(&pose(limit)) {
            return limit;
        }
        let (mut lo, mut hi) = (0.0_f64, limit);
        for _ in 0..42 {
            let mid = 0.5 * (lo + hi);
            if self.reachable(&pose(mid)) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    /// Leg lengths for a pose, scaling all six degrees of freedom together by the largest
    /// factor in [0, 1] (to 1e-12 by bisection) that keeps every leg in range. Neutral is
    /// inside the range (validated), so a solution always exists. A non-finite pose gives
    /// neutral.
    pub fn solve(&self, pose: &Pose) -> IkSolution {
        if !pose.is_finite() {
            return IkSolution {
                legs_m: self.leg_lengths(&Pose::NEUTRAL),
                pose: Pose::NEUTRAL,
                scale: 0.0,
                clamped: true,
            };
        }
        let legs = self.leg_lengths(pose);
        if self.in_range(&legs) {
            return IkSolution {
                legs_m: legs,
                pose: *pose,
                scale: 1.0,
                clamped: false,
            };
        }
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        for _ in 0..42 {
            let mid = 0.5 * (lo + hi);
            if self.in_range(&self.leg_lengths(&pose.scaled(mid))) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let delivered = pose.scaled(lo);
        IkSolution {
            legs_m: self.leg_lengths(&delivered),
            pose: delivered,
            scale: lo,
            clamped: true,
        }
    }
}
