//! Generates the front-left leg's kernel straight from the robot's URDF: the URDF stays the
//! single source (edit it and the next build regenerates; cargo watches it).

use leg_codegen::Builder;
use leg_codegen::urdf::ImportOptions;

fn main() {
    // The chain from the trunk to the foot; the contact point is 2 cm below the foot link's
    // origin, the centre of its sphere. `leg-codegen import robot.urdf --base trunk --foot
    // fl_foot --foot-offset 0,0,-0.02` prints the spec this reads.
    let mut leg = ImportOptions::new("trunk", "fl_foot");
    leg.foot_offset = [0.0, 0.0, -0.02];
    leg.name = Some("front_left".into());
    if let Err(e) = Builder::from_urdf("robot.urdf", leg).write() {
        // Every error with its file, line and column, then fail the build.
        eprintln!("{e}");
        std::process::exit(1);
    }
}
