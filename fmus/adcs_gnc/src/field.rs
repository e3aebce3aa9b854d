//! The onboard geomagnetic field model (issue 16): the GNC's own copy of the plant's world
//! models, the same type as the plant's field model (`adcs_core::earth_field`), without the
//! unmodelled field (what no model has, onboard or not).

/// The onboard field: the model with its Earth ([`adcs_core::earth_field::EarthField`]).
pub use adcs_core::earth_field::EarthField as OnboardField;
/// The onboard field's model: a dipole or IGRF-14.
pub use adcs_core::earth_field::FieldSource as OnboardModel;
/// Which field the GNC knows (`field_model`): the plant's type and codes.
pub use adcs_core::field::FieldChoice as GncField;
