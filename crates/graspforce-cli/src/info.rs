//! `graspforce info`: the offline table of a grasp, summarized.

use crate::Failure;
use crate::offline::BuildArgs;
use crate::output::{self, Num};
use graspforce::{Error, ForceTable, Grasp, Quality};

use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The grasp file (TOML, or JSON with the same fields).
    grasp: PathBuf,
    /// Print JSON instead of a readable summary.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    build: BuildArgs,
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let grasp = Grasp::load(&args.grasp)?;
    let k = grasp.len() * grasp.friction_sides;
    let table = match args.build.build(&grasp) {
        Ok(t) => t,
        Err(e @ Error::NotForceClosure { .. }) => {
            if args.json {
                let unresisted = match &e {
                    Error::NotForceClosure { unresisted, .. } => *unresisted,
                    _ => None,
                };
                let v = json!({
                    "contacts": grasp.len(),
                    "friction_sides": grasp.friction_sides,
                    "primitive_wrenches": k,
                    "force_closure": false,
                    "unresisted_wrench": unresisted,
                    "vertices": Value::Null,
                });
                // The grasp's verdict is the exit code, whether or not anyone read the JSON.
                match output::print(&json_text(&v)) {
                    Ok(()) | Err(Failure::ReaderGone) => {}
                    Err(other) => return Err(other),
                }
            }
            return Err(Failure::about(&args.grasp, e));
        }
        Err(e) => return Err(Failure::about(&args.grasp, e)),
    };
    let summary = Summary::of(&table);
    if args.json {
        output::print(&json_text(&summary.json()))
    } else {
        output::print(&summary.text(&args.grasp))
    }
}

/// Pretty JSON and a newline.
fn json_text(v: &Value) -> String {
    let mut s = serde_json::to_string_pretty(v).expect("JSON of plain values");
    s.push('\n');
    s
}

struct Summary {
    contacts: usize,
    sides: usize,
    wrenches: usize,
    vertices: usize,
    degenerate: usize,
    bases: usize,
    histogram: BTreeMap<usize, usize>,
    unmatched: usize,
    offline_ms: f64,
    bytes: usize,
    quality: Quality,
}

impl Summary {
    fn of(t: &ForceTable) -> Summary {
        let p = t.polytope();
        let mut histogram = BTreeMap::new();
        for l in 0..p.len() {
            *histogram.entry(t.neighbours(l).len()).or_insert(0) += 1;
        }
        Summary {
            contacts: t.contacts(),
            sides: t.grasp().friction_sides,
            wrenches: t.wrenches().len(),
            vertices: p.len(),
            degenerate: (0..p.len()).filter(|&l| t.incident(l).len() > 6).count(),
            bases: t.bases().len(),
            histogram,
            unmatched: p.unmatched_faces() + p.unmatched_ridges(),
            offline_ms: t.offline_time().as_secs_f64() * 1e3,
            bytes: t.heap_bytes(),
            quality: Quality::of(t),
        }
    }

    fn max_adjacency(&self) -> usize {
        self.histogram.keys().copied().max().unwrap_or(0)
    }

    fn json(&self) -> Value {
        let hist: serde_json::Map<String, Value> = self
            .histogram
            .iter()
            .map(|(k, v)| (k.to_string(), json!(v)))
            .collect();
        json!({
            "contacts": self.contacts,
            "friction_sides": self.sides,
            "primitive_wrenches": self.wrenches,
            "vertices": self.vertices,
            "max_adjacency": self.max_adjacency(),
            "adjacency_histogram": hist,
            "force_closure": true,
            "offline_ms": self.offline_ms,
            "degenerate_vertices": self.degenerate,
            "bases": self.bases,
            "unmatched_faces": self.unmatched,
            "table_bytes": self.bytes,
            "epsilon": self.quality.epsilon,
            "epsilon_torque_scale": self.quality.torque_scale,
            "hardest_external_wrench": self.quality.hardest_external_wrench,
        })
    }

    /// The readable summary: one `name  value` line each; raw numbers (epsilon, the
    /// hardest wrench) in the shortest form that reads back exactly.
    fn text(&self, path: &std::path::Path) -> String {
        let hist: Vec<String> = self
            .histogram
            .iter()
            .map(|(k, v)| format!("{v} with {k}"))
            .collect();
        let rows = [
            ("grasp", path.display().to_string()),
            ("contacts", self.contacts.to_string()),
            ("friction cone sides", self.sides.to_string()),
            ("primitive wrenches", self.wrenches.to_string()),
            ("force closure", "yes".to_owned()),
            (
                "quality (epsilon)",
                format!(
                    "{} (Ferrari-Canny: distance from the origin to the nearest facet of \
                     the wrench hull, moments divided by {}, the farthest contact)",
                    Num(self.quality.epsilon),
                    Num(self.quality.torque_scale)
                ),
            ),
            ("hardest to resist", {
                let w = self.quality.hardest_external_wrench;
                let v = |a: &[f64]| a.iter().map(|&x| Num(x).to_string()).collect::<Vec<_>>();
                format!(
                    "an external force [{}] with moment [{}] (unit scaled norm)",
                    v(&w[..3]).join(", "),
                    v(&w[3..]).join(", ")
                )
            }),
            (
                "vertices",
                format!(
                    "{} ({} degenerate: more than six incident wrenches)",
                    self.vertices, self.degenerate
                ),
            ),
            (
                "adjacency",
                format!("at most {}; {}", self.max_adjacency(), hist.join(", ")),
            ),
            ("simplicial bases", self.bases.to_string()),
            ("offline phase", format!("{:.2} ms", self.offline_ms)),
            (
                "table size",
                format!(
                    "{} bytes ({})",
                    self.bytes,
                    graspforce::budget::human_bytes(self.bytes)
                ),
            ),
        ];
        let width = rows.iter().map(|(k, _)| k.len()).max().unwrap_or(0);
        let mut out = String::new();
        for (k, v) in rows {
            out.push_str(&format!("{k:<width$}  {v}\n"));
        }
        if self.unmatched > 0 {
            out.push_str(&format!(
                "warning: {} faces of the triangulation found no neighbour; the walk falls back \
                 to eq. 17 there\n",
                self.unmatched
            ));
        }
        out
    }
}
