//! The `adcs_sensors` FMU: every FMI 2.0 function, exported for the model of `adcs_sensors_model`.
//! This cdylib is what `libadcs_sensors_fmu.so` and the packaged FMU hold; the model, its variable
//! table and its tests are in `adcs_sensors_model`, which other crates link without these symbols.

adcs_fmi2::export_fmi2!(adcs_sensors_model::SensorsFmu);
