//! SVG plots of maneuver results: stacked time histories, Bode diagrams and x–y plots
//! (e.g. lateral acceleration against steering-wheel angle, seed Fig. 13).
//!
//! Plots are drawn with `plotters`' SVG backend, which writes text as `<text>` elements: no
//! font files are read, so plotting works on a machine without system fonts (the viewer
//! chooses the sans-serif face). Every axis carries its quantity and unit.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

const PANEL_HEIGHT: u32 = 300;
const WIDTH: u32 = 1200;
const LINE_COLOR: RGBColor = RGBColor(0, 90, 181);
/// Line colours in order (blue, vermilion, green, black: distinguishable in colour-blind
/// viewing and in greyscale print).
const PALETTE: [RGBColor; 4] = [
    LINE_COLOR,
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(0, 0, 0),
];
const FONT: &str = "sans-serif";

#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("{path}: {message}")]
    Input { path: PathBuf, message: String },
    #[error("{path}: drawing failed: {message}")]
    Drawing { path: PathBuf, message: String },
}

/// One signal of a time-history plot: `(label, unit, samples)`.
pub type Series<'a> = (&'a str, &'a str, &'a [f64]);

/// Stacked panels, one per series, over the shared time axis `t` (s).
pub fn time_histories(
    path: &Path,
    title: &str,
    t: &[f64],
    series: &[Series<'_>],
) -> Result<(), PlotError> {
    let lines: Vec<[Line<'_>; 1]> = series
        .iter()
        .map(|&(label, _, y)| [Line { name: label, t, y }])
        .collect();
    let panels: Vec<Panel<'_>> = series
        .iter()
        .zip(&lines)
        .map(|(&(label, unit, _), lines)| Panel {
            label,
            unit,
            lines: lines.as_slice(),
        })
        .collect();
    compared_histories(path, title, &panels)
}

/// One line of a panel, on its own time axis (a simulation and a measurement are usually
/// sampled differently).
#[derive(Debug, Clone, Copy)]
pub struct Line<'a> {
    /// Legend entry, e.g. "Simulation" or "Measured".
    pub name: &'a str,
    /// s.
    pub t: &'a [f64],
    pub y: &'a [f64],
}

/// A panel of lines of one quantity.
#[derive(Debug, Clone, Copy)]
pub struct Panel<'a> {
    pub label: &'a str,
    pub unit: &'a str,
    pub lines: &'a [Line<'a>],
}

/// Stacked panels with several lines each over a common time axis (the union of the lines'
/// spans): simulation against measurement, as the seed's Figs. 5–16.
pub fn compared_histories(path: &Path, title: &str, panels: &[Panel<'_>]) -> Result<(), PlotError> {
    let input = |message: String| PlotError::Input {
        path: path.to_path_buf(),
        message,
    };
    if panels.is_empty() || panels.iter().any(|p| p.lines.is_empty()) {
        return Err(input(
            "nothing to plot: no panel, or a panel without lines".into(),
        ));
    }
    for panel in panels {
        for line in panel.lines {
            check_samples(path, "t", line.t)?;
            if line.y.len() != line.t.len() {
                return Err(input(format!(
                    "{} '{}' has {} samples but its time axis has {}",
                    panel.label,
                    line.name,
                    line.y.len(),
                    line.t.len()
                )));
            }
            check_samples(path, line.name, line.y)?;
        }
    }
    let times: Vec<f64> = panels
        .iter()
        .flat_map(|p| p.lines.iter().flat_map(|l| l.t.iter().copied()))
        .collect();
    let time_range = padded_range(&times, 0.0);
    let drawing = drawing_error(path);
    let height = PANEL_HEIGHT * panels.len() as u32 + 50;
    let root = SVGBackend::new(path, (WIDTH, height)).into_drawing_area();
    root.fill(&WHITE).map_err(&drawing)?;
    let root = root.titled(title, (FONT, 24)).map_err(&drawing)?;
    for (area, panel) in root.split_evenly((panels.len(), 1)).iter().zip(panels) {
        let values: Vec<f64> = panel
            .lines
            .iter()
            .flat_map(|l| l.y.iter().copied())
            .collect();
        let y_range = padded_range(&values, 0.05);
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(time_range.clone(), y_range)
            .map_err(&drawing)?;
        chart
            .configure_mesh()
            .x_desc("Time [s]")
            .y_desc(format!("{} [{}]", panel.label, panel.unit))
            .axis_desc_style((FONT, 18))
            .label_style((FONT, 15))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(&drawing)?;
        for (k, line) in panel.lines.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            draw_line(&mut chart, line.t, line.y, line.name, color).map_err(&drawing)?;
        }
        legend(&mut chart).map_err(&drawing)?;
    }
    root.present().map_err(&drawing)
}

/// A Bode diagram: gain (output/input, drawn in dB) and phase (deg) against frequency (Hz) on
/// a logarithmic axis.
pub fn bode(
    path: &Path,
    title: &str,
    f: &[f64],
    gain: &[f64],
    phase_deg: &[f64],
) -> Result<(), PlotError> {
    let input = |message: String| PlotError::Input {
        path: path.to_path_buf(),
        message,
    };
    check_samples(path, "frequency", f)?;
    check_samples(path, "gain", gain)?;
    check_samples(path, "phase", phase_deg)?;
    if gain.len() != f.len() || phase_deg.len() != f.len() {
        return Err(input(format!(
            "{} frequencies, {} gains and {} phases: the lengths differ",
            f.len(),
            gain.len(),
            phase_deg.len()
        )));
    }
    if let Some(k) = f.iter().position(|&v| v <= 0.0) {
        return Err(input(format!(
            "frequency[{k}] = {} Hz is not positive",
            f[k]
        )));
    }
    if f.windows(2).any(|w| w[1] <= w[0]) {
        return Err(input("frequencies must increase strictly".into()));
    }
    if let Some(k) = gain.iter().position(|&g| g <= 0.0) {
        return Err(input(format!("gain[{k}] = {} has no dB value", gain[k])));
    }
    let gain_db: Vec<f64> = gain.iter().map(|g| 20.0 * g.log10()).collect();
    let drawing = drawing_error(path);
    let root = SVGBackend::new(path, (WIDTH, 2 * PANEL_HEIGHT + 90)).into_drawing_area();
    root.fill(&WHITE).map_err(&drawing)?;
    let root = root.titled(title, (FONT, 24)).map_err(&drawing)?;
    // Padding the decade ends keeps an exact power of ten (0.1 Hz) a labelled key point after
    // round-off in plotters' log axis.
    let (f0, f1) = (f[0] / 1.05, f[f.len() - 1] * 1.05);
    let panels = root.split_evenly((2, 1));
    for (panel, (y, description)) in panels.iter().zip([
        (gain_db.as_slice(), "Gain [dB]"),
        (phase_deg, "Phase [deg]"),
    ]) {
        let mut chart = ChartBuilder::on(panel)
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d((f0..f1).log_scale(), padded_range(y, 0.05))
            .map_err(&drawing)?;
        chart
            .configure_mesh()
            .x_labels(30)
            .x_label_formatter(&decade_label)
            .x_desc("Frequency [Hz]")
            .y_desc(description)
            .axis_desc_style((FONT, 18))
            .label_style((FONT, 15))
            .draw()
            .map_err(&drawing)?;
        draw_line(&mut chart, f, y, description, LINE_COLOR).map_err(&drawing)?;
    }
    root.present().map_err(&drawing)
}

/// `y` against `x`, axis descriptions with units given by the caller
/// (e.g. `"Steering-wheel angle [deg]"`).
pub fn xy(
    path: &Path,
    title: &str,
    x_label: &str,
    x: &[f64],
    y_label: &str,
    y: &[f64],
) -> Result<(), PlotError> {
    check_samples(path, x_label, x)?;
    check_samples(path, y_label, y)?;
    if x.len() != y.len() {
        return Err(PlotError::Input {
            path: path.to_path_buf(),
            message: format!("{} x samples but {} y samples", x.len(), y.len()),
        });
    }
    let drawing = drawing_error(path);
    let root = SVGBackend::new(path, (900, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(&drawing)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, (FONT, 24))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(padded_range(x, 0.05), padded_range(y, 0.05))
        .map_err(&drawing)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .axis_desc_style((FONT, 18))
        .label_style((FONT, 15))
        .draw()
        .map_err(&drawing)?;
    chart
        .draw_series(LineSeries::new(
            x.iter().zip(y).map(|(a, b)| (*a, *b)),
            LINE_COLOR.stroke_width(2),
        ))
        .map_err(&drawing)?;
    root.present().map_err(&drawing)
}

/// Labels the 1, 2, 5 multiples of each decade of a log-frequency axis ("0.1", "0.2", "0.5",
/// "1", ...) and leaves the other key points as unlabelled ticks.
fn decade_label(value: &f64) -> String {
    let mut exponent = value.log10().floor();
    let mantissa = value / 10f64.powf(exponent);
    let mut nearest = mantissa.round();
    if (mantissa - nearest).abs() > 1e-6 * nearest || ![1.0, 2.0, 5.0, 10.0].contains(&nearest) {
        return String::new();
    }
    if nearest == 10.0 {
        (nearest, exponent) = (1.0, exponent + 1.0);
    }
    let decimals = (-exponent).max(0.0) as usize;
    format!("{:.*}", decimals, nearest * 10f64.powf(exponent))
}

/// At least two samples, all finite.
fn check_samples(path: &Path, name: &str, x: &[f64]) -> Result<(), PlotError> {
    let input = |message: String| PlotError::Input {
        path: path.to_path_buf(),
        message,
    };
    if x.len() < 2 {
        return Err(input(format!(
            "'{name}' has {} samples, at least 2 needed",
            x.len()
        )));
    }
    match x.iter().position(|v| !v.is_finite()) {
        Some(k) => Err(input(format!("'{name}'[{k}] = {} is not finite", x[k]))),
        None => Ok(()),
    }
}

/// `[min, max]` widened by `fraction` of the span on each side; a constant signal gets a band
/// of ±5 % of its magnitude (±1 for zero) so its axis still has ticks.
fn padded_range(x: &[f64], fraction: f64) -> std::ops::Range<f64> {
    let lo = x.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let span = hi - lo;
    if span > 1e-12 * lo.abs().max(hi.abs()) {
        (lo - fraction * span)..(hi + fraction * span)
    } else {
        let half = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        (lo - half)..(hi + half)
    }
}

fn drawing_error<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> PlotError + '_ {
    move |e| PlotError::Drawing {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

type Chart<'a, 'b, X> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<X, plotters::coord::types::RangedCoordf64>>;

/// One labelled line in `chart`.
fn draw_line<X>(
    chart: &mut Chart<'_, '_, X>,
    x: &[f64],
    y: &[f64],
    name: &str,
    color: RGBColor,
) -> Result<(), DrawingAreaErrorKind<std::io::Error>>
where
    X: Ranged<ValueType = f64>,
{
    chart
        .draw_series(LineSeries::new(
            x.iter().zip(y).map(|(a, b)| (*a, *b)),
            color.stroke_width(2),
        ))?
        .label(name)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    Ok(())
}

fn legend<'a, 'b: 'a, X>(
    chart: &mut Chart<'a, 'b, X>,
) -> Result<(), DrawingAreaErrorKind<std::io::Error>>
where
    X: Ranged<ValueType = f64>,
{
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font((FONT, 16))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn output(name: &str) -> PathBuf {
        std::env::temp_dir().join(format!("vdyn-plot-{}-{name}.svg", std::process::id()))
    }

    /// The file is one `<svg ...> ... </svg>` document and contains every `needle`.
    fn assert_svg_with(path: &Path, needles: &[&str]) {
        let text = std::fs::read_to_string(path).expect("svg written");
        let body = text.trim();
        assert!(body.starts_with("<svg"), "{}", &body[..body.len().min(80)]);
        assert!(body.ends_with("</svg>"));
        assert_eq!(body.matches("<svg").count(), 1);
        for needle in needles {
            assert!(
                text.contains(needle),
                "{needle} missing from {}",
                path.display()
            );
        }
        std::fs::remove_file(path).expect("cleanup");
    }

    #[test]
    fn time_histories_have_one_labelled_panel_per_signal() {
        let t: Vec<f64> = (0..500).map(|k| 0.01 * k as f64).collect();
        let yaw: Vec<f64> = t.iter().map(|t| 0.3 * (1.0 - (-t / 0.2).exp())).collect();
        let ay: Vec<f64> = yaw.iter().map(|r| 22.2 * r).collect();
        let path = output("time");
        time_histories(
            &path,
            "Step steer 80 km/h",
            &t,
            &[
                ("Yaw rate", "rad/s", &yaw),
                ("Lateral acceleration", "m/s²", &ay),
            ],
        )
        .expect("plot");
        assert_svg_with(
            &path,
            &[
                "Step steer 80 km/h",
                "Yaw rate [rad/s]",
                "Lateral acceleration [m/s²]",
                "Time [s]",
                "<polyline",
            ],
        );
    }

    #[test]
    fn simulation_and_measurement_share_a_panel() {
        let t_sim: Vec<f64> = (0..=600).map(|k| 0.005 * k as f64).collect();
        let t_meas: Vec<f64> = (0..=150).map(|k| 0.02 * k as f64).collect();
        let response = |t: &f64| 0.25 * (1.0 - (-t / 0.3).exp());
        let sim: Vec<f64> = t_sim.iter().map(response).collect();
        let meas: Vec<f64> = t_meas.iter().map(|t| 1.03 * response(t)).collect();
        let lines = [
            Line {
                name: "Simulation",
                t: &t_sim,
                y: &sim,
            },
            Line {
                name: "Measured",
                t: &t_meas,
                y: &meas,
            },
        ];
        let panel = Panel {
            label: "Yaw rate",
            unit: "rad/s",
            lines: &lines,
        };
        let path = output("compared");
        compared_histories(&path, "Step steer 50 km/h, 21 deg", &[panel]).expect("plot");
        assert_svg_with(&path, &["Simulation", "Measured", "Yaw rate [rad/s]"]);
        let mismatched = [Line {
            name: "Measured",
            t: &t_meas,
            y: &sim,
        }];
        let bad = Panel {
            label: "Yaw rate",
            unit: "rad/s",
            lines: &mismatched,
        };
        assert!(matches!(
            compared_histories(&path, "x", &[bad]),
            Err(PlotError::Input { .. })
        ));
    }

    #[test]
    fn bode_has_gain_and_phase_panels_on_a_log_axis() {
        let f: Vec<f64> = (0..40).map(|k| 0.1 * 1.1f64.powi(k)).collect();
        let gain: Vec<f64> = f
            .iter()
            .map(|f| 0.3 / (1.0 + (f / 2.0).powi(2)).sqrt())
            .collect();
        let phase: Vec<f64> = f.iter().map(|f| -(f / 2.0).atan().to_degrees()).collect();
        let path = output("bode");
        bode(&path, "Yaw rate / SWA", &f, &gain, &phase).expect("plot");
        assert_svg_with(
            &path,
            &[
                "Yaw rate / SWA",
                "Gain [dB]",
                "Phase [deg]",
                "Frequency [Hz]",
            ],
        );
    }

    #[test]
    fn xy_plot_with_units() {
        let swa: Vec<f64> = (0..200).map(|k| 0.5 * k as f64).collect();
        let ay: Vec<f64> = swa.iter().map(|s| 8.0 * (s / 60.0).tanh()).collect();
        let path = output("xy");
        xy(
            &path,
            "Ramp steer 80 km/h",
            "Steering-wheel angle [deg]",
            &swa,
            "Lateral acceleration [m/s²]",
            &ay,
        )
        .expect("plot");
        assert_svg_with(
            &path,
            &[
                "Ramp steer 80 km/h",
                "Steering-wheel angle [deg]",
                "Lateral acceleration [m/s²]",
            ],
        );
    }

    #[test]
    fn log_axis_labels_are_the_1_2_5_sequence() {
        let labels: Vec<String> = [0.1, 0.2, 0.3, 0.5, 0.9999999999, 1.0, 2.0, 4.0, 10.0, 50.0]
            .iter()
            .map(decade_label)
            .collect();
        assert_eq!(
            labels,
            ["0.1", "0.2", "", "0.5", "1", "1", "2", "", "10", "50"]
        );
    }

    #[test]
    fn constant_signals_still_plot() {
        let t = [0.0, 1.0, 2.0];
        let zero = [0.0; 3];
        let path = output("constant");
        time_histories(&path, "flat", &t, &[("Roll", "rad", &zero)]).expect("plot");
        assert_svg_with(&path, &["Roll [rad]"]);
    }

    #[test]
    fn bad_inputs_are_errors_and_write_nothing() {
        let path = output("bad");
        let t = [0.0, 1.0, 2.0];
        let short = [1.0, 2.0];
        assert!(matches!(
            time_histories(&path, "x", &t, &[("a", "m", &short)]),
            Err(PlotError::Input { .. })
        ));
        assert!(matches!(
            time_histories(&path, "x", &t, &[]),
            Err(PlotError::Input { .. })
        ));
        let nan = [0.0, f64::NAN, 1.0];
        assert!(matches!(
            xy(&path, "x", "a", &t, "b", &nan),
            Err(PlotError::Input { .. })
        ));
        assert!(matches!(
            bode(&path, "x", &[0.0, 1.0], &[1.0, 1.0], &[0.0, 0.0]),
            Err(PlotError::Input { .. })
        ));
        assert!(matches!(
            bode(&path, "x", &[0.1, 1.0], &[1.0, 0.0], &[0.0, 0.0]),
            Err(PlotError::Input { .. })
        ));
        assert!(!path.exists());
    }
}
