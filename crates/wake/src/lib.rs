//! Wake vortex models for the wakesim wake-encounter simulator (pure: no I/O, no threads).
//!
//! * [`profile`]: single-vortex tangential-velocity profiles (Lamb-Oseen with age and eddy
//!   viscosity as in seed 001 eq. 1, Burnham-Hallock, Gaussian, Rankine) and the seed 001
//!   truncation.
//! * [`pair`]: a straight counter-rotating pair in the runway-fixed NED frame, with the batch
//!   query [`VortexPair::wind_ned_mps`] the flight model calls for every strip at once, and a cheap
//!   bounding test ([`VortexPair::influence_radius_m`], [`VortexPair::distance_to_axes_m`]).
//! * [`strength`]: Joukowski circulation and spacing from the generator, generator presets.
//! * [`transport`]: mutual-induction descent, ground effect by image vortices, circulation decay.
//! * [`encounter`]: seed 001 figure 5 geometry with target-point repositioning and freeze.
//! * [`turbulence`]: seed 001 Table IV sum-of-sines inputs and a Dryden gust field.
//!
//! Frames: runway-fixed NED (north-east-down), metres, origin on the runway surface, so the
//! height above the runway is `-z`. Sign convention: seen from behind, the generator's right
//! vortex turns counter-clockwise (downwash inboard, upwash outboard).

pub mod encounter;
mod error;
pub mod pair;
pub mod profile;
pub mod strength;
pub mod transport;
pub mod turbulence;

pub use encounter::{
    AimMode, CoreConfig, DEFAULT_FREEZE_AIM_MAX_PREDICTIONS, DEFAULT_FREEZE_AIM_TOLERANCE_M,
    DEFAULT_FREEZE_TIME_TO_GO_S, EncounterConfig, EncounterGeometry, EncounterState,
    EncounterStatus, FreezeAim, FreezeRule, entry_angles_rad, frame_for_entry,
};
pub use error::{ConfigError, WakeError};
pub use pair::{PairSpec, VortexPair, VortexSide, WakeFrame, WindField};
pub use profile::{
    CoreModel, LAMB_OSEEN_PEAK_X, Truncation, VortexProfile, lamb_oseen_peak_factor,
};
pub use strength::{
    GeneratorCatalog, GeneratorConfig, characteristic_time_s, descent_speed_mps,
    elliptic_vortex_spacing_m, joukowski_circulation_m2ps,
};
pub use transport::{DecayModel, Evolution, Transport};
