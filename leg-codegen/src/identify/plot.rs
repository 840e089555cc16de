//! Pictures of two series per joint (plotters' SVG backend): an identification's measured and
//! predicted torques, a design's torques before and after.

use super::fit::Fit;
use crate::Error;
use plotters::prelude::*;

/// One panel: a caption and two labelled series of (x, τ) points.
pub(crate) struct Panel {
    pub caption: String,
    pub a: (&'static str, Vec<(f64, f64)>),
    pub b: (&'static str, Vec<(f64, f64)>),
}

/// The SVG text of `panels`, one under the other: the first series black, the second red.
pub(crate) fn panels(title: &str, x_desc: &str, panels: &[Panel]) -> Result<String, String> {
    let n = panels.len();
    let mut text = String::new();
    let failed = |e: &dyn std::fmt::Display| e.to_string();
    {
        let root = SVGBackend::with_string(&mut text, (960, 60 + 220 * n as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| failed(&e))?;
        let root = root.titled(title, ("sans-serif", 18)).map_err(|e| failed(&e))?;
        for (panel, area) in panels.iter().zip(root.split_evenly((n.max(1), 1)).iter()) {
            let points = || panel.a.1.iter().chain(&panel.b.1);
            let (lo, hi) =
                points().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &(_, v)| (a.min(v), b.max(v)));
            let (x0, x1) =
                points().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &(x, _)| (a.min(x), b.max(x)));
            // A flat series (a joint that carries almost nothing) still gets a readable axis:
            // at least a milli-newton-metre high.
            let (mid, half) = ((hi + lo) / 2.0, ((hi - lo) / 2.0).max(5e-4));
            let (lo, hi) = (mid - half, mid + half);
            let pad = 0.05 * (hi - lo);
            let mut chart = ChartBuilder::on(area)
                .margin(8)
                .caption(&panel.caption, ("sans-serif", 14))
                .x_label_area_size(28)
                .y_label_area_size(60)
                .build_cartesian_2d(x0.min(x1)..x1.max(x0 + 1e-9), (lo - pad)..(hi + pad))
                .map_err(|e| failed(&e))?;
            chart.configure_mesh().x_desc(x_desc).y_desc("τ, N·m").draw().map_err(|e| failed(&e))?;
            for ((label, series), colour) in [(&panel.a, BLACK), (&panel.b, RED)] {
                chart
                    .draw_series(LineSeries::new(series.iter().copied(), &colour))
                    .map_err(|e| failed(&e))?
                    .label(*label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], colour));
            }
            chart.configure_series_labels().border_style(BLACK).draw().map_err(|e| failed(&e))?;
        }
        root.present().map_err(|e| failed(&e))?;
    }
    Ok(text)
}

/// The SVG text of `fit`'s measured and predicted torques, one panel per joint.
pub fn svg(fit: &Fit, title: &str) -> Result<String, Error> {
    let n = fit.torques.first().map_or(0, |(m, _)| m.len());
    // Which of a sample's (measured, predicted) pair.
    let series = |j: usize, predicted: bool| -> Vec<(f64, f64)> {
        fit.torques
            .iter()
            .enumerate()
            .map(|(k, (m, p))| (k as f64, if predicted { p[j] } else { m[j] }))
            .collect()
    };
    let list: Vec<Panel> = (0..n)
        .map(|j| Panel {
            caption: format!(
                "joint {}: residual RMS {:.3e} N·m of {:.3e}",
                j + 1,
                fit.rms[j],
                fit.rms_measured[j]
            ),
            a: ("measured", series(j, false)),
            b: ("predicted", series(j, true)),
        })
        .collect();
    panels(title, "sample", &list).map_err(|e| Error::Identification { message: format!("plot: {e}") })
}
