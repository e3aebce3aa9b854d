//! Physics and math shared by the ADCS units. Nothing in this crate knows about FMI.
//!
//! Conventions (fixed for every unit, see MISSION.md):
//! - `N` is inertial (ECI, Z to the north pole), `B` the body frame, `E` Earth-fixed
//!   (rotates about N's Z at the Earth rate, aligned with N at t = 0).
//! - `A_XY` is the direction cosine matrix from Y to X: `v_X = A_XY v_Y`.
//! - Kinematics: `dA_BN/dt = -[ω×] A_BN` with `ω = omega_BN_B`.
//! - Quaternions are scalar-last, `q = [q1, q2, q3, q4]`, with the attitude matrix
//!   `A(q)` of Markley & Crassidis (eq. 2.125) and `A(q ⊗ p) = A(q) A(p)`.

#[cfg(feature = "alloc-count")]
pub mod alloc_count;
pub mod attitude;
pub mod constants;
pub mod field;
pub mod quaternion;
pub mod stats;

pub use nalgebra::{Matrix3, Vector3};
pub use stats::{percentile, percentile_sorted};
