//! `graspforce plot`: contact forces over time, or the grasp itself, as SVG or PNG.

mod figure;

use crate::contact::is_soft;
use crate::failure::Failure;
use crate::io::load::load_grasp;
use crate::io::output::{Output, write_file};
use crate::io::paths::distinct;
use crate::io::source::{WrenchSource, stream_name};
use crate::io::stdio::note;
use crate::num::Num;
use crate::offline::{BuildArgs, refused};
use crate::words::count;
use figure::{Format, Instant, Units};
use graspforce::prelude::*;
use graspforce::{MethodKind, Solution, WrenchSample};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The grasp file (TOML, or JSON with the same fields).
    grasp: PathBuf,
    /// A built-in trajectory: `teapot` (the paper's Section V, 1000 instants of 5 ms).
    #[arg(long, value_name = "NAME", conflicts_with = "wrenches",
          value_parser = clap::builder::PossibleValuesParser::new(TRAJECTORIES))]
    trajectory: Option<String>,
    /// A CSV file with header `t,fx,fy,fz,tx,ty,tz`. Instants are plotted in order of
    /// time: rows out of order are sorted by `t` (rows with equal `t` keep their order)
    /// and solved in that order, with a note naming the first one.
    #[arg(long, value_name = "CSV")]
    wrenches: Option<PathBuf>,
    /// Draw the grasp in three orthographic views instead of forces over time.
    #[arg(long)]
    view: bool,
    /// With --view: also draw the contact forces at the instant nearest this time.
    #[arg(long, value_name = "T", requires = "view", value_parser = parse_time,
          allow_negative_numbers = true)]
    at: Option<f64>,
    /// The online method that computes the forces.
    #[arg(long, default_value = "walk")]
    method: MethodKind,
    /// The figure to write: FILE.svg or FILE.png. It is rendered in memory, written beside
    /// its target and renamed into place when complete, so a failure leaves an older
    /// figure intact.
    #[arg(long, short, value_name = "FILE", value_parser = parse_figure)]
    out: PathBuf,
    /// Force unit for the axes.
    #[arg(long, default_value = "N")]
    force_unit: String,
    /// Length unit for the axes.
    #[arg(long, default_value = "mm")]
    length_unit: String,
    /// Time unit for the axes.
    #[arg(long, default_value = "s")]
    time_unit: String,
    #[command(flatten)]
    build: BuildArgs,
}

/// The built-in trajectories `--trajectory` takes (those of `graspforce::trajectory::named`).
const TRAJECTORIES: [&str; 1] = ["teapot"];

fn parse_figure(s: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    match Format::of(&p) {
        Some(_) => Ok(p),
        None => Err(format!("`{s}`: give a file name ending in .svg or .png")),
    }
}

fn parse_time(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(t) if t.is_finite() => Ok(t),
        _ => Err(format!(
            "`{s}` is not a time; give a finite number such as 1.0"
        )),
    }
}

/// Sorts `samples` by time, stably; returns the first sample that was out of order (its
/// 1-based position among the instants, and its time with the time before it).
fn sort_by_time(samples: &mut [WrenchSample]) -> Option<(usize, f64, f64)> {
    let first = samples
        .windows(2)
        .position(|w| w[1].t < w[0].t)
        .map(|i| (i + 2, samples[i + 1].t, samples[i].t));
    if first.is_some() {
        samples.sort_by(|a, b| a.t.total_cmp(&b.t));
    }
    first
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let source = match (&args.trajectory, &args.wrenches) {
        (None, None) => None,
        (t, w) => Some(WrenchSource {
            trajectory: t.clone(),
            wrenches: w.clone(),
        }),
    };
    if source.is_none() && (!args.view || args.at.is_some()) {
        return Err(Failure::Usage(
            "plot needs a wrench stream (--trajectory NAME or --wrenches CSV), unless it draws \
             the grasp alone (--view without --at)"
                .to_owned(),
        ));
    }
    let mut inputs = vec![("GRASP", args.grasp.as_path())];
    if let Some(w) = &args.wrenches {
        inputs.push(("--wrenches", w.as_path()));
    }
    distinct(&inputs, &[("--out", &args.out)])?;
    Output::check(&args.out, "the figure")?;
    let grasp = load_grasp(&args.grasp)?;
    let units = Units {
        force: drawable(&args.force_unit),
        length: drawable(&args.length_unit),
        time: drawable(&args.time_unit),
    };
    // `--view` without `--at` draws the grasp alone: a stream given with it is not solved.
    let series = match &source {
        Some(s) if !args.view || args.at.is_some() => {
            let mut samples = s.load()?;
            if samples.is_empty() {
                return Err(Failure::Bad(format!(
                    "{}: the wrench stream has no instants to plot (a header alone); give at \
                     least one row `t,fx,fy,fz,tx,ty,tz`",
                    what_of(args)
                )));
            }
            if let Some((k, t, before)) = sort_by_time(&mut samples) {
                note!(
                    "note: {}: instant {k} (t = {}) comes after t = {}; the instants are \
                     sorted by time for the plot",
                    what_of(args),
                    Num(t),
                    Num(before)
                );
            }
            // Only forces need the table: the grasp alone is drawn even when it is not
            // force-closure, which is when a drawing helps most.
            let table = args
                .build
                .build(&grasp)
                .map_err(|e| refused(&args.grasp, &grasp, e))?;
            let mut solver = args.method.solver(&table);
            let mut sol = Solution::new(&table);
            let mut out = Vec::with_capacity(samples.len());
            for s in &samples {
                solver
                    .solve(&s.w_ext, &mut sol)
                    .map_err(|e| Failure::Bad(format!("at t = {}: {e}", Num(s.t))))?;
                let finite = sol.sigma.is_finite()
                    && sol
                        .forces
                        .iter()
                        .all(|f| f.numbers().all(|x| x.is_finite()));
                if !finite {
                    return Err(Failure::Bad(format!(
                        "at t = {}: the forces overflow (sigma = {}); the wrench is too large \
                         for f64 arithmetic: give the wrenches in larger units (kN instead of N)",
                        Num(s.t),
                        Num(sol.sigma)
                    )));
                }
                out.push(Instant {
                    t: s.t,
                    sigma: sol.sigma,
                    vertex: sol.vertex,
                    forces: sol.forces.clone(),
                });
            }
            out
        }
        _ => Vec::new(),
    };
    let name = drawable(&args.grasp.display().to_string());
    let what = drawable(&what_of(args));
    let written = if args.view {
        let at = args.at.map(|t| {
            series
                .iter()
                .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
                .expect("a stream with instants")
        });
        let title = match at {
            Some(i) => {
                let peak = i
                    .forces
                    .iter()
                    .map(|f| f.object[0].hypot(f.object[1]).hypot(f.object[2]))
                    .fold(0.0, f64::max);
                // A torsion is no arrow: the soft contacts' are named.
                let torsions: Vec<String> = (grasp.contacts().iter().zip(&i.forces))
                    .enumerate()
                    .filter(|(_, (c, _))| is_soft(c))
                    .map(|(k, (_, f))| {
                        let (t, force, length) =
                            (figure::short(f.torsion), &units.force, &units.length);
                        format!("; torsion {t} {force} {length} at contact {}", k + 1)
                    })
                    .collect();
                let torsions = torsions.concat();
                format!(
                    "{name}: cone edges (thin), inward normals (arrows), forces at t = {} {} \
                     (thick arrows, longest {} {}{torsions}; {}, {what})",
                    Num(i.t),
                    units.time,
                    figure::short(peak),
                    units.force,
                    args.method
                )
            }
            None => format!(
                "{name}: contacts, inward normals (arrows) and linearized friction cones (thin)"
            ),
        };
        let forces = at.map(|i| i.forces.as_slice());
        write(
            args,
            (1500, 560),
            |a| figure::views(a, &title, &grasp, forces, &units),
            |a| figure::views(a, &title, &grasp, forces, &units),
        )?;
        "the grasp in three views".to_owned()
    } else {
        let title = format!("{name}: contact forces by {} over {what}", args.method);
        // A fourth panel, the soft contacts' torsions, makes the figure taller.
        let height = match grasp.contacts().iter().any(is_soft) {
            true => 1150,
            false => 900,
        };
        write(
            args,
            (1200, height),
            |a| figure::forces(a, &title, &grasp, &series, &units),
            |a| figure::forces(a, &title, &grasp, &series, &units),
        )?;
        count(series.len(), "instant", "instants")
    };
    note!("wrote {}: {written}", args.out.display());
    Ok(())
}

/// Text as a figure can hold it: control characters (which no SVG file may contain)
/// replaced by `\u{fffd}`.
fn drawable(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_control() { '\u{fffd}' } else { c })
        .collect()
}

/// What the stream is, for titles and notes.
fn what_of(args: &Args) -> String {
    stream_name(args.trajectory.as_ref(), args.wrenches.as_ref())
}

/// Renders the figure in memory and writes it whole, or leaves the old file as it was.
fn write(
    args: &Args,
    size: (u32, u32),
    svg: impl Fn(
        plotters::drawing::DrawingArea<plotters::prelude::SVGBackend<'_>, plotters::coord::Shift>,
    ) -> Result<(), String>,
    png: impl Fn(
        plotters::drawing::DrawingArea<plotters::prelude::BitMapBackend<'_>, plotters::coord::Shift>,
    ) -> Result<(), String>,
) -> Result<(), Failure> {
    let path = &args.out;
    let format = Format::of(path).expect("--out is checked to end in .svg or .png");
    let bytes = figure::render(format, size, svg, png)
        .map_err(|e| Failure::Bad(format!("{}: cannot draw the figure: {e}", path.display())))?;
    write_file(path, &bytes, "the figure")
}
