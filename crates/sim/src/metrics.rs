//! Encounter metrics (seed 001's hazard parameters), accumulated tick by tick.
//!
//! - `encounter_h_m`: height of the c.g. above the runway where it passed closest to the chosen
//!   vortex core (the encounter altitude of seed 001 figures 7-13).
//! - `max_bank_deg`, `max_roll_rate_dps`: the largest |bank| and |roll rate| after the wake was
//!   first felt, including the pilot's recovery (seed 001's definition).
//! - `max_wake_roll_accel_dps2`: the largest roll acceleration the vortex moments alone produce,
//!   `(I^-1 M_wake)_x`.
//! - `roll_control_ratio`: the largest induced rolling-moment coefficient over the aileron's
//!   maximum (Cl_da x full aileron at the flap setting): the flight tests' parameter.
//! - `alt_loss_m`: the largest drop below the glide path after the wake was first felt, relative
//!   to where the aircraft was then.
//! - `time_to_wings_level_s`: from the first wake contact until |bank| is back, for the rest of
//!   the run, within the scenario's wings-level band (`[metrics] wings_level_bank_deg`); 0 when
//!   the bank never left the band, None without a band, without a contact, or when the run ended
//!   outside it (the recovery was not seen).

use serde::Serialize;

#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct EncounterMetrics {
    pub encounter_h_m: Option<f64>,
    pub min_core_dist_m: Option<f64>,
    pub first_wake_t_s: Option<f64>,
    pub max_bank_deg: f64,
    pub max_roll_rate_dps: f64,
    pub max_wake_roll_accel_dps2: f64,
    pub max_abs_wake_cl: f64,
    pub roll_control_ratio: f64,
    pub alt_loss_m: f64,
    pub min_h_m: f64,
    pub time_to_wings_level_s: Option<f64>,
    #[serde(skip)]
    below_path_at_contact_m: f64,
    /// The wings-level band, deg (None: the metric is not asked for).
    #[serde(skip)]
    wings_level_bank_deg: Option<f64>,
    /// After the contact: the bank has left the band at some tick.
    #[serde(skip)]
    left_band: bool,
    /// The first tick back inside the band after the last one outside it, s.
    #[serde(skip)]
    back_in_band_t_s: Option<f64>,
}

impl Default for EncounterMetrics {
    fn default() -> Self {
        EncounterMetrics {
            encounter_h_m: None,
            min_core_dist_m: None,
            first_wake_t_s: None,
            max_bank_deg: 0.0,
            max_roll_rate_dps: 0.0,
            max_wake_roll_accel_dps2: 0.0,
            max_abs_wake_cl: 0.0,
            roll_control_ratio: 0.0,
            alt_loss_m: 0.0,
            min_h_m: f64::INFINITY,
            time_to_wings_level_s: None,
            below_path_at_contact_m: 0.0,
            wings_level_bank_deg: None,
            left_band: false,
            back_in_band_t_s: None,
        }
    }
}

/// One tick's contribution.
pub struct MetricInputs {
    pub t_s: f64,
    pub h_m: f64,
    pub below_path_m: f64,
    pub core_dist_m: f64,
    pub wake_active: bool,
    pub bank_deg: f64,
    pub roll_rate_dps: f64,
    pub wake_roll_accel_dps2: f64,
    pub wake_cl: f64,
    pub aileron_max_cl: f64,
}

impl EncounterMetrics {
    /// An accumulator that also times the return to wings level within `bank_deg`.
    pub fn with_wings_level_band(bank_deg: Option<f64>) -> Self {
        EncounterMetrics {
            wings_level_bank_deg: bank_deg,
            ..Self::default()
        }
    }

    pub fn add(&mut self, m: &MetricInputs) {
        self.min_h_m = self.min_h_m.min(m.h_m);
        if m.core_dist_m.is_finite() && self.min_core_dist_m.is_none_or(|d| m.core_dist_m < d) {
            self.min_core_dist_m = Some(m.core_dist_m);
            self.encounter_h_m = Some(m.h_m);
        }
        if m.wake_active && self.first_wake_t_s.is_none() {
            self.first_wake_t_s = Some(m.t_s);
            self.below_path_at_contact_m = m.below_path_m;
        }
        if self.first_wake_t_s.is_some() {
            self.max_bank_deg = self.max_bank_deg.max(m.bank_deg.abs());
            self.max_roll_rate_dps = self.max_roll_rate_dps.max(m.roll_rate_dps.abs());
            self.max_wake_roll_accel_dps2 = self
                .max_wake_roll_accel_dps2
                .max(m.wake_roll_accel_dps2.abs());
            self.max_abs_wake_cl = self.max_abs_wake_cl.max(m.wake_cl.abs());
            if m.aileron_max_cl > 0.0 {
                self.roll_control_ratio = self.max_abs_wake_cl / m.aileron_max_cl;
            }
            self.alt_loss_m = self
                .alt_loss_m
                .max(m.below_path_m - self.below_path_at_contact_m);
            if let (Some(band), Some(t0)) = (self.wings_level_bank_deg, self.first_wake_t_s) {
                if m.bank_deg.abs() >= band {
                    self.left_band = true;
                    self.back_in_band_t_s = None;
                } else if self.back_in_band_t_s.is_none() {
                    self.back_in_band_t_s = Some(m.t_s);
                }
                // Kept current every tick, so the value always describes the run so far.
                self.time_to_wings_level_s = if !self.left_band {
                    Some(0.0)
                } else {
                    self.back_in_band_t_s.map(|t| t - t0)
                };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tick(m: &mut EncounterMetrics, t_s: f64, bank_deg: f64, wake: bool) {
        m.add(&MetricInputs {
            t_s,
            h_m: 100.0,
            below_path_m: 0.0,
            core_dist_m: f64::NAN,
            wake_active: wake,
            bank_deg,
            roll_rate_dps: 0.0,
            wake_roll_accel_dps2: 0.0,
            wake_cl: 0.0,
            aileron_max_cl: 0.1,
        });
    }

    #[test]
    fn time_to_wings_level_counts_from_contact_to_the_last_return_into_the_band() {
        // Contact at 1 s; the bank leaves the 5 deg band, comes back at 3 s, leaves again and is
        // back for good at 4.5 s: 3.5 s, whatever the oscillation in between.
        let bank = |t: f64| match t {
            t if t < 1.5 => 0.0,
            t if t < 3.0 => -20.0,
            t if t < 3.5 => 2.0,
            t if t < 4.5 => 8.0,
            _ => 1.0,
        };
        let mut m = EncounterMetrics::with_wings_level_band(Some(5.0));
        for k in 0..120 {
            let t = k as f64 * 0.05;
            tick(&mut m, t, bank(t), t >= 1.0);
        }
        let got = m.time_to_wings_level_s.unwrap();
        assert!((got - 3.5).abs() < 1e-9, "{got}");
        // A run that ends outside the band has not been seen to recover.
        let mut m = EncounterMetrics::with_wings_level_band(Some(5.0));
        for k in 0..80 {
            let t = k as f64 * 0.05;
            tick(&mut m, t, bank(t), t >= 1.0);
        }
        assert_eq!(m.time_to_wings_level_s, None);
        // Never out of the band: 0; no band or no contact: not asked.
        let mut m = EncounterMetrics::with_wings_level_band(Some(30.0));
        let mut none = EncounterMetrics::default();
        let mut calm = EncounterMetrics::with_wings_level_band(Some(5.0));
        for k in 0..120 {
            let t = k as f64 * 0.05;
            tick(&mut m, t, bank(t), t >= 1.0);
            tick(&mut none, t, bank(t), t >= 1.0);
            tick(&mut calm, t, bank(t), false);
        }
        assert_eq!(m.time_to_wings_level_s, Some(0.0));
        assert_eq!(none.time_to_wings_level_s, None);
        assert_eq!(calm.time_to_wings_level_s, None);
    }
}
