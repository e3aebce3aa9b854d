//! The `adcs_plant` FMU: every FMI 2.0 function, exported for the model of `adcs_plant_model`.
//! This cdylib is what `libadcs_plant_fmu.so` and the packaged FMU hold; the model, its variable
//! table and its tests are in `adcs_plant_model`, which other crates link without these symbols.

adcs_fmi2::export_fmi2!(adcs_plant_model::PlantFmu);
