//! The figures `graspforce plot` draws, with plotters: contact forces over time, and the
//! grasp in three orthographic views.

use crate::contact::is_soft;
use crate::num::Num;
use graspforce::{ContactForce, Grasp};
use image::ImageEncoder;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::drawing::DrawingAreaErrorKind;
use plotters::prelude::*;
use plotters::style::full_palette::{
    BLUE_700, GREEN_700, GREY_500, ORANGE_700, PURPLE_500, RED_700,
};
use plotters_backend::DrawingErrorKind;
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

/// A drawing error in words: what failed and what to do.
fn err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> String {
    match e {
        DrawingAreaErrorKind::BackendError(DrawingErrorKind::FontError(f)) => format!(
            "cannot draw text ({f}); the figure needs a sans-serif font: install one (for \
             example the DejaVu fonts) with fontconfig"
        ),
        // Figures are rendered in memory, so no file is involved here.
        DrawingAreaErrorKind::BackendError(DrawingErrorKind::DrawingError(b)) => {
            format!("the renderer failed: {b}")
        }
        DrawingAreaErrorKind::SharingError => {
            "the renderer was asked to draw twice at once".to_owned()
        }
        DrawingAreaErrorKind::LayoutError => "the panels do not fit the figure's size".to_owned(),
    }
}

/// The figure's format, from its file name's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Svg,
    Png,
}

impl Format {
    /// `.svg` or `.png`, in any case; `None` for anything else.
    pub fn of(path: &Path) -> Option<Format> {
        let e = path.extension()?.to_str()?;
        if e.eq_ignore_ascii_case("svg") {
            Some(Format::Svg)
        } else if e.eq_ignore_ascii_case("png") {
            Some(Format::Png)
        } else {
            None
        }
    }
}

/// Renders a figure of `size` pixels in memory and returns the file's bytes, so that the
/// caller writes it whole (and atomically) or not at all.
pub fn render(
    format: Format,
    size: (u32, u32),
    paint: impl Fn(DrawingArea<SVGBackend<'_>, Shift>) -> Result<()>,
    paint_png: impl Fn(DrawingArea<BitMapBackend<'_>, Shift>) -> Result<()>,
) -> Result<Vec<u8>> {
    match format {
        Format::Svg => {
            let mut text = String::new();
            {
                let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
                paint(root.clone())?;
                root.present().map_err(err)?;
            }
            Ok(text.into_bytes())
        }
        Format::Png => {
            let mut pixels = vec![0u8; size.0 as usize * size.1 as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area();
                paint_png(root.clone())?;
                root.present().map_err(err)?;
            }
            let mut png = Vec::new();
            image::codecs::png::PngEncoder::new(&mut png)
                .write_image(&pixels, size.0, size.1, image::ColorType::Rgb8)
                .map_err(|e| format!("cannot encode the PNG: {e}"))?;
            Ok(png)
        }
    }
}

/// One axis in plotted units: data divided by `scale`, a power of ten chosen so that the
/// plotted numbers stay near 1 to 10 000 whatever the data's magnitude (1e-300 or 1e308),
/// and a range of finite, non-zero width. Plotters computes its ticks from the range's
/// width and never finishes on an infinite or NaN one.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Axis {
    lo: f64,
    hi: f64,
    /// `10^exponent`.
    scale: f64,
    exponent: i32,
}

impl Axis {
    /// The power of ten that brings `magnitude` near 1, or 1 for moderate magnitudes.
    fn scale_for(magnitude: f64) -> (f64, i32) {
        if !(magnitude.is_finite() && magnitude > 0.0) || (1e-3..1e5).contains(&magnitude) {
            return (1.0, 0);
        }
        // Clamped so that 10^k stays a normal number.
        let k = (magnitude.log10().floor() as i32).clamp(-300, 308);
        (10f64.powi(k), k)
    }

    /// An axis from `lo` to `hi` (finite; widened when they are equal).
    fn span(lo: f64, hi: f64) -> Axis {
        let (scale, exponent) = Axis::scale_for(lo.abs().max(hi.abs()));
        let (mut l, mut h) = (lo / scale, hi / scale);
        if h - l <= 1e-12 * l.abs().max(h.abs()) {
            let c = 0.5 * l + 0.5 * h;
            let half = if c == 0.0 { 1.0 } else { 0.01 * c.abs() };
            (l, h) = (c - half, c + half);
        }
        Axis {
            lo: l,
            hi: h,
            scale,
            exponent,
        }
    }

    /// An axis from 0 to a little above `max` (finite, at least 0).
    fn up_to(max: f64, headroom: f64) -> Axis {
        let (scale, exponent) = Axis::scale_for(max);
        let h = max / scale * headroom;
        Axis {
            lo: 0.0,
            hi: if h > 0.0 { h } else { 1.0 },
            scale,
            exponent,
        }
    }

    /// A value in plotted units.
    fn at(&self, v: f64) -> f64 {
        v / self.scale
    }

    /// The axis description, with the factor its ticks are multiplied by.
    fn desc(&self, base: &str) -> String {
        if self.exponent == 0 {
            base.to_owned()
        } else {
            format!("{base} (ticks ×1e{})", self.exponent)
        }
    }
}

/// Refuses values a figure cannot show: the first non-finite one, by what it is.
fn finite(what: &str, values: impl IntoIterator<Item = (f64, f64)>) -> Result<()> {
    match values.into_iter().find(|(_, v)| !v.is_finite()) {
        None => Ok(()),
        Some((t, v)) => Err(format!(
            "{what} at t = {} is {}: too large to plot; give the wrenches in larger units \
             (kN instead of N)",
            Num(t),
            Num(v)
        )),
    }
}

/// `x` with four significant digits, with an exponent outside 0.001 .. 100000 (a label).
pub fn short(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !a.is_finite() {
        format!("{x}")
    } else if (1e-3..1e5).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.3e}")
    }
}

/// The Euclidean norm without overflow for components near `f64::MAX`.
fn norm(v: &[f64; 3]) -> f64 {
    let m = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    m * v.iter().map(|x| (x / m) * (x / m)).sum::<f64>().sqrt()
}

/// Contact forces over time: normal forces, tangential magnitudes against their friction
/// limits, the torsions of soft contacts against theirs (when the grasp has any), and sigma
/// with the instants where the solution vertex changes. `series` is in order of time.
pub fn forces<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    grasp: &Grasp,
    series: &[Instant],
    units: &Units,
) -> Result<()> {
    let m = grasp.len();
    let tangential = |f: &ContactForce| f.local[1].hypot(f.local[2]);
    let each = |v: &dyn Fn(&Instant, usize) -> f64| {
        series
            .iter()
            .flat_map(move |s| (0..m).map(move |i| (s.t, v(s, i))))
            .collect::<Vec<_>>()
    };
    let normal = each(&|s, i| s.forces[i].local[0]);
    let tang = each(&|s, i| tangential(&s.forces[i]));
    let limit = each(&|s, i| grasp.contacts()[i].friction() * s.forces[i].local[0]);
    finite("a normal force", normal.iter().copied())?;
    finite("a tangential force", tang.iter().copied())?;
    finite("a friction limit mu f_n", limit.iter().copied())?;
    finite("sigma", series.iter().map(|s| (s.t, s.sigma)))?;
    let soft: Vec<usize> = (0..m).filter(|&i| is_soft(&grasp.contacts()[i])).collect();
    let torsion = |i: usize| series.iter().map(move |s| (s.t, s.forces[i].torsion.abs()));
    let torsion_limit = |i: usize| {
        let mu_tau = grasp.contacts()[i].torsional_friction();
        series
            .iter()
            .map(move |s| (s.t, mu_tau * s.forces[i].local[0]))
    };
    for &i in &soft {
        finite("a torsion", torsion(i))?;
        finite("a torsion limit mu_tau f_n", torsion_limit(i))?;
    }
    let peak = |v: &[(f64, f64)]| v.iter().fold(0.0f64, |a, &(_, x)| a.max(x));

    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(err)?;
    let (h, _) = (root.dim_in_pixel().1, 0);
    let (top, middle, twist, bottom) = if soft.is_empty() {
        let (top, rest) = root.split_vertically(h * 38 / 100);
        let (middle, bottom) = rest.split_vertically(h * 34 / 100);
        (top, middle, None, bottom)
    } else {
        let (top, rest) = root.split_vertically(h * 29 / 100);
        let (middle, rest) = rest.split_vertically(h * 25 / 100);
        let (twist, bottom) = rest.split_vertically(h * 25 / 100);
        (top, middle, Some(twist), bottom)
    };
    let time = Axis::span(
        series.first().map_or(0.0, |s| s.t),
        series.last().map_or(1.0, |s| s.t),
    );
    let time_label = time.desc(&format!("time [{}]", units.time));

    // Normal forces.
    let y = Axis::up_to(peak(&normal), 1.08);
    let mut chart = panel(
        &top,
        "normal force of each contact",
        30,
        (&time, &y),
        &y.desc(&format!("f_n [{}]", units.force)),
        &time_label,
    )?;
    for i in 0..m {
        let c = colour(i);
        let highest = series
            .iter()
            .map(|s| s.forces[i].local[0])
            .fold(0.0, f64::max);
        chart
            .draw_series(LineSeries::new(
                series
                    .iter()
                    .map(|s| (time.at(s.t), y.at(s.forces[i].local[0]))),
                c.stroke_width(2),
            ))
            .map_err(err)?
            .label(format!(
                "contact {} (f_max {} {}, peak {})",
                i + 1,
                Num(grasp.contacts()[i].max_force()),
                units.force,
                short(highest)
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
    let y = Axis::up_to(peak(&tang).max(peak(&limit)), 1.08);
    let mut chart = panel(
        &middle,
        "tangential force (solid) and its friction limit mu f_n (dashed)",
        30,
        (&time, &y),
        &y.desc(&format!("|f_t| [{}]", units.force)),
        &time_label,
    )?;
    for (i, c) in grasp.contacts().iter().enumerate() {
        let col = colour(i);
        chart
            .draw_series(DashedLineSeries::new(
                series
                    .iter()
                    .map(|s| (time.at(s.t), y.at(c.friction() * s.forces[i].local[0]))),
                6,
                4,
                col.mix(0.7).stroke_width(1),
            ))
            .map_err(err)?;
        chart
            .draw_series(LineSeries::new(
                series
                    .iter()
                    .map(|s| (time.at(s.t), y.at(tangential(&s.forces[i])))),
                col.stroke_width(2),
            ))
            .map_err(err)?;
    }

    // Torsions of the soft contacts against their limit mu_tau f_n.
    if let Some(area) = &twist {
        let highest = soft
            .iter()
            .flat_map(|&i| torsion(i).chain(torsion_limit(i)))
            .fold(0.0f64, |a, (_, x)| a.max(x));
        let y = Axis::up_to(highest, 1.08);
        let mut chart = panel(
            area,
            "torsion about the normal of each soft contact (solid) and its limit mu_tau f_n \
             (dashed)",
            30,
            (&time, &y),
            &y.desc(&format!("|tau_n| [{} {}]", units.force, units.length)),
            &time_label,
        )?;
        for &i in &soft {
            let col = colour(i);
            chart
                .draw_series(DashedLineSeries::new(
                    torsion_limit(i).map(|(t, v)| (time.at(t), y.at(v))),
                    6,
                    4,
                    col.mix(0.7).stroke_width(1),
                ))
                .map_err(err)?;
            chart
                .draw_series(LineSeries::new(
                    torsion(i).map(|(t, v)| (time.at(t), y.at(v))),
                    col.stroke_width(2),
                ))
                .map_err(err)?;
        }
    }

    // Sigma, and the solution vertex changes.
    let y = Axis::up_to(series.iter().map(|s| s.sigma).fold(0.0, f64::max), 1.1);
    let changes: Vec<f64> = series
        .windows(2)
        .filter(|w| w[0].vertex != w[1].vertex)
        .map(|w| time.at(w[1].t))
        .collect();
    let mut chart = panel(
        &bottom,
        &format!(
            "sigma = sum of f_n / f_max; grey ticks: the solution vertex changes ({} times)",
            changes.len()
        ),
        40,
        (&time, &y),
        &y.desc("sigma"),
        &time_label,
    )?;
    let tick = y.hi * 0.12;
    chart
        .draw_series(
            changes
                .iter()
                .map(|&t| PathElement::new(vec![(t, 0.0), (t, tick)], GREY_500.stroke_width(1))),
        )
        .map_err(err)?;
    chart
        .draw_series(LineSeries::new(
            series.iter().map(|s| (time.at(s.t), y.at(s.sigma))),
            BLACK.stroke_width(2),
        ))
        .map_err(err)?;
    Ok(())
}

/// One panel of the force figure: time along x, force or sigma along y (both in plotted
/// units, see [`Axis`]), with its caption and mesh drawn.
fn panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    x_label_area: u32,
    (x, y): (&Axis, &Axis),
    y_desc: &str,
    x_desc: &str,
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>> {
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(x_label_area)
        .y_label_area_size(70)
        .caption(caption, ("sans-serif", 17))
        .build_cartesian_2d(x.lo..x.hi, y.lo..y.hi)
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
/// the linearized cones (each contact's own sides, none for a frictionless contact), and
/// the contact forces of one instant when given (finite). A contact that is not a point
/// contact is labelled with its model.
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
        .contacts()
        .iter()
        .map(|c| c.position().iter().map(|x| x.abs()).fold(0.0, f64::max))
        .fold(0.0f64, f64::max);
    // Both axes of every view in plotted units (a grasp 1e300 mm wide is still drawn).
    let axis = Axis::up_to(spread, 1.45);
    let (spread, half) = (axis.at(spread).max(1e-9), axis.hi);
    // Arrow lengths in plotted units: normals and cones a quarter of the spread, forces up
    // to half of it.
    let arrow = 0.25 * spread;
    let fpeak = forces
        .map(|fs| fs.iter().map(|f| norm(&f.object)).fold(0.0, f64::max))
        .unwrap_or(0.0);
    let views = [
        ("front view (x right, z up)", 0usize, 2usize),
        ("top view (x right, y up)", 0, 1),
        ("side view (y right, z up)", 1, 2),
    ];
    let labels: Vec<String> = (grasp.contacts().iter().enumerate())
        .map(|(i, c)| match c.model().name() {
            "point" => format!("{}", i + 1),
            model => format!("{} {model}", i + 1),
        })
        .collect();
    for (panel, (name, a, b)) in panels.iter().zip(views) {
        let name_of = |i: usize| ["x", "y", "z"][i];
        let mut chart = ChartBuilder::on(panel)
            .margin(12)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .caption(name, ("sans-serif", 16))
            .build_cartesian_2d(-half..half, -half..half)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(axis.desc(&format!("{} [{}]", name_of(a), units.length)))
            .y_desc(axis.desc(&format!("{} [{}]", name_of(b), units.length)))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(err)?;
        for (i, c) in grasp.contacts().iter().enumerate() {
            let col = colour(i);
            let p = (axis.at(c.position()[a]), axis.at(c.position()[b]));
            // Cone edges: n + mu (cos o + sin t) (eq. 5, with the contact's own sides and,
            // circumscribed, its scaled friction), scaled to the arrow length. A frictionless
            // contact has none: its one generator is the normal.
            let n = match c.model().name() {
                "frictionless" => 0,
                _ => grasp.sides_of(i),
            };
            let mu = c.friction() * grasp.scale_of(i);
            for j in 1..=n {
                let ang = std::f64::consts::TAU * j as f64 / n as f64;
                let e: Vec<f64> = (0..3)
                    .map(|k| {
                        c.normal()[k]
                            + mu * (ang.cos() * c.tangent()[k] + ang.sin() * c.bitangent()[k])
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
            let tip = (p.0 + arrow * c.normal()[a], p.1 + arrow * c.normal()[b]);
            chart
                .draw_series(arrow_path(p, tip, BLACK.mix(0.55).stroke_width(1)))
                .map_err(err)?;
            if let Some(fs) = forces.filter(|_| fpeak > 0.0) {
                let f = &fs[i].object;
                // The largest force is 2 arrows long; divided first, so nothing overflows.
                let tip = (
                    p.0 + 2.0 * arrow * (f[a] / fpeak),
                    p.1 + 2.0 * arrow * (f[b] / fpeak),
                );
                chart
                    .draw_series(arrow_path(p, tip, col.stroke_width(3)))
                    .map_err(err)?;
            }
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at(p)
                        + Circle::new((0, 0), 4, col.filled())
                        + Text::new(labels[i].clone(), (6, -16), ("sans-serif", 15)),
                ))
                .map_err(err)?;
        }
    }
    Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A range plotters can compute ticks for: finite, increasing, plotted numbers of a
    /// moderate size.
    fn drawable(a: &Axis) -> bool {
        a.lo.is_finite()
            && a.hi.is_finite()
            && a.hi > a.lo
            && (a.hi - a.lo).is_finite()
            && a.lo.abs().max(a.hi.abs()) < 1e6
    }

    #[test]
    fn axes_are_drawable_at_the_limits_of_f64() {
        for (lo, hi) in [
            (-1e308, 1e308),
            (-f64::MAX, f64::MAX),
            (0.0, 1e308),
            (1e308, 1e308),
            (0.0, 0.0),
            (3.0, 3.0),
            (-5e-324, 5e-324),
            (1e-300, 2e-300),
            (1.7e18, 1.7e18 + 5e9),
        ] {
            let a = Axis::span(lo, hi);
            assert!(drawable(&a), "{lo}..{hi}: {a:?}");
            assert!(a.at(lo) >= a.lo && a.at(hi) <= a.hi, "{lo}..{hi}: {a:?}");
        }
        for max in [0.0, 1e-300, 5e-324, 1.0, 1e308, f64::MAX] {
            let a = Axis::up_to(max, 1.1);
            assert!(drawable(&a) && a.lo == 0.0, "{max}: {a:?}");
            assert!(a.at(max) <= a.hi, "{max}: {a:?}");
        }
        assert_eq!(Axis::span(0.0, 5.0).exponent, 0);
        assert_eq!(
            Axis::span(-1e308, 1e308).desc("time [s]"),
            "time [s] (ticks ×1e308)"
        );
        assert_eq!(Axis::up_to(2.0, 1.0).desc("sigma"), "sigma");
    }

    #[test]
    fn labels_keep_four_significant_digits() {
        assert_eq!(short(12.3456), "12.35");
        assert_eq!(short(0.0012345), "0.001234");
        assert_eq!(short(1.7e308), "1.700e308");
        assert_eq!(short(2e-300), "2.000e-300");
        assert_eq!(short(0.0), "0");
        assert_eq!(short(5.0), "5.000");
    }

    #[test]
    fn norms_do_not_overflow() {
        assert_eq!(norm(&[3.0, 4.0, 0.0]), 5.0);
        let n = norm(&[1e308, 1e308, 0.0]);
        assert!(n.is_finite() && (n / 1e308 - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(norm(&[0.0; 3]), 0.0);
    }

    #[test]
    fn both_formats_render_in_memory() {
        let paint = |a: DrawingArea<SVGBackend<'_>, Shift>| a.fill(&WHITE).map_err(err);
        let paint_png = |a: DrawingArea<BitMapBackend<'_>, Shift>| a.fill(&WHITE).map_err(err);
        let svg = render(Format::Svg, (40, 30), paint, paint_png).unwrap();
        assert!(svg.starts_with(b"<svg"));
        let png = render(Format::Png, (40, 30), paint, paint_png).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(Format::of(Path::new("a/B.PNG")), Some(Format::Png));
        assert_eq!(Format::of(Path::new("b.svg")), Some(Format::Svg));
        assert_eq!(Format::of(Path::new("c.jpg")), None);
    }
}
