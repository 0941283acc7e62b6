//! The wake's induced loads over the c.g.'s lateral and vertical offset from the chosen vortex
//! core, at the trim state, wings level, flying along the vortex axis (`wakesim wake-map`, and
//! the validate check against a strip closed form).
//!
//! The aircraft feels the pair through the same adapter as in flight (`wakefield::WakeField`),
//! so a map cell is what the strip model adds at that offset in a run.

use crate::runner::{Sim, SimError};
use crate::scenario::Scenario;
use crate::wakefield::WakeField;
use flight::model::InteractionInput;
use flight::strip::StripModel;
use flight::{AircraftDataError, WakeInteraction};
use glam::DVec3;
use std::fmt::Write;
use wake::{VortexPair, VortexSide, WakeError, WakeFrame};

/// Why a map cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum WakeMapError {
    #[error("scenario `{scenario}` has no enabled [encounter]")]
    NoEncounter { scenario: String },
    #[error("{points} grid points each way: expected 3 to 401")]
    Points { points: usize },
    #[error("half width {half_width_m} m: expected a positive distance")]
    HalfWidth { half_width_m: f64 },
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error("scenario `{scenario}`: the encounter's vortex pair")]
    Wake {
        scenario: String,
        #[source]
        source: WakeError,
    },
    #[error("scenario `{scenario}`: the strip model")]
    Strips {
        scenario: String,
        #[source]
        source: AircraftDataError,
    },
}

/// The wake's increments at one offset, as coefficients: moments over `q S b` (roll, yaw) and
/// `q S c` (pitch), body-axis forces over `q S`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WakeCoefficients {
    pub cl_roll: f64,
    pub cm_pitch: f64,
    pub cn_yaw: f64,
    pub cx: f64,
    pub cy: f64,
    pub cz: f64,
}

/// One grid point: the c.g. `dy_m` right of and `dz_m` below the core.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WakeMapCell {
    pub dy_m: f64,
    pub dz_m: f64,
    pub c: WakeCoefficients,
}

/// The trimmed aircraft and the encounter's pair, ready to be placed at any offset.
pub struct WakeMapper {
    pub scenario_name: String,
    pub side: VortexSide,
    pair: VortexPair,
    frame: WakeFrame,
    strips: StripModel,
    input: InteractionInput,
    params: std::sync::Arc<flight::params::Params>,
    qs_n: f64,
    span_m: f64,
    mac_m: f64,
    /// Trim true airspeed, m/s.
    pub tas_mps: f64,
    /// The air at the trim height.
    pub air: flight::atmosphere::Air,
}

impl WakeMapper {
    /// Trim the scenario's aircraft and build its encounter's pair (strip model, whatever the
    /// scenario's interaction: the map is seed 001's strip method).
    pub fn new(sc: Scenario) -> Result<WakeMapper, WakeMapError> {
        let name = sc.name.clone();
        let Some(enc) = sc.encounter.clone().filter(|e| e.enabled) else {
            return Err(WakeMapError::NoEncounter { scenario: name });
        };
        let sim = Sim::new(sc)?;
        let p = &sim.params;
        let st = sim.aircraft.state;
        let air = flight::atmosphere::isa(sim.scenario.runway.elevation_m + st.height_m());
        let wake_err = |source| WakeMapError::Wake {
            scenario: name.clone(),
            source,
        };
        let spec = enc
            .pair_spec(sim.scenario.generators.as_ref(), air.density_kgpm3)
            .map_err(wake_err)?
            .ok_or_else(|| WakeMapError::NoEncounter {
                scenario: name.clone(),
            })?;
        let vel = st.vel_ned_mps();
        let frame = WakeFrame::from_axis(vel).map_err(wake_err)?;
        let pair = VortexPair::new(spec, st.pos_ned_m, vel).map_err(wake_err)?;
        let mut strips = StripModel::new(p).map_err(|source| WakeMapError::Strips {
            scenario: name.clone(),
            source,
        })?;
        strips.set_flaps_deg(sim.trim.systems.flaps_deg);
        let input = InteractionInput {
            pos_ned_m: st.pos_ned_m,
            ned_from_body: st.ned_from_body,
            air_vel_body_mps: st.vel_body_mps,
            omega_body_radps: DVec3::ZERO,
            air,
        };
        let tas = sim.trim.tas_mps;
        Ok(WakeMapper {
            scenario_name: name.clone(),
            side: enc.vortex,
            pair,
            frame,
            strips,
            input,
            params: sim.params.clone(),
            qs_n: 0.5 * air.density_kgpm3 * tas * tas * p.wing_area_m2,
            span_m: p.span_m,
            mac_m: p.mac_m,
            tas_mps: tas,
            air,
        })
    }

    /// Circulation of the pair, m^2/s.
    pub fn gamma_m2ps(&self) -> f64 {
        self.pair.gamma_m2ps()
    }

    /// Spacing of the two cores, m.
    pub fn spacing_m(&self) -> f64 {
        self.pair.spacing_m()
    }

    /// The pair (its profile, for closed forms).
    pub fn pair(&self) -> &VortexPair {
        &self.pair
    }

    /// The aircraft's parameters (geometry and `[interaction]` settings, for closed forms).
    pub fn params(&self) -> &flight::params::Params {
        &self.params
    }

    fn place(&mut self, dy_m: f64, dz_m: f64) {
        let core = self.input.pos_ned_m - self.frame.right_ned * dy_m - self.frame.down_ned * dz_m;
        self.pair.place_core(self.side, core, self.frame);
    }

    /// The pair's upwash (air velocity along body -z, m/s) at points fixed in the body (m, body
    /// axes), with the c.g. `dy_m` right of and `dz_m` below the chosen core.
    pub fn upwash_mps(&mut self, dy_m: f64, dz_m: f64, points_body_m: &[DVec3]) -> Vec<f64> {
        self.place(dy_m, dz_m);
        let q = self.input.ned_from_body;
        let pts: Vec<DVec3> = points_body_m
            .iter()
            .map(|p| self.input.pos_ned_m + q * *p)
            .collect();
        let mut wind = vec![DVec3::ZERO; pts.len()];
        self.pair.wind_ned_mps(&pts, &mut wind);
        wind.iter().map(|w| -(q.inverse() * *w).z).collect()
    }

    /// The wing strips' share of the rolling moment coefficient at the same offset.
    pub fn wing_cl_roll_at(&mut self, dy_m: f64, dz_m: f64) -> f64 {
        self.place(dy_m, dz_m);
        let b = self
            .strips
            .increments_breakdown(&self.input, &WakeField::of_pair(&self.pair));
        b.wing.moment_body_nm.x / (self.qs_n * self.span_m)
    }

    /// The increments with the c.g. `dy_m` right of and `dz_m` below the chosen core.
    pub fn at(&mut self, dy_m: f64, dz_m: f64) -> WakeCoefficients {
        self.place(dy_m, dz_m);
        let l = self
            .strips
            .increments(&self.input, &WakeField::of_pair(&self.pair));
        let f = l.force_body_n / self.qs_n;
        let m = l.moment_body_nm;
        WakeCoefficients {
            cl_roll: m.x / (self.qs_n * self.span_m),
            cm_pitch: m.y / (self.qs_n * self.mac_m),
            cn_yaw: m.z / (self.qs_n * self.span_m),
            cx: f.x,
            cy: f.y,
            cz: f.z,
        }
    }

    /// A square map `points` x `points` over +-`half_width_m`, rows from the lowest c.g. height
    /// relative to the core (largest `dz_m`) upward.
    pub fn map(&mut self, half_width_m: f64, points: usize) -> Result<WakeMap, WakeMapError> {
        if !(3..=401).contains(&points) {
            return Err(WakeMapError::Points { points });
        }
        if !(half_width_m.is_finite() && half_width_m > 0.0) {
            return Err(WakeMapError::HalfWidth { half_width_m });
        }
        let step = 2.0 * half_width_m / (points - 1) as f64;
        let mut cells = Vec::with_capacity(points * points);
        for iz in 0..points {
            let dz_m = half_width_m - iz as f64 * step;
            for iy in 0..points {
                let dy_m = -half_width_m + iy as f64 * step;
                cells.push(WakeMapCell {
                    dy_m,
                    dz_m,
                    c: self.at(dy_m, dz_m),
                });
            }
        }
        Ok(WakeMap {
            scenario_name: self.scenario_name.clone(),
            side: self.side,
            gamma_m2ps: self.gamma_m2ps(),
            spacing_m: self.spacing_m(),
            half_width_m,
            points,
            cells,
        })
    }
}

/// A computed map.
#[derive(Debug, Clone, PartialEq)]
pub struct WakeMap {
    pub scenario_name: String,
    pub side: VortexSide,
    pub gamma_m2ps: f64,
    pub spacing_m: f64,
    pub half_width_m: f64,
    pub points: usize,
    /// Row-major, `points` rows of `points` cells.
    pub cells: Vec<WakeMapCell>,
}

impl WakeMap {
    /// `wake_map.csv`: one line per cell (Rust's shortest round-trip numbers).
    pub fn csv(&self) -> String {
        let mut s = String::from("dy_m,dz_m,wake_cl,wake_cm,wake_cn,wake_cx,wake_cy,wake_cz\n");
        for c in &self.cells {
            let k = c.c;
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{}",
                c.dy_m, c.dz_m, k.cl_roll, k.cm_pitch, k.cn_yaw, k.cx, k.cy, k.cz
            );
        }
        s
    }

    /// The rolling moment coefficient by rows (the heat map's z).
    pub fn cl_rows(&self) -> Vec<Vec<f64>> {
        self.rows(|c| c.cl_roll)
    }

    /// The pitching moment coefficient by rows.
    pub fn cm_rows(&self) -> Vec<Vec<f64>> {
        self.rows(|c| c.cm_pitch)
    }

    /// The yawing moment coefficient by rows.
    pub fn cn_rows(&self) -> Vec<Vec<f64>> {
        self.rows(|c| c.cn_yaw)
    }

    fn rows(&self, pick: impl Fn(&WakeCoefficients) -> f64) -> Vec<Vec<f64>> {
        self.cells
            .chunks(self.points)
            .map(|r| r.iter().map(|c| pick(&c.c)).collect())
            .collect()
    }

    /// Where the c.g. would sit on the other core: left of a right core, right of a left one, m.
    pub fn other_core_dy_m(&self) -> f64 {
        match self.side {
            VortexSide::Right => -self.spacing_m,
            VortexSide::Left => self.spacing_m,
        }
    }
}
