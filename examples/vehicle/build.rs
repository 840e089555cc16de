//! Generates Solo-12's whole-body kernels straight from its URDF (tests/urdf/solo12.urdf, from
//! example-robot-data, BSD licence: tests/urdf/LICENSE.solo): the body on `base_link` and a
//! leg to each foot. The URDF stays the single source (cargo watches it); `leg-codegen import
//! ../../tests/urdf/solo12.urdf --vehicle --base base_link --feet FL_FOOT,FR_FOOT,HL_FOOT,HR_FOOT`
//! prints the vehicle spec this reads.

use leg_codegen::Builder;
use leg_codegen::urdf::VehicleOptions;

fn main() {
    let feet = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"].map(String::from).to_vec();
    let solo = VehicleOptions::new("base_link", feet);
    if let Err(e) = Builder::from_urdf_vehicle("../../tests/urdf/solo12.urdf", solo).write() {
        // Every error with its file, line and column, then fail the build.
        eprintln!("{e}");
        std::process::exit(1);
    }
}
