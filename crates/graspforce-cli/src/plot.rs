//! `graspforce plot`: contact forces over time, or the grasp itself, as SVG or PNG.

use crate::figure::{self, Instant, Units};
use crate::offline::BuildArgs;
use crate::{Failure, WrenchSource};
use clap::error::ErrorKind;
use graspforce::{Grasp, MethodKind, Solution};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// The grasp file (TOML, or JSON with the same fields).
    grasp: PathBuf,
    /// A built-in trajectory: `teapot`.
    #[arg(long, value_name = "NAME", conflicts_with = "wrenches")]
    trajectory: Option<String>,
    /// A CSV file with header `t,fx,fy,fz,tx,ty,tz`.
    #[arg(long, value_name = "CSV")]
    wrenches: Option<PathBuf>,
    /// Draw the grasp in three orthographic views instead of forces over time.
    #[arg(long)]
    view: bool,
    /// With --view: also draw the contact forces at the instant nearest this time.
    #[arg(long, value_name = "T", requires = "view")]
    at: Option<f64>,
    /// The online method that computes the forces.
    #[arg(long, default_value = "walk")]
    method: MethodKind,
    /// The figure to write: FILE.svg or FILE.png.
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

fn parse_figure(s: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    match p
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
    {
        Some(e) if e == "svg" || e == "png" => Ok(p),
        _ => Err(format!("`{s}`: give a file name ending in .svg or .png")),
    }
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
        clap::Error::raw(
            ErrorKind::MissingRequiredArgument,
            "plot needs a wrench stream (--trajectory NAME or --wrenches CSV), unless it draws \
             the grasp alone (--view without --at)\n",
        )
        .exit();
    }
    let grasp = Grasp::load(&args.grasp)?;
    let table = args
        .build
        .build(&grasp)
        .map_err(|e| Failure::about(&args.grasp, e))?;
    let units = Units {
        force: args.force_unit.clone(),
        length: args.length_unit.clone(),
        time: args.time_unit.clone(),
    };
    let series = match &source {
        Some(s) => {
            let samples = s.load()?;
            if samples.is_empty() {
                return Err(Failure::Bad(
                    "the wrench stream has no instants to plot".to_owned(),
                ));
            }
            let mut solver = args.method.solver(&table);
            let mut sol = Solution::new(&table);
            let mut out = Vec::with_capacity(samples.len());
            for s in &samples {
                solver
                    .solve(&s.w_ext, &mut sol)
                    .map_err(|e| Failure::Bad(format!("at t = {}: {e}", s.t)))?;
                out.push(Instant {
                    t: s.t,
                    sigma: sol.sigma,
                    vertex: sol.vertex,
                    forces: sol.forces.clone(),
                });
            }
            out
        }
        None => Vec::new(),
    };
    let name = args.grasp.display().to_string();
    let what = match (&args.trajectory, &args.wrenches) {
        (Some(t), _) => format!("trajectory {t}"),
        (None, Some(w)) => w.display().to_string(),
        (None, None) => String::new(),
    };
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
                    .map(|f| f.object.iter().map(|x| x * x).sum::<f64>().sqrt())
                    .fold(0.0, f64::max);
                format!(
                    "{name}: cone edges (thin), inward normals (arrows), forces at t = {} {} \
                     (thick arrows, longest {peak:.2} {}; {}, {what})",
                    i.t, units.time, units.force, args.method
                )
            }
            None => format!(
                "{name}: contacts, inward normals (arrows) and linearized friction cones (thin)"
            ),
        };
        let forces = at.map(|i| i.forces.as_slice());
        write(
            &args.out,
            (1500, 560),
            |a| figure::views(a, &title, &grasp, forces, &units),
            |a| figure::views(a, &title, &grasp, forces, &units),
        )?;
        "the grasp in three views".to_owned()
    } else {
        let title = format!("{name}: contact forces by {} over {what}", args.method);
        write(
            &args.out,
            (1200, 900),
            |a| figure::forces(a, &title, &grasp, &series, &units),
            |a| figure::forces(a, &title, &grasp, &series, &units),
        )?;
        format!("{} instants", series.len())
    };
    eprintln!("wrote {}: {written}", args.out.display());
    Ok(())
}

fn write(
    path: &Path,
    size: (u32, u32),
    svg: impl Fn(
        plotters::drawing::DrawingArea<plotters::prelude::SVGBackend<'_>, plotters::coord::Shift>,
    ) -> Result<(), String>,
    png: impl Fn(
        plotters::drawing::DrawingArea<plotters::prelude::BitMapBackend<'_>, plotters::coord::Shift>,
    ) -> Result<(), String>,
) -> Result<(), Failure> {
    if let Some(dir) = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty() && !d.is_dir())
    {
        return Err(Failure::Bad(format!(
            "{}: cannot write the figure: the folder {} does not exist",
            path.display(),
            dir.display()
        )));
    }
    figure::draw(path, size, svg, png).map_err(|e| Failure::Bad(format!("{}: {e}", path.display())))
}
