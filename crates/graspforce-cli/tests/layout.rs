//! The command's modules form a one-way chain: every `crate::` and `super::` path in the
//! code of `src/` (use lines and inline paths, not comments) names a module below the one
//! it is written in, never one above it or the same layer's neighbour; every module file
//! has its place in [`CHAIN`]; no `mod.rs` (a module's folder sits beside its `foo.rs`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The modules from the top of the chain down; each may use only those after it.
const CHAIN: &[&str] = &[
    "main",
    "commands",
    "commands::bench",
    "commands::bench::gap",
    "commands::bench::machine",
    "commands::bench::progress",
    "commands::bench::timing",
    "commands::build",
    "commands::info",
    "commands::plot",
    "commands::plot::figure",
    "commands::quality",
    "commands::quality::list",
    "commands::solve",
    "commands::solve::pipeline",
    "commands::solve::rows",
    "commands::solve::summary",
    "commands::solve::samples",
    "offline",
    "io",
    "io::source",
    "io::load",
    "io::output",
    "io::stdio",
    "io::signals",
    "io::paths",
    "io::write_failure",
    "io::patient",
    "contact",
    "failure",
    "flags",
    "num",
    "words",
];

fn src() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Every `.rs` file under `dir`, with its module path (`main` for main.rs).
fn modules(dir: &Path, prefix: &str, out: &mut BTreeMap<String, PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
        let name = match prefix {
            "" => stem.clone(),
            p => format!("{p}::{stem}"),
        };
        if path.is_dir() {
            modules(&path, &name, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            assert_ne!(
                stem,
                "mod",
                "{}: a module folder beside its file instead",
                path.display()
            );
            out.insert(name, path);
        }
    }
}

/// The code of a file without its comments, string literals and test module.
fn code(text: &str) -> String {
    let text = text.split("#[cfg(test)]").next().unwrap();
    let mut out = String::new();
    for line in text.lines() {
        let line = match line.find("//") {
            Some(i) => &line[..i],
            None => line,
        };
        let mut in_string = false;
        let mut prev = ' ';
        for c in line.chars() {
            if c == '"' && prev != '\\' && prev != '\'' {
                in_string = !in_string;
            } else if !in_string {
                out.push(c);
            }
            prev = c;
        }
        out.push('\n');
    }
    out
}

/// The paths after `crate::` or `super::` in `code`, each as its words (`{a, b::c}`
/// groups expanded), with `super` replaced by the parent of `module`.
fn paths(module: &str, code: &str) -> Vec<Vec<String>> {
    let mut found = Vec::new();
    let bytes = code.as_bytes();
    for start in ["crate::", "super::"] {
        let mut from = 0;
        while let Some(at) = code[from..].find(start) {
            let at = from + at;
            from = at + start.len();
            if at > 0 && (bytes[at - 1].is_ascii_alphanumeric() || b"_:$".contains(&bytes[at - 1]))
            {
                continue;
            }
            let mut base: Vec<String> = match start {
                "crate::" => Vec::new(),
                _ => {
                    let mut parts: Vec<String> = module.split("::").map(str::to_owned).collect();
                    parts.pop();
                    parts
                }
            };
            let mut rest = &code[from..];
            // Further `super::`.
            while let Some(r) = rest.strip_prefix("super::") {
                base.pop();
                rest = r;
            }
            found.extend(expand(&base, rest));
        }
    }
    found
}

/// The full paths of a path's tail `rest` (which may open a `{...}` group).
fn expand(base: &[String], rest: &str) -> Vec<Vec<String>> {
    let mut path = base.to_vec();
    let mut chars = rest.char_indices().peekable();
    let mut word = String::new();
    while let Some((i, c)) = chars.next() {
        if c.is_alphanumeric() || c == '_' {
            word.push(c);
        } else if c == ':' && chars.peek().is_some_and(|&(_, d)| d == ':') {
            chars.next();
            path.push(std::mem::take(&mut word));
        } else if c == '{' && word.is_empty() {
            let group = &rest[i + 1..];
            let mut depth = 1;
            let mut end = group.len();
            for (j, d) in group.char_indices() {
                match d {
                    '{' => depth += 1,
                    '}' => depth -= 1,
                    _ => {}
                }
                if depth == 0 {
                    end = j;
                    break;
                }
            }
            let mut out = Vec::new();
            let mut part_depth = 0;
            let mut part = String::new();
            for d in group[..end].chars().chain([',']) {
                match d {
                    '{' => part_depth += 1,
                    '}' => part_depth -= 1,
                    _ => {}
                }
                if d == ',' && part_depth == 0 {
                    let p = part.trim();
                    if !p.is_empty() {
                        out.extend(expand(&path, p));
                    }
                    part.clear();
                } else {
                    part.push(d);
                }
            }
            return out;
        } else {
            break;
        }
    }
    if !word.is_empty() && word != "self" {
        path.push(word);
    }
    vec![path]
}

/// The module a path names: the longest prefix of it that is a module, or `main`.
fn target(path: &[String], known: &BTreeMap<String, PathBuf>) -> String {
    (1..=path.len())
        .rev()
        .map(|k| path[..k].join("::"))
        .find(|m| known.contains_key(m))
        .unwrap_or_else(|| "main".to_owned())
}

/// Every arrow that goes up the chain or sideways, as `from -> to (path)`.
fn back_edges(files: &BTreeMap<String, String>) -> Vec<String> {
    let known: BTreeMap<String, PathBuf> =
        files.keys().map(|m| (m.clone(), PathBuf::new())).collect();
    let rank = |m: &str| CHAIN.iter().position(|c| *c == m);
    let mut bad = Vec::new();
    for (module, text) in files {
        let from = rank(module).unwrap_or_else(|| panic!("{module} has no place in CHAIN"));
        for path in paths(module, &code(text)) {
            let to = target(&path, &known);
            if to == *module {
                continue;
            }
            let rank_to = rank(&to).unwrap_or_else(|| panic!("{to} has no place in CHAIN"));
            if rank_to <= from {
                bad.push(format!("{module} -> {to} ({})", path.join("::")));
            }
        }
    }
    bad
}

fn sources() -> BTreeMap<String, String> {
    let mut found = BTreeMap::new();
    modules(&src(), "", &mut found);
    found
        .into_iter()
        .map(|(m, p)| (m, std::fs::read_to_string(p).unwrap()))
        .collect()
}

#[test]
fn every_module_has_its_place_and_no_path_runs_up_the_chain() {
    let files = sources();
    for module in CHAIN {
        assert!(
            files.contains_key(*module),
            "{module} is in CHAIN but not in src/"
        );
    }
    let bad = back_edges(&files);
    assert!(bad.is_empty(), "paths up the chain:\n{}", bad.join("\n"));
}

#[test]
fn a_path_up_the_chain_or_to_the_root_is_found() {
    let mut files = sources();
    let paths_rs = files.get_mut("io::paths").unwrap();
    paths_rs.insert_str(0, "use crate::commands::build::Args;\n");
    let words = files.get_mut("words").unwrap();
    words.insert_str(
        0,
        "fn f() { crate::io::{load::load_grasp, paths::is_dash}; }\n",
    );
    let list = files.get_mut("commands::quality::list").unwrap();
    list.insert_str(0, "use super::super::bench::Args;\nuse crate::Failure;\n");
    let bad = back_edges(&files);
    for expected in [
        "io::paths -> commands::build (commands::build::Args)",
        "words -> io::load (io::load::load_grasp)",
        "words -> io::paths (io::paths::is_dash)",
        "commands::quality::list -> commands::bench (commands::bench::Args)",
        "commands::quality::list -> main (Failure)",
    ] {
        assert!(
            bad.iter().any(|b| b == expected),
            "{expected} not in {bad:?}"
        );
    }
    assert_eq!(bad.len(), 5, "{bad:?}");
}
