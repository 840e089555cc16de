//! An LQR for the paper's leg on its rig, from the generated kernel's exact linearisation, shown
//! returning from a push in the simulator (the paper's second use: state-space control).
//!
//! 1. The operating point: hip and knee at a posture, the spring foot where its spring balances
//!    gravity, the motors' torques holding it (gravity_terms less the spring's).
//! 2. The plant: `linear::linearise_with_springs` (A, B from the exact derivatives, the foot
//!    spring included), discretised at 1 kHz with a zero-order hold; B keeps the three driven
//!    joints' columns (the foot has no motor).
//! 3. The gain: discrete Riccati iteration, P ← Q + Aᵀ P A − Aᵀ P B (R + Bᵀ P B)⁻¹ Bᵀ P A, and
//!    K = (R + Bᵀ P B)⁻¹ Bᵀ P A; the closed loop A − B K must have its eigenvalues inside the unit
//!    circle.
//! 4. The push: a 0.3 N·s sideways impulse on the foot tip (q̇ = H⁻¹ Jᵀ p), then 3 s of the
//!    nonlinear leg in `leg-sim` under τ = u₀ − K δx at 1 kHz.
//!
//! `cargo run --release -p leg-lqr-example -- [PICTURE.svg]` prints the figures and draws the
//! joints' deviations and the torques (default `lqr_push.svg`).

use leg_kernel::model::{FootKinematics, GravityTerms, SpringTorque};
use leg_kernel::{GroundForce, JointState, linear};
use leg_sim::control::StateFeedback;
use leg_sim::pose::Pose;
use leg_sim::{Integrator, Sample, Simulation};
use nalgebra::{SMatrix, SVector};
use plotters::prelude::*;

use leg_kernel::wright1999_derived as leg;

/// The rig: the body level and at rest, where the moving-base kernel has a fixed-base kernel's
/// dynamics (the README's example compares the two). Using leg-kernel's kernel spares this crate
/// expanding and compiling one of its own (37 s of a CI build).
fn rig() -> leg::Body<f64> {
    leg::Body::at_rest(leg::Euler321([0.0; 3]))
}

/// The controller's rate, s.
const DT: f64 = 1e-3;
/// How long the push is simulated, s.
const DURATION: f64 = 3.0;

type A8 = SMatrix<f64, 8, 8>;

/// The design: the operating point, its torques, the gain and the closed loop's spectral radius.
struct Design {
    point: JointState<f64, 4>,
    u0: [f64; 4],
    gain: SMatrix<f64, 3, 8>,
    radius: f64,
    riccati_iterations: usize,
}

/// The foot angle q4 at which the foot spring holds the foot against gravity, with the other
/// joints at `q`: the root of spring_torque₄ − gravity_terms₄ (secant steps from the spring's
/// rest angle; the spring is stiff, so a handful reach the rounding).
fn balanced_foot(k: &leg::Kernel, q: [f64; 3]) -> Result<f64, String> {
    let residual = |q4: f64| {
        let x = JointState { q: [q[0], q[1], q[2], q4], qd: [0.0; 4] };
        k.spring_torque(&x)[3] - k.gravity_terms(&x.q, &rig().attitude)[3]
    };
    let (mut a, mut b) = (0.0, 0.5);
    for _ in 0..60 {
        let (fa, fb) = (residual(a), residual(b));
        if fb == 0.0 || (b - a).abs() < 1e-15 {
            return Ok(b);
        }
        (a, b) = (b, b - fb * (b - a) / (fb - fa));
        if !b.is_finite() {
            break;
        }
    }
    if residual(b).abs() < 1e-12 { Ok(b) } else { Err("no foot angle balances the foot spring".into()) }
}

fn design() -> Result<Design, String> {
    let k = leg::Kernel;
    let (hip, knee) = (0.6, -1.2);
    let q4 = balanced_foot(&k, [0.0, hip, knee])?;
    let point = JointState { q: [0.0, hip, knee, q4], qd: [0.0; 4] };
    let gravity = k.gravity_terms(&point.q, &rig().attitude);
    let spring = k.spring_torque(&point);
    let u0: [f64; 4] = std::array::from_fn(|i| if i < 3 { gravity[i] - spring[i] } else { 0.0 });
    let lin = linear::linearise_with_springs(&k, &point, &u0, &rig(), &GroundForce([0.0; 3]));
    let d = lin.discretise(DT).map_err(|e| e.to_string())?;
    let a = A8::from_fn(|i, j| d.a(i, j).unwrap_or(f64::NAN));
    let b = SMatrix::<f64, 8, 3>::from_fn(|i, j| d.b(i, j).unwrap_or(f64::NAN));
    // Weights: 1 rad of error costs as 1,000 (N·m)², 1 rad/s as 1 (N·m)²; the foot's angle and
    // rate, which no motor drives, are weighted alike so that its spring mode is damped too.
    let q = SMatrix::<f64, 8, 8>::from_diagonal(&SVector::from([
        1000.0, 1000.0, 1000.0, 1000.0, 1.0, 1.0, 1.0, 1.0,
    ]));
    let r = SMatrix::<f64, 3, 3>::identity();
    let mut p = q;
    let mut iterations = 0;
    loop {
        let btpb = (r + b.transpose() * p * b).try_inverse().ok_or("R + Bᵀ P B is singular")?;
        let next = q + a.transpose() * p * a - a.transpose() * p * b * btpb * b.transpose() * p * a;
        let change = (next - p).amax() / next.amax();
        p = next;
        iterations += 1;
        if change < 1e-13 {
            break;
        }
        if iterations == 1_000_000 || !change.is_finite() {
            return Err(format!("the Riccati iteration did not converge ({change:e} after {iterations})"));
        }
    }
    let gain =
        (r + b.transpose() * p * b).try_inverse().ok_or("R + Bᵀ P B is singular")? * b.transpose() * p * a;
    let closed = a - b * gain;
    let radius = closed.complex_eigenvalues().iter().map(|e| e.norm()).fold(0.0, f64::max);
    Ok(Design { point, u0, gain, radius, riccati_iterations: iterations })
}

/// The push and the leg's return: the samples of the simulation.
fn push(d: &Design) -> Result<Vec<Sample<4>>, String> {
    let k = leg::Kernel;
    // q̇ = H⁻¹ Jᵀ p: the joint rates a foot impulse p gives a leg at rest.
    let impulse = [0.0, 0.3, 0.0];
    let jac: [[f64; 4]; 3] = k.foot_jacobian(&d.point.q);
    let lin = linear::linearise(&k, &d.point, &d.u0, &rig(), &GroundForce([0.0; 3]));
    let jt_p: [f64; 4] = std::array::from_fn(|j| (0..3).map(|i| jac[i][j] * impulse[i]).sum());
    let qd: [f64; 4] = std::array::from_fn(|i| (0..4).map(|j| lin.dtau[i][j] * jt_p[j]).sum());
    let kq = std::array::from_fn(|i| std::array::from_fn(|j| if i < 3 { d.gain[(i, j)] } else { 0.0 }));
    let kqd = std::array::from_fn(|i| std::array::from_fn(|j| if i < 3 { d.gain[(i, j + 4)] } else { 0.0 }));
    let controller = StateFeedback { point: d.point, u0: d.u0, kq, kqd };
    let mut sim = Simulation::new(&k, Pose::default(), None, controller, DT, Integrator::Rk4);
    let mut samples = Vec::new();
    sim.run(&JointState { q: d.point.q, qd }, DURATION, |s| samples.push(*s)).map_err(|e| e.to_string())?;
    Ok(samples)
}

/// The largest |x − x₀| of a sample (rad and rad/s).
fn deviation(d: &Design, s: &Sample<4>) -> f64 {
    (0..4).map(|i| (s.state.q[i] - d.point.q[i]).abs().max(s.state.qd[i].abs())).fold(0.0, f64::max)
}

/// One plotted value of a sample: entry `i` of some vector.
type Entry<'a> = dyn Fn(&Sample<4>, usize) -> f64 + 'a;

fn plot(d: &Design, samples: &[Sample<4>], path: &str) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (900, 640)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(
        "The paper's leg on its rig: LQR at 1 kHz after a 0.3 N·s push on the foot",
        ("sans-serif", 18),
    )?;
    let panels = root.split_evenly((2, 1));
    let colours = [RED, BLUE, GREEN, MAGENTA];
    let series: [(&str, Box<Entry>, usize); 2] = [
        ("joint angle − operating point, rad", Box::new(|s: &Sample<4>, i| s.state.q[i] - d.point.q[i]), 4),
        ("motor torque, N·m", Box::new(|s: &Sample<4>, i| s.tau[i]), 3),
    ];
    for (area, (label, value, joints)) in panels.iter().zip(series) {
        let (lo, hi) = samples
            .iter()
            .flat_map(|s| (0..joints).map(|i| value(s, i)))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        let pad = 0.05 * (hi - lo).max(1e-9);
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..DURATION, (lo - pad)..(hi + pad))?;
        chart.configure_mesh().x_desc("t, s").y_desc(label).draw()?;
        for (i, colour) in colours.iter().enumerate().take(joints) {
            chart
                // Every fifth millisecond: the picture stays small and the curves smooth.
                .draw_series(LineSeries::new(samples.iter().step_by(5).map(|s| (s.t, value(s, i))), colour))?
                .label(format!("joint {}", i + 1))
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], colour));
        }
        chart.configure_series_labels().border_style(BLACK).background_style(WHITE).draw()?;
    }
    root.present()?;
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).unwrap_or_else(|| "lqr_push.svg".into());
    let d = design()?;
    println!(
        "operating point q = {:.4?} rad, holding torques {:.4?} N·m; Riccati converged in {} iterations",
        d.point.q, d.u0, d.riccati_iterations
    );
    println!("closed loop at {DT} s: spectral radius {:.6}", d.radius);
    if d.radius >= 1.0 {
        return Err("the closed loop is not stable".into());
    }
    let samples = push(&d)?;
    let peak = samples.iter().map(|s| deviation(&d, s)).fold(0.0, f64::max);
    let settled = samples.iter().rposition(|s| deviation(&d, s) > 1e-3).map_or(0.0, |k| samples[k].t);
    let last = samples.last().map_or(f64::INFINITY, |s| deviation(&d, s));
    println!(
        "push: largest deviation {peak:.4} (rad, rad/s), within 1e-3 after {settled:.3} s, {last:.2e} at {DURATION} s"
    );
    plot(&d, &samples, &path)?;
    println!("wrote {path}");
    if last > 1e-6 {
        return Err(format!("the leg did not return: {last:e} after {DURATION} s").into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lqr_stabilises_the_leg_and_a_push_returns() {
        let d = design().expect("a design");
        // Inside the unit circle with a margin: the slowest closed-loop mode loses at least
        // 0.1% per 1 ms step (0.72% with these weights).
        assert!(d.radius < 0.999, "closed-loop spectral radius {}", d.radius);
        let samples = push(&d).expect("simulates");
        let peak = samples.iter().map(|s| deviation(&d, s)).fold(0.0, f64::max);
        let last = samples.last().map(|s| deviation(&d, s)).expect("samples");
        // The push moves the leg (a test of a leg that never left its point could not fail) and
        // the nonlinear leg comes back to it: 3 s is many closed-loop time constants.
        assert!(peak > 1e-2, "the push moved the leg by {peak}");
        assert!(last < 1e-6, "after {DURATION} s the leg is {last:e} from its point");
    }
}
