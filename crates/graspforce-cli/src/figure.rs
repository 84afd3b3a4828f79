//! The figures `graspforce plot` draws, with plotters: contact forces over time, and the
//! grasp in three orthographic views.

use graspforce::{ContactForce, Grasp};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::full_palette::{
    BLUE_700, GREEN_700, GREY_500, ORANGE_700, PURPLE_500, RED_700,
};
use std::path::Path;

/// One instant of a solved stream.
pub struct Instant {
    pub t: f64,
    pub sigma: f64,
    pub vertex: u32,
    pub forces: Vec<ContactForce>,
}

/// What the axes are measured in.
pub struct Units {
    pub force: String,
    pub length: String,
    pub time: String,
}

/// One colour per contact, distinct and dark enough on white.
const COLOURS: [RGBColor; 6] = [
    BLUE_700, RED_700, GREEN_700, ORANGE_700, PURPLE_500, GREY_500,
];

fn colour(i: usize) -> RGBColor {
    COLOURS[i % COLOURS.len()]
}

type Result<T> = std::result::Result<T, String>;

fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("drawing failed: {e:?}")
}

/// Draws with the backend the file name asks for (`.svg` or `.png`).
pub fn draw(
    path: &Path,
    size: (u32, u32),
    paint: impl Fn(DrawingArea<SVGBackend<'_>, Shift>) -> Result<()>,
    paint_png: impl Fn(DrawingArea<BitMapBackend<'_>, Shift>) -> Result<()>,
) -> Result<()> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("svg") => {
            let root = SVGBackend::new(path, size).into_drawing_area();
            paint(root.clone())?;
            root.present().map_err(err)
        }
        _ => {
            let root = BitMapBackend::new(path, size).into_drawing_area();
            paint_png(root.clone())?;
            root.present().map_err(err)
        }
    }
}

/// Contact forces over time: normal forces, tangential magnitudes against their friction
/// limits, and sigma with the instants where the solution vertex changes.
pub fn forces<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    grasp: &Grasp,
    series: &[Instant],
    units: &Units,
) -> Result<()> {
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(err)?;
    let (h, _) = (root.dim_in_pixel().1, 0);
    let (top, rest) = root.split_vertically(h * 38 / 100);
    let (middle, bottom) = rest.split_vertically(h * 34 / 100);
    let t0 = series.first().map_or(0.0, |s| s.t);
    let t1 = series.last().map_or(1.0, |s| s.t).max(t0 + 1e-9);
    let m = grasp.len();
    let tangential = |f: &ContactForce| f.local[1].hypot(f.local[2]);
    let fmax = series
        .iter()
        .flat_map(|s| s.forces.iter().map(|f| f.local[0]))
        .fold(0.0f64, f64::max)
        .max(1e-12)
        * 1.08;
    let tmax = series
        .iter()
        .flat_map(|s| {
            s.forces
                .iter()
                .zip(&grasp.contacts)
                .map(move |(f, c)| tangential(f).max(c.friction * f.local[0]))
        })
        .fold(0.0f64, f64::max)
        .max(1e-12)
        * 1.08;
    let time_label = format!("time [{}]", units.time);

    // Normal forces.
    let mut chart = panel(
        &top,
        "normal force of each contact",
        30,
        (t0, t1),
        fmax,
        &format!("f_n [{}]", units.force),
        &time_label,
    )?;
    for i in 0..m {
        let c = colour(i);
        let peak = series
            .iter()
            .map(|s| s.forces[i].local[0])
            .fold(0.0, f64::max);
        chart
            .draw_series(LineSeries::new(
                series.iter().map(|s| (s.t, s.forces[i].local[0])),
                c.stroke_width(2),
            ))
            .map_err(err)?
            .label(format!(
                "contact {} (f_max {} {}, peak {:.2})",
                i + 1,
                grasp.contacts[i].max_force,
                units.force,
                peak
            ))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(("sans-serif", 13))
        .draw()
        .map_err(err)?;

    // Tangential forces against the friction limit mu f_n.
    let mut chart = panel(
        &middle,
        "tangential force (solid) and its friction limit mu f_n (dashed)",
        30,
        (t0, t1),
        tmax,
        &format!("|f_t| [{}]", units.force),
        &time_label,
    )?;
    for (i, c) in grasp.contacts.iter().enumerate() {
        let col = colour(i);
        chart
            .draw_series(DashedLineSeries::new(
                series
                    .iter()
                    .map(|s| (s.t, c.friction * s.forces[i].local[0])),
                6,
                4,
                col.mix(0.7).stroke_width(1),
            ))
            .map_err(err)?;
        chart
            .draw_series(LineSeries::new(
                series.iter().map(|s| (s.t, tangential(&s.forces[i]))),
                col.stroke_width(2),
            ))
            .map_err(err)?;
    }

    // Sigma, and the solution vertex changes.
    let smax = series
        .iter()
        .map(|s| s.sigma)
        .fold(0.0, f64::max)
        .max(1e-12)
        * 1.1;
    let changes: Vec<f64> = series
        .windows(2)
        .filter(|w| w[0].vertex != w[1].vertex)
        .map(|w| w[1].t)
        .collect();
    let mut chart = panel(
        &bottom,
        &format!(
            "sigma = sum of f_n / f_max; grey ticks: the solution vertex changes ({} times)",
            changes.len()
        ),
        40,
        (t0, t1),
        smax,
        "sigma",
        &time_label,
    )?;
    chart
        .draw_series(
            changes.iter().map(|&t| {
                PathElement::new(vec![(t, 0.0), (t, smax * 0.12)], GREY_500.stroke_width(1))
            }),
        )
        .map_err(err)?;
    chart
        .draw_series(LineSeries::new(
            series.iter().map(|s| (s.t, s.sigma)),
            BLACK.stroke_width(2),
        ))
        .map_err(err)?;
    Ok(())
}

/// One panel of the force figure: time along x over `t`, `[0, ymax]` along y, with its
/// caption and mesh drawn.
fn panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    x_label_area: u32,
    t: (f64, f64),
    ymax: f64,
    y_desc: &str,
    x_desc: &str,
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>> {
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(x_label_area)
        .y_label_area_size(70)
        .caption(caption, ("sans-serif", 17))
        .build_cartesian_2d(t.0..t.1, 0.0..ymax)
        .map_err(err)?;
    chart
        .configure_mesh()
        .y_desc(y_desc)
        .x_desc(x_desc)
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    Ok(chart)
}

/// The grasp in three orthographic views: contact points, inward normals, the edges of
/// the linearized cones, and the contact forces of one instant when given.
pub fn views<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    grasp: &Grasp,
    forces: Option<&[ContactForce]>,
    units: &Units,
) -> Result<()> {
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 18)).map_err(err)?;
    let panels = root.split_evenly((1, 3));
    let spread = grasp
        .contacts
        .iter()
        .map(|c| c.position.iter().map(|x| x.abs()).fold(0.0, f64::max))
        .fold(0.0f64, f64::max)
        .max(1e-9);
    // Arrow lengths in the grasp's length unit: normals and cones a quarter of the spread,
    // forces up to half of it.
    let arrow = 0.25 * spread;
    let fpeak = forces
        .map(|fs| fs.iter().map(|f| norm(&f.object)).fold(0.0, f64::max))
        .unwrap_or(0.0)
        .max(1e-12);
    let half = spread * 1.45;
    let views = [
        ("front view (x right, z up)", 0usize, 2usize),
        ("top view (x right, y up)", 0, 1),
        ("side view (y right, z up)", 1, 2),
    ];
    let n = grasp.friction_sides;
    for (panel, (name, a, b)) in panels.iter().zip(views) {
        let axis = |i: usize| ["x", "y", "z"][i];
        let mut chart = ChartBuilder::on(panel)
            .margin(12)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .caption(name, ("sans-serif", 16))
            .build_cartesian_2d(-half..half, -half..half)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(format!("{} [{}]", axis(a), units.length))
            .y_desc(format!("{} [{}]", axis(b), units.length))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(err)?;
        for (i, c) in grasp.contacts.iter().enumerate() {
            let col = colour(i);
            let p = (c.position[a], c.position[b]);
            // Cone edges: n + mu (cos o + sin t), scaled to the arrow length.
            for j in 1..=n {
                let ang = std::f64::consts::TAU * j as f64 / n as f64;
                let e: Vec<f64> = (0..3)
                    .map(|k| {
                        c.normal[k]
                            + c.friction * (ang.cos() * c.tangent[k] + ang.sin() * c.bitangent[k])
                    })
                    .collect();
                let len = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
                let q = (p.0 + arrow * e[a] / len, p.1 + arrow * e[b] / len);
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![p, q],
                        col.mix(0.35).stroke_width(1),
                    )))
                    .map_err(err)?;
            }
            let tip = (p.0 + arrow * c.normal[a], p.1 + arrow * c.normal[b]);
            chart
                .draw_series(arrow_path(p, tip, BLACK.mix(0.55).stroke_width(1)))
                .map_err(err)?;
            if let Some(fs) = forces {
                let f = &fs[i].object;
                let s = 2.0 * arrow / fpeak;
                let tip = (p.0 + s * f[a], p.1 + s * f[b]);
                chart
                    .draw_series(arrow_path(p, tip, col.stroke_width(3)))
                    .map_err(err)?;
            }
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at(p)
                        + Circle::new((0, 0), 4, col.filled())
                        + Text::new(format!("{}", i + 1), (6, -16), ("sans-serif", 15)),
                ))
                .map_err(err)?;
        }
    }
    Ok(())
}

fn norm(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// A line from `p` to `q` with a two-stroke head at `q`.
fn arrow_path(p: (f64, f64), q: (f64, f64), style: ShapeStyle) -> Vec<PathElement<(f64, f64)>> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let len = dx.hypot(dy);
    if len == 0.0 {
        return Vec::new();
    }
    let (ux, uy) = (dx / len, dy / len);
    let h = 0.18 * len;
    let head = |s: f64| {
        (
            q.0 - h * (ux * 0.94 - s * uy * 0.34),
            q.1 - h * (uy * 0.94 + s * ux * 0.34),
        )
    };
    vec![
        PathElement::new(vec![p, q], style),
        PathElement::new(vec![head(1.0), q, head(-1.0)], style),
    ]
}
