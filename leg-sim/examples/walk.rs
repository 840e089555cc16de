//! The paper's leg walking under its body: 10 strides at 0.3 m/s (docs/simulation.md), drawn.
//!
//! `cargo run --release -p leg-sim --example walk -- [PICTURE.svg] [RUN.jsonl]` prints the
//! figures, draws the run (default `walk.svg`) and, if asked, writes one JSON line per sample.

use leg_kernel::model::FootKinematics;
use leg_kernel::{JointState, wright1999_derived as leg};
use leg_sim::gait::{Gait, GaitController};
use leg_sim::ground::Ground;
use leg_sim::pose::{Pose, Steady};
use leg_sim::{Integrator, Simulation};
use std::io::Write;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let picture = args.next().unwrap_or_else(|| "walk.svg".into());
    let log = args.next();
    let k = leg::Kernel;
    // Hip and knee swinging in the plane of travel (q1 = π/2); the stance path 1 mm into the
    // ground, so the foot carries load.
    let posture = [std::f64::consts::FRAC_PI_2, 0.6, -1.2, 0.3];
    let (x0, f): ([f64; 3], [f64; 3]) = (k.shoulder_position(), k.foot_position(&posture));
    let neutral = [0, 1, 2].map(|i| x0[i] + f[i]);
    let gait = Gait {
        period: 0.8,
        duty: 0.6,
        speed: 0.3,
        height: 0.03,
        neutral,
        forward: [1.0, 0.0, 0.0],
        up: [0.0, 0.0, -1.0],
    };
    let surface = [neutral[0], neutral[1], neutral[2] - 1e-3];
    let ground = Ground { slip: 0.01, ..Ground::new(surface, [0.0, 0.0, -1.0], 2e4, 300.0, 0.8) };
    let path = Steady { start: Pose { velocity: [0.3, 0.0, 0.0], ..Pose::default() } };
    let controller = GaitController::new(gait, 400.0, 40.0, [true, true, true, false], posture);
    let mut sim = Simulation::new(&k, path, Some(ground), controller, 1e-4, Integrator::Rk4);
    let mut samples = Vec::new();
    let started = std::time::Instant::now();
    sim.run(&JointState { q: posture, qd: [0.0; 4] }, 10.0 * gait.period, |s| samples.push(*s))?;
    let elapsed = started.elapsed().as_secs_f64();
    let peak = samples.iter().fold([0.0f64; 4], |m, s| std::array::from_fn(|i| m[i].max(s.tau[i].abs())));
    println!(
        "{} steps of 0.1 ms (RK4) in {elapsed:.2} s; peak torques {peak:.3?} N·m; {} inverse-kinematics misses",
        samples.len() - 1,
        sim.controller.misses
    );
    std::fs::write(
        &picture,
        leg_sim::plot::svg(&samples, "The paper's leg walking: 10 strides at 0.3 m/s")?,
    )?;
    println!("wrote {picture}");
    if let Some(log) = log {
        let mut out = std::io::BufWriter::new(std::fs::File::create(&log)?);
        for s in &samples {
            writeln!(out, "{}", s.json())?;
        }
        out.flush()?;
        println!("wrote {log}");
    }
    Ok(())
}
