//! The `adcs_gnc` FMU: every FMI 2.0 function, exported for the model of `adcs_gnc_model`.
//! This cdylib is what `libadcs_gnc_fmu.so` and the packaged FMU hold; the model, its variable
//! table and its tests are in `adcs_gnc_model`, which other crates link without these symbols.

adcs_fmi2::export_fmi2!(adcs_gnc_model::GncFmu);
