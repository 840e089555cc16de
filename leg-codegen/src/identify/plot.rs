//! A picture of an identification: per joint, the measured torques and those the identified
//! parameters predict, over the samples (plotters' SVG backend).

use super::fit::Fit;
use crate::Error;
use plotters::prelude::*;

/// The SVG text of `fit`'s measured and predicted torques, one panel per joint.
pub fn svg(fit: &Fit, title: &str) -> Result<String, Error> {
    let n = fit.torques.first().map_or(0, |(m, _)| m.len());
    let mut text = String::new();
    let failed = |e: &dyn std::fmt::Display| Error::Identification { message: format!("plot: {e}") };
    {
        let root = SVGBackend::with_string(&mut text, (960, 60 + 220 * n as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| failed(&e))?;
        let root = root.titled(title, ("sans-serif", 18)).map_err(|e| failed(&e))?;
        for (j, area) in root.split_evenly((n.max(1), 1)).iter().enumerate().take(n) {
            let measured: Vec<(f64, f64)> =
                fit.torques.iter().enumerate().map(|(k, (m, _))| (k as f64, m[j])).collect();
            let predicted: Vec<(f64, f64)> =
                fit.torques.iter().enumerate().map(|(k, (_, p))| (k as f64, p[j])).collect();
            let (lo, hi) = measured
                .iter()
                .chain(&predicted)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &(_, v)| (a.min(v), b.max(v)));
            let pad = 0.05 * (hi - lo).max(1e-9);
            let mut chart = ChartBuilder::on(area)
                .margin(8)
                .caption(
                    format!(
                        "joint {}: residual RMS {:.3e} N·m of {:.3e}",
                        j + 1,
                        fit.rms[j],
                        fit.rms_measured[j]
                    ),
                    ("sans-serif", 14),
                )
                .x_label_area_size(28)
                .y_label_area_size(60)
                .build_cartesian_2d(0.0..fit.torques.len().max(1) as f64, (lo - pad)..(hi + pad))
                .map_err(|e| failed(&e))?;
            chart.configure_mesh().x_desc("sample").y_desc("τ, N·m").draw().map_err(|e| failed(&e))?;
            chart
                .draw_series(LineSeries::new(measured, &BLACK))
                .map_err(|e| failed(&e))?
                .label("measured")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLACK));
            chart
                .draw_series(LineSeries::new(predicted, &RED))
                .map_err(|e| failed(&e))?
                .label("predicted")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], RED));
            chart.configure_series_labels().border_style(BLACK).draw().map_err(|e| failed(&e))?;
        }
        root.present().map_err(|e| failed(&e))?;
    }
    Ok(text)
}
