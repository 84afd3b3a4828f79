//! `graspforce bench`: Table I of the paper, measured here — every online method per
//! instant, the cold start, and the offline phase; with `--gap`, the linearization gap
//! instead ([`gap`]).

use crate::failure::Failure;
use crate::flags::whole_number;
use crate::io::load::load_grasp;
use crate::io::source::{WrenchSource, stream_name};
use crate::io::stdio::print;
use crate::offline::BuildArgs;
use crate::words::count;
use graspforce::prelude::*;
use graspforce::{
    AllVertices, BuildOptions, ForceTable, Grasp, MethodKind, PaperWalk, Simplex, Solution, Vec6,
    Walk,
};
use machine::machine;
use progress::progress;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use serde_json::{Value, json};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Duration;
use timing::{Budget, Replay, Timing, Workload};

mod gap;
mod machine;
mod progress;
mod timing;

#[derive(clap::Args)]
pub struct Args {
    /// The grasp file (TOML, or JSON with the same fields).
    grasp: PathBuf,
    #[command(flatten)]
    source: Source,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Repeat for each of these cone sizes (comma-separated, each 3 to 1000), one row each
    /// (with --gap, default 4,6,8,12,16,32).
    #[arg(long, value_delimiter = ',', value_name = "N,N,...", allow_negative_numbers = true,
          value_parser = |s: &str| whole_number(s, 3, MAX_SIDES as u64).map(|n| n as u16))]
    sides: Option<Vec<u16>>,
    /// Measure the linearization gap instead of time: per cone size, sigma with inscribed
    /// generators, the exact sigma (circular cones and elliptic limit surfaces, by a conic
    /// solver) and sigma with circumscribed generators, median and max over the instants
    /// (the teapot trajectory unless a stream is given), and the relative gaps; an instant
    /// where circumscribed <= exact <= inscribed fails is an error; a cone size whose table
    /// is over --max-memory is answered by an LP instead.
    #[arg(long, conflicts_with_all = ["time", "cold"])]
    gap: bool,
    /// Measuring time for all methods together, in milliseconds (at least three rounds;
    /// the stream may have at most 100000 instants).
    #[arg(long, default_value_t = 1500, value_name = "MS", value_parser = parse_ms,
          allow_negative_numbers = true)]
    time: u64,
    /// Random wrenches for the cold-start measurement (1 to 1000000).
    #[arg(long, default_value_t = 1000, value_name = "N", allow_negative_numbers = true,
          value_parser = |s: &str| whole_number(s, 1, MAX_COLD as u64).map(|n| n as u32))]
    cold: u32,
    /// The memory budget of each build and the progress bar (`--max-memory`, `--quiet`).
    #[command(flatten)]
    build: BuildArgs,
}

/// `--time`: a whole number of milliseconds.
fn parse_ms(s: &str) -> Result<u64, String> {
    let valid = "give a whole number of milliseconds, 0 or more, such as 1500";
    s.trim()
        .parse()
        .map_err(|e: std::num::ParseIntError| match e.kind() {
            std::num::IntErrorKind::PosOverflow => format!("{} is too long; {valid}", s.trim()),
            _ => format!("`{s}` is not a time; {valid}"),
        })
}

/// The most instants `bench` times (without `--gap`): each is timed at least three rounds
/// by every method, the simplex method taking tens of microseconds per solve, so a longer
/// stream would run far past `--time`.
const MAX_TIMED: usize = 100_000;

/// Where `bench` reads its wrench stream: as [`WrenchSource`], but optional, since `--gap`
/// has a default (the teapot trajectory).
#[derive(clap::Args, Debug, Clone)]
#[group(required = false, multiple = false)]
struct Source {
    /// A built-in trajectory: `teapot` (the paper's Section V, 1000 instants of 5 ms).
    #[arg(long, value_name = "NAME", value_parser = ["teapot"])]
    trajectory: Option<String>,
    /// A CSV file with header `t,fx,fy,fz,tx,ty,tz` (the external wrench), or `-` for
    /// standard input.
    #[arg(long, value_name = "CSV")]
    wrenches: Option<PathBuf>,
}

impl Source {
    /// A usage error when no stream was given and there is no default.
    fn check(&self, default_teapot: bool) -> Result<(), Failure> {
        if default_teapot || self.trajectory.is_some() || self.wrenches.is_some() {
            return Ok(());
        }
        Err(Failure::Usage(
            "bench needs a wrench stream: give --trajectory teapot or --wrenches CSV (with \
             --gap the teapot trajectory is the default)"
                .to_owned(),
        ))
    }

    /// What the stream is, for messages: its file, or the trajectory's name.
    fn origin(&self) -> String {
        match stream_name(self.trajectory.as_ref(), self.wrenches.as_ref()) {
            none if none.is_empty() => "trajectory teapot".to_owned(),
            name => name,
        }
    }

    /// The stream, or the teapot trajectory when none was given and `default_teapot`.
    fn load(&self, default_teapot: bool) -> Result<Vec<graspforce::WrenchSample>, Failure> {
        self.check(default_teapot)?;
        let trajectory = match (&self.trajectory, &self.wrenches) {
            (None, None) => Some("teapot".to_owned()),
            (t, _) => t.clone(),
        };
        let source = WrenchSource {
            trajectory,
            wrenches: self.wrenches.clone(),
        };
        source.load()
    }
}

/// The most cone sides `--sides` takes: beyond it a linearized cone gains nothing a
/// user could measure, and the table grows past any budget.
const MAX_SIDES: i64 = 1000;

/// The most random wrenches `--cold` takes.
const MAX_COLD: i64 = 1_000_000;

/// Everything measured for one grasp.
struct Row {
    sides: usize,
    wrenches: usize,
    vertices: usize,
    bases: usize,
    offline_ms: f64,
    qhull_ms: Option<f64>,
    /// Per method, in the order of [`MethodKind::ALL`].
    online: [Timing; 4],
    cold: Timing,
}

impl Row {
    fn online(&self, kind: MethodKind) -> &Timing {
        let i = MethodKind::ALL.iter().position(|&k| k == kind);
        &self.online[i.expect("every kind is in ALL")]
    }

    fn walk(&self) -> &Timing {
        self.online(MethodKind::Walk)
    }
}

/// A method of `kind` over `table` whose warm start the harness can replay.
fn replayable(kind: MethodKind, table: &ForceTable) -> Box<dyn Replay + '_> {
    match kind {
        MethodKind::Walk => Box::new(Walk::new(table)),
        MethodKind::Paper => Box::new(PaperWalk::new(table)),
        MethodKind::AllVertices => Box::new(AllVertices::new(table)),
        MethodKind::Simplex => Box::new(Simplex::new(table)),
    }
}

/// The JSON key of a method: `all_vertices` for `all-vertices`.
fn key(kind: MethodKind) -> String {
    kind.name().replace('-', "_")
}

/// The method's line in Table I.
fn label(kind: MethodKind) -> &'static str {
    match kind {
        MethodKind::Simplex => "1) simplex method, an LP per instant",
        MethodKind::AllVertices => "2) comparing all inner products (eq. 17)",
        MethodKind::Paper => "3) the paper's walk (Section IV-B)",
        MethodKind::Walk => "   exact walk over bases (default)",
    }
}

pub fn run(args: &Args) -> Result<(), Failure> {
    args.source.check(args.gap)?;
    let grasp = load_grasp(&args.grasp)?;
    let samples = args.source.load(args.gap)?;
    let wrenches: Vec<Vec6> = samples.iter().map(|s| s.w_ext).collect();
    let origin = args.source.origin();
    if wrenches.is_empty() {
        return Err(Failure::Bad(format!(
            "{origin}: the wrench stream has no instants to {} (a header alone); give at \
             least one row `t,fx,fy,fz,tx,ty,tz`",
            if args.gap { "solve" } else { "time" }
        )));
    }
    if !args.gap && wrenches.len() > MAX_TIMED {
        return Err(Failure::Bad(format!(
            "{origin}: the wrench stream has {} instants; bench times each one at least three \
             rounds by every method (the simplex method alone takes tens of microseconds per \
             instant), so it takes at most {MAX_TIMED}: time the first ones (`head -n {} \
             FILE`)",
            wrenches.len(),
            MAX_TIMED + 1
        )));
    }
    if args.gap {
        let times: Vec<f64> = samples.iter().map(|s| s.t).collect();
        let sides = args.sides.as_deref().unwrap_or(&gap::DEFAULT_SIDES);
        return gap::run(
            &args.grasp,
            args.json,
            &args.build,
            &grasp,
            &times,
            &wrenches,
            sides,
        );
    }
    let budget = Budget {
        time: Duration::from_millis(args.time),
        ..Budget::default()
    };
    let sizes = args.sides.clone();
    let grasps: Vec<Grasp> = match &sizes {
        Some(list) => list.iter().map(|&n| grasp.with_sides(n.into())).collect(),
        None => vec![grasp],
    };
    let bar = progress(grasps.len(), args.build.quiet);
    let mut rows = Vec::new();
    for g in &grasps {
        bar.set_message(format!(
            "timing the grasp with {} cone sides",
            g.friction_sides()
        ));
        rows.push(
            measure(
                g,
                &wrenches,
                args.cold as usize,
                &budget,
                &args.build.options(),
            )
            .map_err(|e| Failure::about(&args.grasp, e))?,
        );
        bar.inc(1);
    }
    bar.finish_and_clear();
    let machine = machine();
    if args.json {
        let v = if sizes.is_some() {
            json!({
                "grasp": args.grasp.display().to_string(),
                "instants": wrenches.len(),
                "machine": machine,
                "sizes": rows.iter().map(row_json).collect::<Vec<_>>(),
            })
        } else {
            let mut v = row_json(&rows[0]);
            v["grasp"] = json!(args.grasp.display().to_string());
            v["instants"] = json!(wrenches.len());
            v["machine"] = json!(machine);
            v
        };
        let mut text = serde_json::to_string_pretty(&v).expect("JSON of plain values");
        text.push('\n');
        print(&text)
    } else if sizes.is_some() {
        print(&sizes_text(args, &machine, wrenches.len(), &rows))
    } else {
        print(&table_text(args, &machine, wrenches.len(), &rows[0]))
    }
}

fn measure(
    g: &Grasp,
    wrenches: &[Vec6],
    cold: usize,
    budget: &Budget,
    options: &BuildOptions,
) -> graspforce::Result<Row> {
    let table = ForceTable::build_with(g, options)?;
    let offline_budget = Budget {
        time: budget.time.max(Duration::from_millis(500)),
        min_passes: 3,
        max_passes: 21,
    };
    let (offline_ms, qhull_ms) = offline_medians(g, &offline_budget, options);
    let mut out = Solution::new(&table);
    let random = random_wrenches(wrenches, cold);
    let mut methods: Vec<Box<dyn Replay + '_>> = MethodKind::ALL
        .iter()
        .map(|&kind| replayable(kind, &table))
        .collect();
    let mut cold_walk = Walk::new(&table);
    let mut workloads: Vec<Workload<'_, '_>> = methods
        .iter_mut()
        .map(|m| Workload {
            method: m.as_mut(),
            wrenches,
            cold: false,
        })
        .collect();
    workloads.push(Workload {
        method: &mut cold_walk,
        wrenches: &random,
        cold: true,
    });
    let t = timing::time_interleaved(&mut workloads, &mut out, budget)?;
    Ok(Row {
        sides: g.friction_sides(),
        wrenches: table.wrenches().len(),
        vertices: table.vertices().len(),
        bases: table.bases().len(),
        offline_ms,
        qhull_ms,
        online: [t[0], t[1], t[2], t[3]],
        cold: t[4],
    })
}

/// Median build times of the offline phase and, with the `qhull-compare` feature, of
/// qhull's triangulated hull of the same primitive wrenches, measured alternately.
fn offline_medians(g: &Grasp, budget: &Budget, options: &BuildOptions) -> (f64, Option<f64>) {
    let wrenches = g.primitive_wrenches().wrench;
    let mut ours = Vec::new();
    let mut theirs = Vec::new();
    let start = std::time::Instant::now();
    while ours.len() < budget.min_passes
        || (start.elapsed() < budget.time && ours.len() < budget.max_passes)
    {
        if let Some(q) = qhull_ms(&wrenches) {
            theirs.push(q);
        }
        let a = std::time::Instant::now();
        std::hint::black_box(
            ForceTable::build_with(g, options)
                .map(|t| t.vertices().len())
                .ok(),
        );
        ours.push(a.elapsed().as_secs_f64() * 1e3);
    }
    let q = (!theirs.is_empty()).then(|| timing::median(&mut theirs));
    (timing::median(&mut ours), q)
}

/// One run of qhull (`Qt`, triangulated output, through the qhull crate, with nothing
/// captured) on the wrenches, in milliseconds.
#[cfg(feature = "qhull-compare")]
fn qhull_ms(wrenches: &[Vec6]) -> Option<f64> {
    let a = std::time::Instant::now();
    let qh = qhull::Qh::builder()
        .compute(true)
        .capture_stderr(false)
        .qhull_args(["Qt"])
        .ok()?
        .build_from_iter(wrenches.iter().map(|w| w.to_vec()))
        .ok()?;
    std::hint::black_box(qh.num_facets());
    let t = a.elapsed().as_secs_f64() * 1e3;
    drop(qh);
    Some(t)
}

#[cfg(not(feature = "qhull-compare"))]
fn qhull_ms(_: &[Vec6]) -> Option<f64> {
    None
}

/// Random external wrenches as large as the stream's, component by component.
fn random_wrenches(stream: &[Vec6], count: usize) -> Vec<Vec6> {
    let mut scale = [0.0f64; 6];
    for w in stream {
        for (s, x) in scale.iter_mut().zip(w) {
            *s = s.max(x.abs());
        }
    }
    let mut rng = StdRng::seed_from_u64(2026);
    (0..count)
        .map(|_| std::array::from_fn(|i| scale[i] * rng.random_range(-1.0..1.0)))
        .collect()
}

fn timing_json(t: &Timing) -> Value {
    json!({
        "median_ns": t.median_ns,
        "p99_ns": t.p99_ns,
        "max_ns": t.max_ns,
        "mean_ns": t.mean_ns,
    })
}

fn row_json(r: &Row) -> Value {
    let mut online = serde_json::Map::new();
    let mut ratios = serde_json::Map::new();
    for kind in MethodKind::ALL {
        let t = r.online(kind);
        online.insert(key(kind), timing_json(t));
        if kind != MethodKind::Walk {
            ratios.insert(
                format!("{}_over_walk", key(kind)),
                json!(t.median_ns / r.walk().median_ns),
            );
        }
    }
    json!({
        "friction_sides": r.sides,
        "primitive_wrenches": r.wrenches,
        "vertices": r.vertices,
        "bases": r.bases,
        "online": online,
        "ratios": ratios,
        "cold_start": {
            "median_ns": r.cold.median_ns,
            "max_ns": r.cold.max_ns,
        },
        "offline": {
            "median_ms": r.offline_ms,
            "qhull_median_ms": r.qhull_ms,
            "qhull_over_ours": r.qhull_ms.map(|q| q / r.offline_ms),
        },
    })
}

/// `12 ns`, `1.23 µs`, `512 µs`, `36.6 ms`.
fn duration(ns: f64) -> String {
    if ns < 1e3 {
        format!("{ns:.0} ns")
    } else if ns < 1e4 {
        format!("{:.2} µs", ns / 1e3)
    } else if ns < 1e6 {
        format!("{:.0} µs", ns / 1e3)
    } else {
        format!("{:.1} ms", ns / 1e6)
    }
}

fn ratio(a: f64, b: f64) -> String {
    let r = a / b;
    if r >= 100.0 {
        format!("{r:.0}×")
    } else {
        format!("{r:.1}×")
    }
}

/// Table I for one grasp, as text.
fn table_text(args: &Args, machine: &Value, instants: usize, r: &Row) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "graspforce bench: {}, {}",
        args.grasp.display(),
        count(instants, "instant", "instants")
    );
    let _ = writeln!(
        out,
        "machine: {}",
        machine["description"].as_str().unwrap_or("unknown")
    );
    let _ = writeln!(
        out,
        "grasp: {} cone sides, K = {} primitive wrenches, L = {} vertices, {} bases\n",
        r.sides, r.wrenches, r.vertices, r.bases
    );
    let _ = writeln!(
        out,
        "{:<42} {:>10} {:>10} {:>10} {:>14}",
        "method (per instant, Table I)", "median", "p99", "max", "median / walk"
    );
    for kind in MethodKind::ALL {
        let t = r.online(kind);
        let _ = writeln!(
            out,
            "{:<42} {:>10} {:>10} {:>10} {:>14}",
            label(kind),
            duration(t.median_ns),
            duration(t.p99_ns),
            duration(t.max_ns),
            ratio(t.median_ns, r.walk().median_ns)
        );
    }
    let _ = writeln!(
        out,
        "\ncold start (walk from the seeds, {} random wrenches): median {}, max {}",
        args.cold,
        duration(r.cold.median_ns),
        duration(r.cold.max_ns)
    );
    let _ = match r.qhull_ms {
        Some(q) => writeln!(
            out,
            "offline phase: median {:.2} ms; qhull (Qt) on the same wrenches: median {:.2} ms, \
             {} as long",
            r.offline_ms,
            q,
            ratio(q, r.offline_ms)
        ),
        None => writeln!(
            out,
            "offline phase: median {:.2} ms (qhull: build with --features qhull-compare)",
            r.offline_ms
        ),
    };
    out
}

/// One row per cone size, as text.
fn sizes_text(args: &Args, machine: &Value, instants: usize, rows: &[Row]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "graspforce bench: {}, {}, per cone size",
        args.grasp.display(),
        count(instants, "instant", "instants")
    );
    let _ = writeln!(
        out,
        "machine: {}\n",
        machine["description"].as_str().unwrap_or("unknown")
    );
    let _ = writeln!(
        out,
        "{:>5} {:>5} {:>7} {:>7} {:>11} {:>11} {:>7} {:>10} {:>10} {:>9} {:>9} {:>10} {:>9} {:>8}",
        "sides",
        "K",
        "L",
        "bases",
        "offline",
        "qhull",
        "qh/ours",
        "simplex",
        "all vert.",
        "paper",
        "walk",
        "cold max",
        "simp/walk",
        "all/walk"
    );
    for r in rows {
        let (qhull, qratio) = match r.qhull_ms {
            Some(q) => (format!("{q:.2} ms"), ratio(q, r.offline_ms)),
            None => ("-".to_owned(), "-".to_owned()),
        };
        let _ = writeln!(
            out,
            "{:>5} {:>5} {:>7} {:>7} {:>8.2} ms {:>11} {:>7} {:>10} {:>10} {:>9} {:>9} {:>10} {:>9} {:>8}",
            r.sides,
            r.wrenches,
            r.vertices,
            r.bases,
            r.offline_ms,
            qhull,
            qratio,
            duration(r.online(MethodKind::Simplex).median_ns),
            duration(r.online(MethodKind::AllVertices).median_ns),
            duration(r.online(MethodKind::Paper).median_ns),
            duration(r.walk().median_ns),
            duration(r.cold.max_ns),
            ratio(r.online(MethodKind::Simplex).median_ns, r.walk().median_ns),
            ratio(
                r.online(MethodKind::AllVertices).median_ns,
                r.walk().median_ns
            ),
        );
    }
    let _ = writeln!(
        out,
        "\nonline columns are medians per instant; cold max is the slowest of {} cold starts",
        args.cold
    );
    out
}
