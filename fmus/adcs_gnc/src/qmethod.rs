//! Davenport's q-method: the one implementation is `adcs_core::qmethod` (shared with the star
//! tracker's quaternion output of `adcs_sensors`); re-exported here so that the GNC's code and
//! results are unchanged.

pub use adcs_core::qmethod::*;
