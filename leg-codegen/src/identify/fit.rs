//! Weighted least squares for the base parameters.
//!
//! Two steps: ordinary least squares gives each joint's residual, whose RMS estimates that
//! joint's torque noise σ_j; every row of joint j is then weighted by 1/σ_j and solved again
//! (by SVD). The weighted rows have unit noise, so (WᵀW)⁻¹ scaled by the residual variance is
//! the covariance of β: its diagonal gives the standard errors. The condition number is that of
//! the weighted regressor with its columns scaled to unit length (how evenly the data excite the
//! parameters, whatever their units).

use super::{Sample, Setup};
use crate::Error;
use nalgebra::{DMatrix, DVector};

/// The fit of the base parameters.
#[derive(Debug, Clone)]
pub struct Fit {
    /// β̂.
    pub beta: Vec<f64>,
    /// The standard error of each.
    pub std_error: Vec<f64>,
    /// Per joint, the RMS of measured − predicted torque, N·m.
    pub rms: Vec<f64>,
    /// Per joint, the RMS measured torque, N·m.
    pub rms_measured: Vec<f64>,
    /// The condition number of the weighted, column-scaled regressor.
    pub condition: f64,
    /// Per sample, the measured torques and those β̂ predicts.
    pub torques: Vec<(Vec<f64>, Vec<f64>)>,
}

/// The stacked regressor and right-hand side: rows sample by sample, joint by joint.
fn stack(setup: &Setup, samples: &[Sample]) -> (DMatrix<f64>, DVector<f64>) {
    let (n, b) = (setup.dof, setup.base_parameters.count());
    let mut w = DMatrix::zeros(samples.len() * n, b);
    let mut y = DVector::zeros(samples.len() * n);
    for (s, x) in samples.iter().enumerate() {
        let (yb, known) = setup.rows(x);
        for i in 0..n {
            for c in 0..b {
                w[(s * n + i, c)] = yb[i * b + c];
            }
            y[s * n + i] = x.tau[i] - known[i];
        }
    }
    (w, y)
}

/// The most sweeps an SVD may take: it converges in a few dozen, and without a cap a matrix
/// holding an ∞ or NaN never does.
const SVD_SWEEPS: usize = 10_000;

/// The SVD of a matrix of finite entries, within 10,000 sweeps; `None` otherwise.
pub fn svd(w: DMatrix<f64>, vectors: bool) -> Option<nalgebra::SVD<f64, nalgebra::Dyn, nalgebra::Dyn>> {
    if w.iter().any(|v| !v.is_finite()) {
        return None;
    }
    w.try_svd(vectors, vectors, f64::EPSILON, SVD_SWEEPS)
}

/// The condition number of a matrix (∞ when it is rank-deficient, not finite, or its SVD does
/// not converge).
pub fn condition(w: DMatrix<f64>) -> f64 {
    match svd(w, false) {
        Some(s) if s.singular_values.min() > 0.0 => s.singular_values.max() / s.singular_values.min(),
        _ => f64::INFINITY,
    }
}

/// Least squares by SVD: the solution and the singular values.
fn solve(w: &DMatrix<f64>, y: &DVector<f64>) -> Result<(DVector<f64>, DVector<f64>), Error> {
    let failed = || Error::Identification {
        message: "least squares did not converge: the data hold values too large for f64 arithmetic".into(),
    };
    let svd = svd(w.clone(), true).ok_or_else(failed)?;
    let sv = svd.singular_values.clone();
    let tol = sv.max() * 1e-13;
    let x =
        svd.solve(y, tol).map_err(|e| Error::Identification { message: format!("least squares: {e}") })?;
    Ok((x, sv))
}

/// Fits the base parameters of `setup` to `samples`.
pub fn fit(setup: &Setup, samples: &[Sample]) -> Result<Fit, Error> {
    let (n, b) = (setup.dof, setup.base_parameters.count());
    if samples.len() * n < 2 * b {
        return Err(Error::Identification {
            message: format!(
                "{} samples of {n} joints give {} equations for {b} base parameters: log at least {} samples",
                samples.len(),
                samples.len() * n,
                (2 * b).div_ceil(n)
            ),
        });
    }
    let (w, y) = stack(setup, samples);
    if y.iter().all(|v| *v == 0.0) {
        return Err(Error::Identification {
            message: "every logged torque equals the torques no inertial parameter scales (all zero for a leg in the air): the log holds no information on the inertials; check that `tau` was logged".into(),
        });
    }
    let (beta0, _) = solve(&w, &y)?;
    let m = samples.len();
    let residual = &y - &w * &beta0;
    let rms_of =
        |v: &DVector<f64>, i: usize| ((0..m).map(|s| v[s * n + i].powi(2)).sum::<f64>() / m as f64).sqrt();
    let rms_measured: Vec<f64> = (0..n).map(|i| rms_of(&y, i)).collect();
    // Each joint's noise, floored far below any sensor's so that noise-free data stay finite
    // (and a joint that carries no torque does not weigh its rows by 1/0).
    let largest = rms_measured.iter().fold(0.0f64, |a, &b| a.max(b));
    let sigma: Vec<f64> = (0..n).map(|i| rms_of(&residual, i).max(1e-12 * largest)).collect();
    let mut ww = w.clone();
    let mut yw = y.clone();
    for s in 0..m {
        for i in 0..n {
            let k = 1.0 / sigma[i];
            ww.row_mut(s * n + i).scale_mut(k);
            yw[s * n + i] *= k;
        }
    }
    // Excitation: the column-scaled weighted regressor's singular values.
    let mut scaled = ww.clone();
    for c in 0..b {
        let norm = scaled.column(c).norm();
        if norm > 0.0 {
            scaled.column_mut(c).scale_mut(1.0 / norm);
        }
    }
    let condition = condition(scaled);
    if condition >= 1e12 {
        return Err(Error::Identification {
            message: format!(
                "the data do not excite every base parameter (condition number {condition:.1e} of the {b} columns): log a richer motion (`leg-codegen excite` designs one), or, for data from a rig with the body at rest, identify with --fixed-base"
            ),
        });
    }
    let (beta, _) = solve(&ww, &yw)?;
    let rw = &yw - &ww * &beta;
    let dof = (m * n).saturating_sub(b).max(1) as f64;
    let s2 = rw.norm_squared() / dof;
    let cov = (ww.transpose() * &ww)
        .try_inverse()
        .ok_or_else(|| Error::Identification { message: "the weighted normal matrix is singular".into() })?;
    let std_error = (0..b).map(|c| (cov[(c, c)] * s2).sqrt()).collect();
    let predicted = &w * &beta;
    let final_residual = &y - &predicted;
    let rms = (0..n).map(|i| rms_of(&final_residual, i)).collect();
    let torques = samples
        .iter()
        .enumerate()
        .map(|(s, x)| {
            let known: Vec<f64> = (0..n).map(|i| x.tau[i] - y[s * n + i]).collect();
            (x.tau.clone(), (0..n).map(|i| predicted[s * n + i] + known[i]).collect())
        })
        .collect();
    Ok(Fit { beta: beta.as_slice().to_vec(), std_error, rms, rms_measured, condition, torques })
}
