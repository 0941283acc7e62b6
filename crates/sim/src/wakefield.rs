//! The wake as the aircraft samples it: a vortex pair seen through the flight crate's
//! `WindField` trait (the two crates do not know each other; this adapter joins them). The
//! simulation step passes the encounter's placed pair, `wake_map` a pair it places itself: both
//! sample the field the same way (the rigid-body query of the strip and box models).

use flight::WindField;
use glam::{DMat3, DVec3};
use wake::{EncounterState, VortexPair};

/// A pair, or no field at all (an encounter not yet placed).
pub struct WakeField<'a>(Option<&'a VortexPair>);

impl<'a> WakeField<'a> {
    /// The encounter's placed pair (no field before it is placed).
    pub fn of_encounter(encounter: &'a EncounterState) -> Self {
        WakeField(encounter.field())
    }

    /// A pair placed by the caller.
    pub fn of_pair(pair: &'a VortexPair) -> Self {
        WakeField(Some(pair))
    }
}

impl WindField for WakeField<'_> {
    fn wind_ned_mps(&self, points_ned_m: &[DVec3], out: &mut [DVec3]) {
        match self.0 {
            Some(p) => p.wind_ned_mps(points_ned_m, out),
            None => out.fill(DVec3::ZERO),
        }
    }
    fn reaches(&self, center_ned_m: DVec3, radius_m: f64) -> bool {
        self.0.is_some_and(|p| p.reaches(center_ned_m, radius_m))
    }
    fn wind_body_mps(
        &self,
        pos_ned_m: DVec3,
        ned_from_body: &DMat3,
        points_body_m: [&[f64]; 3],
        points_radius_m: f64,
        out_body_mps: [&mut [f64]; 3],
    ) {
        match self.0 {
            Some(p) => p.wind_rigid_mps(
                pos_ned_m,
                ned_from_body,
                points_body_m,
                points_radius_m,
                out_body_mps,
            ),
            None => out_body_mps.into_iter().for_each(|o| o.fill(0.0)),
        }
    }
}
