//! Physics and math shared by the ADCS units. Nothing in this crate knows about FMI.
//!
//! Conventions (fixed for every unit, see MISSION.md):
//! - `N` is inertial: the GCRF (ICRS axes, the star catalogue's frame; Z to the north pole of
//!   J2000 to 20 mas). `B` is the body frame. `E` is Earth-fixed: with the seed's Earth it turns
//!   about N's Z at the Earth rate, aligned with N at t = 0; with the IERS Earth it is the ITRF,
//!   reached through precession–nutation, the Earth rotation angle and polar motion
//!   ([`earth`]).
//! - Time `t` is seconds since a calendar epoch, a UTC Julian date ([`time::Epoch`]).
//! - `A_XY` is the direction cosine matrix from Y to X: `v_X = A_XY v_Y`.
//! - Kinematics: `dA_BN/dt = -[ω×] A_BN` with `ω = omega_BN_B`.
//! - Quaternions are scalar-last, `q = [q1, q2, q3, q4]`, with the attitude matrix
//!   `A(q)` of Markley & Crassidis (eq. 2.125) and `A(q ⊗ p) = A(q) A(p)`.

#[cfg(feature = "alloc-count")]
pub mod alloc_count;
pub mod attitude;
pub mod constants;
pub mod earth;
pub mod earth_field;
pub mod eclipse;
pub mod ephemeris;
pub mod field;
pub mod igrf;
pub mod qmethod;
pub mod quaternion;
pub mod stats;
pub mod time;
pub mod unmodelled_field;

pub use nalgebra::{Matrix3, Vector3};
pub use stats::{percentile, percentile_sorted};
