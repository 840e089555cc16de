//! A picture of a run (plotters' SVG backend): the joint angles against the controller's
//! references, the motor torques, the ground force, the foot's path and the kinetic energy.

use crate::Sample;
use plotters::prelude::*;

/// One series: its name, points, colour (an index) and whether it is a reference (drawn thin).
type Series = (String, Vec<(f64, f64)>, usize, bool);

/// One panel: a title, the x axis' label and the series.
struct Panel {
    title: String,
    x_label: &'static str,
    series: Vec<Series>,
}

const COLOURS: [RGBColor; 7] = [RED, BLUE, GREEN, MAGENTA, CYAN, BLACK, RGBColor(255, 140, 0)];

fn range(points: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = points.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !(lo.is_finite() && hi.is_finite()) {
        return 0.0..1.0;
    }
    let pad = 0.05 * (hi - lo).max(1e-9);
    (lo - pad)..(hi + pad)
}

/// The SVG text of the run `samples` (at most about 600 points per series are drawn: a long
/// run is thinned evenly), titled `title`; the foot's path is drawn in the world's first and
/// third axes (forward and vertical in the specs' frames).
pub fn svg<const N: usize>(samples: &[Sample<N>], title: &str) -> Result<String, String> {
    let stride = samples.len().div_ceil(600).max(1);
    let thin: Vec<&Sample<N>> = samples.iter().step_by(stride).collect();
    let over_t =
        |f: &dyn Fn(&Sample<N>) -> f64| -> Vec<(f64, f64)> { thin.iter().map(|s| (s.t, f(s))).collect() };
    let mut angles = Vec::new();
    for i in 0..N {
        angles.push((format!("q{}", i + 1), over_t(&|s| s.state.q[i]), i, false));
        if thin.iter().all(|s| s.reference.is_some()) {
            let r = over_t(&|s| s.reference.map_or(f64::NAN, |r| r[i]));
            angles.push((format!("q{} reference", i + 1), r, i, true));
        }
    }
    let torques = (0..N).map(|i| (format!("τ{}", i + 1), over_t(&|s| s.tau[i]), i, false)).collect();
    let force = ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(k, a)| (format!("F{a}"), over_t(&|s| s.ground_force[k]), k, false))
        .collect();
    let path = vec![("foot".to_string(), thin.iter().map(|s| (s.foot[0], s.foot[2])).collect(), 0, false)];
    let energy = vec![("½ q̇ᵀ H q̇".to_string(), over_t(&|s| s.kinetic_energy), 0, false)];
    let panels = [
        Panel { title: "joint angles, rad (thin: references)".into(), x_label: "t, s", series: angles },
        Panel { title: "motor torques, N·m".into(), x_label: "t, s", series: torques },
        Panel { title: "ground force on the foot, world, N".into(), x_label: "t, s", series: force },
        Panel { title: "foot path, world axes 1 and 3, m".into(), x_label: "axis 1, m", series: path },
        Panel { title: "kinetic energy relative to the body, J".into(), x_label: "t, s", series: energy },
    ];
    draw(&panels, title)
}

/// The panels drawn one under the other: not generic over the joint count, so that plotters'
/// code is compiled once, not once per leg.
fn draw(panels: &[Panel], title: &str) -> Result<String, String> {
    let mut text = String::new();
    let failed = |e: &dyn std::fmt::Display| format!("plot: {e}");
    {
        let root =
            SVGBackend::with_string(&mut text, (960, 60 + 230 * panels.len() as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| failed(&e))?;
        let root = root.titled(title, ("sans-serif", 18)).map_err(|e| failed(&e))?;
        for (area, panel) in root.split_evenly((panels.len(), 1)).iter().zip(panels) {
            let xs = range(panel.series.iter().flat_map(|(_, p, _, _)| p.iter().map(|(x, _)| *x)));
            let ys = range(panel.series.iter().flat_map(|(_, p, _, _)| p.iter().map(|(_, y)| *y)));
            let mut chart = ChartBuilder::on(area)
                .margin(8)
                .caption(&panel.title, ("sans-serif", 14))
                .x_label_area_size(28)
                .y_label_area_size(64)
                .build_cartesian_2d(xs, ys)
                .map_err(|e| failed(&e))?;
            chart.configure_mesh().x_desc(panel.x_label).draw().map_err(|e| failed(&e))?;
            for (name, points, colour, reference) in &panel.series {
                let c = COLOURS[colour % COLOURS.len()];
                let style = if *reference { c.mix(0.45).stroke_width(1) } else { c.stroke_width(2) };
                chart
                    .draw_series(LineSeries::new(
                        points.iter().copied().filter(|(_, y)| y.is_finite()),
                        style,
                    ))
                    .map_err(|e| failed(&e))?
                    .label(name.clone())
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], c));
            }
            chart
                .configure_series_labels()
                .border_style(BLACK)
                .background_style(WHITE.mix(0.8))
                .draw()
                .map_err(|e| failed(&e))?;
        }
        root.present().map_err(|e| failed(&e))?;
    }
    Ok(text)
}
