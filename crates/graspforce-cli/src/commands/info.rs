//! `graspforce info`: the offline table of a grasp, summarized.

use crate::failure::Failure;
use crate::io::load::load_grasp;
use crate::io::stdio::print;
use crate::num::Num;
use crate::offline::{BuildArgs, refused};
use crate::words::contact_list;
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
    let grasp = load_grasp(&args.grasp)?;
    let contacts = Contacts::of(&grasp);
    let table = match args.build.build(&grasp) {
        Ok(t) => t,
        Err(e @ Error::NotForceClosure { .. }) => {
            if args.json {
                let unresisted = match &e {
                    Error::NotForceClosure { unresisted, .. } => *unresisted,
                    _ => None,
                };
                let mut v = json!({
                    "contacts": grasp.len(),
                    "friction_sides": grasp.friction_sides(),
                    "primitive_wrenches": grasp.wrench_count(),
                    "force_closure": false,
                    "unresisted_wrench": unresisted,
                    "vertices": Value::Null,
                });
                contacts.add_json(&mut v);
                // The grasp's verdict is the exit code, whether or not anyone read the JSON.
                match print(&json_text(&v)) {
                    Ok(()) | Err(Failure::ReaderGone) => {}
                    Err(other) => return Err(other),
                }
            }
            return Err(refused(&args.grasp, &grasp, e));
        }
        Err(e) => return Err(refused(&args.grasp, &grasp, e)),
    };
    let summary = Summary::of(&table, contacts);
    if args.json {
        print(&json_text(&summary.json()))
    } else {
        print(&summary.text(&args.grasp))
    }
}

/// Pretty JSON and a newline.
fn json_text(v: &Value) -> String {
    let mut s = serde_json::to_string_pretty(v).expect("JSON of plain values");
    s.push('\n');
    s
}

/// What `info` says of the contacts, from the grasp alone: their models, the generators
/// that linearize each, and the cone sides of those with their own.
struct Contacts {
    /// Each model by name, in the order point, frictionless, soft, with its contacts
    /// (1-based).
    models: Vec<(&'static str, Vec<usize>)>,
    /// The generators (primitive wrenches) of each contact.
    generators: Vec<usize>,
    /// The generator sets in words, each with the contacts that have it.
    sets: Vec<String>,
    /// The contacts with their own `friction_sides` (1-based) and their number.
    own_sides: Vec<(usize, usize)>,
    /// `inscribed` or `circumscribed`.
    approximation: &'static str,
}

/// The models `info` lists, in its order (the names a grasp file uses).
const MODELS: [&str; 3] = ["point", "frictionless", "soft"];

impl Contacts {
    fn of(grasp: &Grasp) -> Contacts {
        let mut models: Vec<(&'static str, Vec<usize>)> =
            MODELS.iter().map(|&m| (m, Vec::new())).collect();
        for (i, c) in grasp.contacts().iter().enumerate() {
            let name = c.model().name();
            match models.iter_mut().find(|(m, _)| *m == name) {
                Some((_, list)) => list.push(i + 1),
                None => models.push((name, vec![i + 1])),
            }
        }
        // The generator set of each contact in words; contacts with the same one together,
        // in the order they first appear.
        let mut sets: Vec<(String, Vec<usize>)> = Vec::new();
        for i in 0..grasp.len() {
            let set = generator_set(grasp, i);
            match sets.iter_mut().find(|(s, _)| *s == set) {
                Some((_, list)) => list.push(i + 1),
                None => sets.push((set, vec![i + 1])),
            }
        }
        let sets = sets
            .into_iter()
            .map(|(set, list)| {
                let per = if list.len() > 1 { " per contact" } else { "" };
                format!("{set}{per} ({})", contact_list(&list))
            })
            .collect();
        Contacts {
            models,
            generators: (0..grasp.len()).map(|i| grasp.generators_of(i)).collect(),
            sets,
            own_sides: (grasp.contacts().iter().enumerate())
                .filter_map(|(i, c)| c.friction_sides().map(|n| (i + 1, n)))
                .collect(),
            approximation: grasp.cone_approximation().name(),
        }
    }

    /// Adds `models`, `generators` and `cone_approximation` to `info --json`'s object.
    fn add_json(&self, v: &mut Value) {
        let models: serde_json::Map<String, Value> = (self.models.iter())
            .map(|(m, list)| (m.to_string(), json!(list)))
            .collect();
        v["models"] = Value::Object(models);
        v["generators"] = json!(self.generators);
        v["cone_approximation"] = json!(self.approximation);
    }

    /// The `contact models` line: `2 point, 1 frictionless, 1 soft`.
    fn models_text(&self) -> String {
        let present: Vec<String> = (self.models.iter())
            .filter(|(_, list)| !list.is_empty())
            .map(|(m, list)| format!("{} {m}", list.len()))
            .collect();
        present.join(", ")
    }

    /// The `friction cone sides` line: the grasp's, and those of contacts with their own.
    fn sides_text(&self, sides: usize) -> String {
        if self.own_sides.is_empty() {
            return sides.to_string();
        }
        let own: Vec<String> = (self.own_sides.iter())
            .map(|(i, n)| format!("{n} at contact {i}"))
            .collect();
        format!("{sides} (their own friction_sides: {})", own.join(", "))
    }
}

/// The generators of contact `i` in words, with their count (see the library's
/// `grasp::model`): a point contact's `n` cone edges (eq. 5); a frictionless contact's one
/// push along the normal; a soft contact's two pure torsions (the poles of its limit
/// surface) and rings of `n` at several torsion levels.
fn generator_set(grasp: &Grasp, i: usize) -> String {
    let c = &grasp.contacts()[i];
    let (n, k) = (grasp.sides_of(i), grasp.generators_of(i));
    match c.model().name() {
        "frictionless" => "frictionless: 1 push along the normal".to_owned(),
        "soft" if c.torsional_friction() == 0.0 => {
            format!("soft without torsional friction: {k} cone edges, as a point contact")
        }
        "soft" if c.friction() == 0.0 => {
            format!("soft without friction: {k} poles (pure torsion about the normal)")
        }
        "soft" => format!(
            "soft: 2 poles + {} rings of {n} = {k} generators",
            k.saturating_sub(2) / n.max(1)
        ),
        model => format!("{model}: {k} cone edges"),
    }
}

struct Summary {
    of_contacts: Contacts,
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
    fn of(t: &ForceTable, of_contacts: Contacts) -> Summary {
        let p = t.polytope();
        let mut histogram = BTreeMap::new();
        for l in 0..p.len() {
            *histogram.entry(t.neighbours(l).len()).or_insert(0) += 1;
        }
        Summary {
            of_contacts,
            contacts: t.contacts(),
            sides: t.grasp().friction_sides(),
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
        let mut v = json!({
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
        });
        self.of_contacts.add_json(&mut v);
        v
    }

    /// The readable summary: one `name  value` line each; raw numbers (epsilon, the
    /// hardest wrench) in the shortest form that reads back exactly.
    fn text(&self, path: &std::path::Path) -> String {
        let hist: Vec<String> = self
            .histogram
            .iter()
            .map(|(k, v)| format!("{v} with {k}"))
            .collect();
        let of = &self.of_contacts;
        let mut rows = vec![
            ("grasp", path.display().to_string()),
            ("contacts", self.contacts.to_string()),
            ("contact models", of.models_text()),
            ("friction cone sides", of.sides_text(self.sides)),
        ];
        if of.approximation != "inscribed" {
            rows.push((
                "cone approximation",
                format!(
                    "{}: generators scaled out until they enclose the exact cones and limit \
                     surfaces (sigma is a lower bound on the exact one, forces may leave the \
                     exact cones)",
                    of.approximation
                ),
            ));
        }
        for (j, set) in of.sets.iter().enumerate() {
            rows.push((if j == 0 { "generators" } else { "" }, set.clone()));
        }
        rows.extend([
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
        ]);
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
