//! The wake as the aircraft samples it: the encounter's vortex pair seen through the flight
//! crate's `WindField` trait (the two crates do not know each other; this adapter joins them).

use flight::WindField;
use glam::{DMat3, DVec3};
use wake::EncounterState;

pub struct WakeField<'a>(pub &'a EncounterState);

impl WindField for WakeField<'_> {
    fn wind_ned_mps(&self, points_ned_m: &[DVec3], out: &mut [DVec3]) {
        self.0.wind_ned_mps(points_ned_m, out);
    }
    fn reaches(&self, center_ned_m: DVec3, radius_m: f64) -> bool {
        self.0.reaches(center_ned_m, radius_m)
    }
    fn wind_body_mps(
        &self,
        pos_ned_m: DVec3,
        ned_from_body: &DMat3,
        points_body_m: [&[f64]; 3],
        points_radius_m: f64,
        out_body_mps: [&mut [f64]; 3],
    ) {
        self.0.wind_rigid_mps(
            pos_ned_m,
            ned_from_body,
            points_body_m,
            points_radius_m,
            out_body_mps,
        );
    }
}
