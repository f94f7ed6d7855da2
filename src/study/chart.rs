//! `derivcheck chart`: SVG charts (plotters) of cost against accuracy, the fd V curve, and
//! the stability regimes.

use super::methods::cost::{chart_scene, cost_and_accuracy, step_sweep, v_curve};
use super::methods::regimes::{self, Regime};
use super::methods::{COMPARED, Outcome};
use crate::diff::Method;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Values at or below this are drawn at it (a log axis has no 0).
const DRAWN_ZERO: f64 = 1e-17;

struct Series {
    name: String,
    points: Vec<(f64, f64)>,
    color: RGBColor,
    line: bool,
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(90, 90, 90),
];

fn color(m: Method) -> RGBColor {
    match m {
        Method::Analytic => COLORS[0],
        Method::Dual => COLORS[5],
        Method::FdCentral => COLORS[1],
        Method::FdFivePoint => COLORS[2],
        Method::FdRichardson => COLORS[3],
    }
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        values.filter(|v| v.is_finite() && *v > 0.0).fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    if lo > hi { (1e-17, 1.0) } else { (lo / 3.0, hi * 3.0) }
}

type Draw = Result<(), Box<dyn std::error::Error>>;

/// A log–log chart; `vlines` are marked steps, `hline` the rounding floor, `named` the
/// points where a method returned a named error (drawn as triangles on the top edge).
fn log_log(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    vlines: &[(f64, String, RGBColor)],
    hline: Option<(f64, String)>,
    named: &[(f64, String, RGBColor)],
) -> Draw {
    let root = SVGBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    log_log_on(&root, title, (x_label, y_label), series, vlines, hline, named, None)?;
    root.present()?;
    Ok(())
}

/// The ranges of a log–log chart's axes, ((x0, x1), (y0, y1)).
type Bounds = ((f64, f64), (f64, f64));

/// `log_log` on a part of a drawing (a panel), its axes spanning `bounds` if given (panels
/// side by side share them, so that their lines compare), else its own data.
#[allow(clippy::too_many_arguments)]
fn log_log_on(
    root: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    title: &str,
    (x_label, y_label): (&str, &str),
    series: &[Series],
    vlines: &[(f64, String, RGBColor)],
    hline: Option<(f64, String)>,
    named: &[(f64, String, RGBColor)],
    bounds: Option<Bounds>,
) -> Draw {
    let xs = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .chain(vlines.iter().map(|v| v.0))
        .chain(named.iter().map(|n| n.0));
    let ys = series.iter().flat_map(|s| s.points.iter().map(|p| p.1)).chain(hline.iter().map(|h| h.0));
    let ((x0, x1), (y0, y1)) = bounds.unwrap_or_else(|| (range(xs), range(ys)));
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&|x| format!("{x:.0e}"))
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .draw()?;
    for s in series {
        let c = s.color;
        let pts: Vec<(f64, f64)> =
            s.points.iter().filter(|p| p.0 > 0.0 && p.1.is_finite()).map(|&(x, y)| (x, y.max(y0))).collect();
        if s.line {
            chart
                .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))?
                .label(s.name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
            chart.draw_series(pts.iter().map(|p| Circle::new(*p, 3, c.filled())))?;
        } else {
            chart
                .draw_series(pts.iter().map(|p| Circle::new(*p, 6, c.filled())))?
                .label(s.name.clone())
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, c.filled()));
        }
    }
    for (x, label, c) in vlines {
        let c = *c;
        chart
            .draw_series(LineSeries::new(vec![(*x, y0), (*x, y1)], c.stroke_width(1)))?
            .label(label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
    }
    if let Some((y, label)) = hline {
        chart
            .draw_series(LineSeries::new(vec![(x0, y), (x1, y)], BLACK.stroke_width(1)))?
            .label(label)
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    }
    if !named.is_empty() {
        for (x, label, c) in named {
            let c = *c;
            chart
                .draw_series(std::iter::once(TriangleMarker::new((*x, y1 / 1.5), 6, c.filled())))?
                .label(label.clone())
                .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 5, c.filled()));
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::LowerRight)
        .draw()?;
    Ok(())
}

fn regime_chart(dir: &Path, r: &Regime) -> Result<PathBuf, Box<dyn std::error::Error>> {
    let path = dir.join(format!("stability-{}.svg", r.name));
    // Signed parameters (the knots): plot |x|, inside and outside as separate series.
    let signed = r.points.iter().any(|p| p.x < 0.0);
    let mut series = Vec::new();
    let mut named = Vec::new();
    for (mi, &m) in COMPARED.iter().enumerate() {
        for side in if signed { vec![-1.0, 1.0] } else { vec![1.0] } {
            let pts: Vec<(f64, f64)> = r
                .points
                .iter()
                .filter(|p| !signed || p.x * side > 0.0 || (p.x == 0.0 && side < 0.0))
                .filter_map(|p| {
                    let o = p.outcomes.as_ref().ok()?;
                    match &o[mi].1 {
                        Outcome::Value { error, .. } => {
                            Some((if p.x == 0.0 { DRAWN_ZERO * 10.0 } else { p.x.abs() }, error.max(DRAWN_ZERO)))
                        }
                        Outcome::Named(_) => None,
                    }
                })
                .collect();
            let name = if signed {
                format!("{} ({})", m.name(), if side < 0.0 { "inside" } else { "outside" })
            } else {
                m.name().to_string()
            };
            let mut c = color(m);
            if side > 0.0 && signed {
                c = RGBColor(c.0 / 2, c.1 / 2, c.2 / 2);
            }
            series.push(Series { name, points: pts, color: c, line: true });
        }
        if let Some(p) = r
            .points
            .iter()
            .filter(|p| p.x.is_finite())
            .find(|p| p.outcomes.as_ref().is_ok_and(|o| matches!(o[mi].1, Outcome::Named(_))))
        {
            let Ok(o) = &p.outcomes else { unreachable!() };
            let Outcome::Named(e) = &o[mi].1 else { unreachable!() };
            let short: String = e.split(':').next().unwrap_or(e).chars().take(48).collect();
            named.push((
                if p.x == 0.0 { DRAWN_ZERO * 10.0 } else { p.x.abs() },
                format!("{} from here on: {short}", m.name()),
                color(m),
            ));
        }
    }
    let floor = Series {
        name: "rounding bound of the reference".into(),
        points: r
            .points
            .iter()
            .filter(|p| p.floor > 0.0 && p.x.is_finite())
            .map(|p| (if p.x == 0.0 { DRAWN_ZERO * 10.0 } else { p.x.abs() }, p.floor))
            .collect(),
        color: BLACK,
        line: true,
    };
    series.push(floor);
    log_log(&path, r.title, r.x_label, r.y_label, &series, &[], None, &named)?;
    Ok(path)
}

/// Writes every chart into `dir`; returns the files written and the measured cost table.
pub fn write_all(dir: &Path) -> Result<(Vec<PathBuf>, String), Box<dyn std::error::Error>> {
    std::fs::create_dir_all(dir)?;
    let mut written = Vec::new();
    let (scene, points) = chart_scene();
    let (costs, floor) = cost_and_accuracy(&scene, &points, 0.2);
    let analytic_ns = costs.iter().find(|c| c.method == Method::Analytic).map_or(1.0, |c| c.ns_per_point);
    let mut table = format!(
        "{:<11} {:>12} {:>14} {:>13} {:>13}\n",
        "method", "ns/point", "× analytic", "median error", "max error"
    );
    for c in &costs {
        table += &format!(
            "{:<11} {:>12.0} {:>14.2} {:>13.1e} {:>13.1e}\n",
            c.method.name(),
            c.ns_per_point,
            c.ns_per_point / analytic_ns,
            c.median_error,
            c.max_error
        );
    }
    table += &format!("rounding bound of the reference (median): {floor:.1e}\n");
    let central_ns = costs.iter().find(|c| c.method == Method::FdCentral).map_or(1.0, |c| c.ns_per_point);
    let sweep = step_sweep(&scene, &points[..16]);
    let mut series = vec![Series {
        name: "fd-central over its step (×2⁻¹² … ×2¹²)".into(),
        points: sweep.iter().map(|(_, c, _)| (central_ns, c.max(DRAWN_ZERO))).collect(),
        color: RGBColor(255, 200, 150),
        line: false,
    }];
    series.extend(costs.iter().filter(|c| c.method != Method::Dual).map(|c| Series {
        name: format!("{} (median)", c.method.name()),
        points: vec![(c.ns_per_point, c.median_error.max(DRAWN_ZERO))],
        color: color(c.method),
        line: false,
    }));
    let path = dir.join("accuracy-vs-cost.svg");
    log_log(
        &path,
        "Accuracy against cost: ∇T on 1,000 particles, 64 points (dual is the reference)",
        "ns per point",
        "relative error of ∇T against dual",
        &series,
        &[],
        Some((floor, "rounding bound of the reference (32 ε × scale of the terms, median)".into())),
        &[],
    )?;
    written.push(path);

    let (rows, chosen_c, chosen_5) = v_curve(&scene, points[0], 1);
    let path = dir.join("fd-v-curve.svg");
    log_log(
        &path,
        "fd error against step (∂T/∂x at one point)",
        "step h / L",
        "relative error",
        &[
            Series {
                name: "central".into(),
                points: rows.iter().map(|r| (r.0, r.1.max(DRAWN_ZERO))).collect(),
                color: color(Method::FdCentral),
                line: true,
            },
            Series {
                name: "5-point".into(),
                points: rows.iter().map(|r| (r.0, r.2.max(DRAWN_ZERO))).collect(),
                color: color(Method::FdFivePoint),
                line: true,
            },
        ],
        &[
            (chosen_c, "central: chosen step ε^(1/3) L".into(), color(Method::FdCentral)),
            (chosen_5, "5-point: chosen step ε^(1/5) L".into(), color(Method::FdFivePoint)),
        ],
        None,
        &[],
    )?;
    written.push(path);
    for r in regimes::all() {
        written.push(regime_chart(dir, &r)?);
    }
    Ok((written, table))
}

/// Gubser flow's two charts: the largest relative error of T, ∂_μT (dual) and the normal
/// against h and against the cost per particle (the dual gradient's), one curve per h/Δ,
/// one panel per τ0 (on shared axes).
pub fn gubser_charts(dir: &Path, runs: &[super::gubser::Run]) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    std::fs::create_dir_all(dir)?;
    let mut tau0s: Vec<f64> = Vec::new();
    for r in runs {
        if !tau0s.contains(&r.tau0) {
            tau0s.push(r.tau0);
        }
    }
    let mut ratios: Vec<f64> = Vec::new();
    for r in runs {
        if !ratios.contains(&r.h_ratio) {
            ratios.push(r.h_ratio);
        }
    }
    let quantities: [(&str, fn(&super::gubser::Run) -> f64); 3] =
        [("T", |r| r.t.max_rel), ("∂T", |r| r.grad[1].max_rel), ("normal", |r| r.normal.max_rel)];
    let series = |x: fn(&super::gubser::Run) -> f64, tau0: f64| -> Vec<Series> {
        let mut out = Vec::new();
        for (qi, (name, y)) in quantities.iter().enumerate() {
            for (ri, &ratio) in ratios.iter().enumerate() {
                out.push(Series {
                    name: format!("{name}, h/Δ = {ratio}"),
                    points: runs
                        .iter()
                        .filter(|r| r.h_ratio == ratio && r.tau0 == tau0)
                        .map(|r| (x(r), y(r).max(DRAWN_ZERO)))
                        .collect(),
                    color: COLORS[(2 * qi + ri) % COLORS.len()],
                    line: true,
                });
            }
        }
        out
    };
    let panels = |path: &Path, title: &str, x_label: &str, x: fn(&super::gubser::Run) -> f64| -> Draw {
        let all: Vec<Series> = tau0s.iter().flat_map(|&t| series(x, t)).collect();
        let bounds = (
            range(all.iter().flat_map(|s| s.points.iter().map(|p| p.0))),
            range(all.iter().flat_map(|s| s.points.iter().map(|p| p.1))),
        );
        let labels = (x_label, "largest relative error");
        if tau0s.len() == 1 {
            let root = SVGBackend::new(path, (900, 600)).into_drawing_area();
            root.fill(&WHITE)?;
            let title = format!("{title} at τ0 = {}", tau0s[0]);
            log_log_on(&root, &title, labels, &series(x, tau0s[0]), &[], None, &[], None)?;
            return Ok(root.present()?);
        }
        let cols = tau0s.len().min(3);
        let rows = tau0s.len().div_ceil(cols);
        let root = SVGBackend::new(path, (600 * cols as u32, 40 + 450 * rows as u32)).into_drawing_area();
        root.fill(&WHITE)?;
        let body = root.titled(title, ("sans-serif", 24))?;
        for (area, &tau0) in body.split_evenly((rows, cols)).iter().zip(&tau0s) {
            log_log_on(area, &format!("τ0 = {tau0}"), labels, &series(x, tau0), &[], None, &[], Some(bounds))?;
        }
        Ok(root.present()?)
    };
    let mut written = Vec::new();
    let path = dir.join("gubser-error-vs-h.svg");
    panels(&path, "Gubser flow: SPH against the exact solution (largest error, r ≤ 1.2)", "h", |r| r.h)?;
    written.push(path);
    let path = dir.join("gubser-error-vs-cost.svg");
    panels(&path, "Gubser flow: error against cost", "ns per particle (dual gradient, 2 cores)", |r| {
        r.dual_ns_per_particle
    })?;
    written.push(path);
    Ok(written)
}

/// Which errata matter over an evolution: each erratum's ratio of its printed form's error
/// to SPH's against τ0, one line an equation. A ratio of 0 (Eq. 317 at τ0 = 1) has no place
/// on a log axis and is left out of its line; the legend says so.
pub fn gubser_errata_chart(
    dir: &Path,
    errata: &[super::gubser::Erratum],
) -> Result<PathBuf, Box<dyn std::error::Error>> {
    std::fs::create_dir_all(dir)?;
    let mut ids: Vec<&str> = Vec::new();
    for e in errata {
        if !ids.contains(&e.id.as_str()) {
            ids.push(&e.id);
        }
    }
    let series: Vec<Series> = ids
        .iter()
        .enumerate()
        .map(|(k, id)| {
            let rows = errata.iter().filter(|e| e.id == *id);
            let ratio = |e: &super::gubser::Erratum| e.printed_error / e.sph_error;
            let points: Vec<(f64, f64)> =
                rows.clone().map(|e| (e.tau0, ratio(e))).filter(|p| p.1.is_finite() && p.1 > 0.0).collect();
            let left_out: Vec<String> =
                rows.filter(|e| !(ratio(e).is_finite() && ratio(e) > 0.0)).map(|e| e.tau0.to_string()).collect();
            let name = if left_out.is_empty() {
                format!("Eq. {id}")
            } else {
                format!("Eq. {id} (0 at τ0 = {}, not drawn)", left_out.join(", "))
            };
            // Ten equations, six colours: the second round darker.
            let c = COLORS[k % COLORS.len()];
            let color = if k < COLORS.len() { c } else { RGBColor(c.0 / 2, c.1 / 2, c.2 / 2) };
            Series { name, points, color, line: true }
        })
        .collect();
    let path = dir.join("gubser-errata-vs-tau0.svg");
    log_log(
        &path,
        &format!(
            "Which errata matter over an evolution (Gubser flow, Δ = {}, h/Δ = {})",
            super::gubser::ERRATA_SPACING,
            super::gubser::ERRATA_H_RATIO
        ),
        "τ0",
        "printed form's error / SPH's error",
        &series,
        &[],
        Some((1.0, "ratio 1: the erratum as large as SPH's own error".into())),
        &[],
    )?;
    Ok(path)
}

/// A freeze-out surface audit: the elements in (x, y) coloured by the angle between the
/// written normal and the fitted plane's, beside each reading's histogram of angles.
pub fn surface_chart(
    path: &Path,
    elements: &[crate::surface::Element],
    audit: &crate::surface::Audit,
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (1300, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(620);
    let (x0, x1) = elements.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), e| (a.min(e.x), b.max(e.x)));
    let (y0, y1) = elements.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), e| (a.min(e.y), b.max(e.y)));
    let mut chart = ChartBuilder::on(&left)
        .caption("angle of the written normal to the surface (degrees)", ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart.configure_mesh().x_desc("x").y_desc("y").draw()?;
    // 0° blue through 5° green to ≥ 45° red (a log-like scale: small angles matter).
    let colour = |a: f64| {
        let t = ((a.max(0.05) / 0.05).ln() / (45.0f64 / 0.05).ln()).clamp(0.0, 1.0);
        RGBColor((255.0 * t) as u8, (160.0 * (1.0 - (2.0 * t - 1.0).abs())) as u8, (255.0 * (1.0 - t)) as u8)
    };
    chart.draw_series(elements.iter().zip(&audit.element_angle).map(|(e, a)| match a {
        Some(a) => Circle::new((e.x, e.y), 2, colour(*a).filled()),
        None => Circle::new((e.x, e.y), 3, BLACK.filled()),
    }))?;
    let mut hist = ChartBuilder::on(&right)
        .caption("angle to the fitted plane, by reading", ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..90.0f64, 0.0..1.0f64)?;
    hist.configure_mesh().x_desc("angle (degrees)").y_desc("fraction of elements per 2° bin (scaled)").draw()?;
    for (k, (name, _)) in crate::surface::READINGS.iter().enumerate() {
        let a = &audit.angles[k];
        let mut bins = [0usize; 45];
        for x in a {
            bins[((x / 2.0) as usize).min(44)] += 1;
        }
        let top = *bins.iter().max().unwrap_or(&1) as f64;
        let c = COLORS[k % COLORS.len()];
        let pts: Vec<(f64, f64)> =
            bins.iter().enumerate().map(|(b, &n)| (2.0 * b as f64 + 1.0, n as f64 / top.max(1.0))).collect();
        hist.draw_series(LineSeries::new(pts, c.stroke_width(2)))?
            .label(name.to_string())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    hist.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    root.present()?;
    Ok(())
}
