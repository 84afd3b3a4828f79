//! The modules of each library crate form a one-way chain: the order in [`CHAINS`] (for a
//! module with submodules not listed there, the order of its `mod` lines; `cargo fmt`
//! sorts those, so the chains that are not alphabetical are listed) is the chain, and a
//! module may use only the modules before it. This test reads every `crate::` and
//! `super::` path in the code of `graspforce-core` and `graspforce` (`use` lines and inline
//! paths; comments, doc comments, strings and `#[cfg(test)]` modules are left out) and
//! fails on an arrow up the chain or a circle, naming the file, the line and the path.
//!
//! A submodule may use the items of its parent (`super::Polytope` from `polytope/wrap.rs`):
//! the parent is the module the submodule belongs to, not a module beside it.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// The chains, first module first: (crate directory, module path, modules in order). Each
/// must list exactly the modules its `mod` lines declare.
const CHAINS: &[(&str, &str, &[&str])] = &[
    (
        "graspforce-core",
        "",
        &[
            "math",
            "linalg",
            "text",
            "error",
            "fallible",
            "cone",
            "csr",
            "grasp",
            "polytope",
            "vertex_blocks",
            "table",
            "force_map",
            "table_file",
            "solution",
            "kind",
            "scale",
            "mapped",
            "methods",
            "certificate",
            "force_check",
        ],
    ),
    ("graspforce-core", "polytope", &["basis", "scan", "check"]),
    (
        "graspforce",
        "",
        &[
            "error",
            "alloc",
            "grasp",
            "polytope",
            "budget",
            "build",
            "quality",
            "methods",
            "facets",
            "table_file",
            "trajectory",
            "exact",
            "batch",
        ],
    ),
];

/// One use of a module by another: `from` uses `to` at `file:line` through `path`.
#[derive(Debug, Clone)]
struct Arrow {
    from: String,
    to: String,
    file: String,
    line: usize,
    path: String,
}

/// The code of a Rust file without comments, doc comments, string and character literals
/// (each replaced by spaces, so that line numbers stay), and without a trailing
/// `#[cfg(test)] mod tests { ... }`.
fn code_of(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    let blank = |out: &mut Vec<u8>, c: u8| out.push(if c == b'\n' { b'\n' } else { b' ' });
    while i < b.len() {
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                out.push(b' ');
                i += 1;
            }
        } else if b[i..].starts_with(b"/*") {
            let mut depth = 0;
            while i < b.len() {
                if b[i..].starts_with(b"/*") {
                    depth += 1;
                    out.extend_from_slice(b"  ");
                    i += 2;
                } else if b[i..].starts_with(b"*/") {
                    depth -= 1;
                    out.extend_from_slice(b"  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    blank(&mut out, b[i]);
                    i += 1;
                }
            }
        } else if b[i] == b'r' && (b.get(i + 1) == Some(&b'"') || b.get(i + 1) == Some(&b'#')) {
            // A raw string r"..." or r#"..."#.
            let mut j = i + 1;
            let mut hashes = 0;
            while b.get(j) == Some(&b'#') {
                hashes += 1;
                j += 1;
            }
            if b.get(j) != Some(&b'"') {
                out.push(b[i]);
                i += 1;
                continue;
            }
            let mut close = vec![b'"'];
            close.extend(std::iter::repeat_n(b'#', hashes));
            j += 1;
            while j < b.len() && !b[j..].starts_with(&close) {
                j += 1;
            }
            let end = (j + close.len()).min(b.len());
            for &c in &b[i..end] {
                blank(&mut out, c);
            }
            i = end;
        } else if b[i] == b'"' {
            out.push(b' ');
            i += 1;
            while i < b.len() && b[i] != b'"' {
                if b[i] == b'\\' {
                    blank(&mut out, b[i]);
                    i += 1;
                }
                if i < b.len() {
                    blank(&mut out, b[i]);
                    i += 1;
                }
            }
            out.push(b' ');
            i += 1;
        } else if b[i] == b'\''
            && (b.get(i + 2) == Some(&b'\'')
                || (b.get(i + 1) == Some(&b'\\') && b.get(i + 3) == Some(&b'\'')))
        {
            // A character literal ('x' or '\n'); a lifetime is left alone.
            let len = if b[i + 1] == b'\\' { 4 } else { 3 };
            out.extend(std::iter::repeat_n(b' ', len));
            i += len;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    let code = String::from_utf8(out).expect("blanking keeps UTF-8 whole");
    match code.find("#[cfg(test)]\nmod tests {") {
        Some(at) => code[..at].to_owned(),
        None => code,
    }
}

/// The modules a `mod` file declares, in order: `mod x;` and `pub mod x;` (any visibility,
/// any attributes), not inline modules (`mod x { ... }`) and not `#[cfg(test)]` ones.
fn declared_modules(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut test_next = false;
    for line in code.lines() {
        let t = line.trim();
        if t.starts_with("#[cfg(test)]") {
            test_next = true;
            continue;
        }
        if t.starts_with("#[") {
            continue;
        }
        let rest = t
            .strip_prefix("pub(crate) ")
            .or_else(|| t.strip_prefix("pub(super) "))
            .or_else(|| t.strip_prefix("pub "))
            .unwrap_or(t);
        if let Some(name) = rest.strip_prefix("mod ").and_then(|r| r.strip_suffix(';'))
            && !test_next
        {
            out.push(name.trim().to_owned());
        }
        test_next = false;
    }
    out
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// The first segments named by the paths that start at `at` (just after `crate::` or
/// `super::`): one for `a::b`, each of the group for `{a::b, c, d::{e}}`.
fn first_segments(code: &str, at: usize) -> Vec<String> {
    let rest = &code[at..];
    let rest = rest.trim_start();
    if let Some(group) = rest.strip_prefix('{') {
        // The top level of a group.
        let mut depth = 0;
        let mut names = Vec::new();
        let mut item = String::new();
        for c in group.chars() {
            match c {
                '{' => {
                    depth += 1;
                    item.push(c);
                }
                '}' if depth == 0 => break,
                '}' => {
                    depth -= 1;
                    item.push(c);
                }
                ',' if depth == 0 => {
                    names.push(std::mem::take(&mut item));
                }
                _ => item.push(c),
            }
        }
        names.push(item);
        names
            .iter()
            .map(|n| {
                n.trim()
                    .chars()
                    .take_while(|&c| is_ident(c))
                    .collect::<String>()
            })
            .filter(|n| !n.is_empty())
            .collect()
    } else {
        let name: String = rest.chars().take_while(|&c| is_ident(c)).collect();
        if name.is_empty() { vec![] } else { vec![name] }
    }
}

/// Every `prefix` path in `code` (`crate::` or `super::`), with its line and the first
/// segments it names.
fn paths(code: &str, prefix: &str) -> Vec<(usize, usize, Vec<String>)> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(found) = code[from..].find(prefix) {
        let at = from + found;
        from = at + prefix.len();
        // A whole word: not `graspforce_crate::` or `my_super::`.
        if code[..at].chars().next_back().is_some_and(is_ident) {
            continue;
        }
        let line = code[..at].matches('\n').count() + 1;
        out.push((at, line, first_segments(code, at + prefix.len())));
    }
    out
}

/// The source file of module `path` (`["polytope", "wrap"]`) under `src`, and whether it
/// is a `mod.rs`-style file or a `name.rs` (its submodules are in `name/` either way).
fn module_file(src: &Path, path: &[String]) -> Option<PathBuf> {
    let joined: PathBuf = path.iter().collect();
    let flat = src.join(&joined).with_extension("rs");
    let nested = src.join(&joined).join("mod.rs");
    if flat.is_file() {
        Some(flat)
    } else if nested.is_file() {
        Some(nested)
    } else {
        None
    }
}

/// The names a `pub use` of a module file re-exports, and the module of its own each
/// comes from: `pub use error::{Error, Result};` maps `Error` and `Result` to `error`.
fn reexports(code: &str, own: &[String]) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    for stmt in code.split(';') {
        let t = stmt.trim();
        let Some(rest) = t
            .strip_prefix("pub use ")
            .or_else(|| t.strip_prefix("pub(crate) use "))
        else {
            continue;
        };
        let module: String = rest.chars().take_while(|&c| is_ident(c)).collect();
        if !own.contains(&module) {
            continue;
        }
        let after = &rest[module.len()..];
        let Some(after) = after.strip_prefix("::") else {
            continue;
        };
        for name in first_segments(after, 0) {
            out.insert(name, module.clone());
        }
        // `pub use x::{a as b}`: the alias too.
        for part in after.split(',') {
            if let Some((_, alias)) = part.split_once(" as ") {
                let alias: String = alias.trim().chars().take_while(|&c| is_ident(c)).collect();
                out.insert(alias, module.clone());
            }
        }
    }
    out
}

/// The arrows among the modules declared by the module file `dir_path` (the crate root
/// for `[]`): for each of its child modules, every path of its files (its own and its
/// descendants') that names a sibling, through `crate::` (when the parent is the root, or
/// spelled out to the parent) or through `super::` (from the child's own file).
fn arrows_among_children(src: &Path, parent: &[String]) -> (Vec<String>, Vec<Arrow>) {
    let parent_file = if parent.is_empty() {
        src.join("lib.rs")
    } else {
        module_file(src, parent).expect("the module's file")
    };
    let parent_code = code_of(&fs::read_to_string(&parent_file).expect("readable"));
    let mut children = declared_modules(&parent_code);
    let crate_dir = src.parent().and_then(Path::file_name).expect("crate dir");
    let listed = CHAINS
        .iter()
        .find(|(c, p, _)| *c == crate_dir.to_str().expect("UTF-8") && *p == parent.join("::"));
    if let Some((c, p, chain)) = listed {
        let mut declared = children.clone();
        declared.sort();
        let mut wanted: Vec<String> = chain.iter().map(|m| m.to_string()).collect();
        wanted.sort();
        assert_eq!(
            declared, wanted,
            "{c} `{p}`: the chain must list every module"
        );
        children = chain.iter().map(|m| m.to_string()).collect();
    }
    let names = reexports(&parent_code, &children);
    let mut arrows = Vec::new();
    for child in &children {
        let mut path = parent.to_vec();
        path.push(child.clone());
        let Some(file) = module_file(src, &path) else {
            continue;
        };
        let mut files = vec![(file.clone(), path.clone())];
        // The child's own submodules, recursively: their `crate::` paths count for the
        // child (a file of `polytope/` using `crate::budget` is `polytope` using it).
        let mut stack = vec![path.clone()];
        while let Some(p) = stack.pop() {
            let f = module_file(src, &p).expect("listed");
            let code = code_of(&fs::read_to_string(&f).expect("readable"));
            for sub in declared_modules(&code) {
                let mut q = p.clone();
                q.push(sub);
                if let Some(g) = module_file(src, &q) {
                    files.push((g, q.clone()));
                    stack.push(q);
                }
            }
        }
        for (f, module_path) in files {
            let code = code_of(&fs::read_to_string(&f).expect("readable"));
            let rel = f
                .strip_prefix(src.parent().expect("crate dir"))
                .unwrap_or(&f);
            let mut note = |line: usize, target: &str, shown: &str| {
                let target = names.get(target).map_or(target, String::as_str);
                if target != child && children.iter().any(|c| c == target) {
                    arrows.push(Arrow {
                        from: child.clone(),
                        to: target.to_owned(),
                        file: rel.display().to_string(),
                        line,
                        path: shown.to_owned(),
                    });
                }
            };
            // `crate::` paths: the first segment below `parent`.
            for (_, line, segments) in paths(&code, "crate::") {
                for s in segments {
                    if parent.is_empty() {
                        note(line, &s, &format!("crate::{s}"));
                    }
                }
            }
            if !parent.is_empty() {
                // `crate::parent::sibling` spelled out.
                let spelled = format!("crate::{}::", parent.join("::"));
                for (_, line, segments) in paths(&code, &spelled) {
                    for s in segments {
                        note(line, &s, &format!("{spelled}{s}"));
                    }
                }
            }
            // `super::` from the child's own file names its siblings (or the parent's
            // items, which are allowed).
            if module_path.len() == parent.len() + 1 {
                for (_, line, segments) in paths(&code, "super::") {
                    for s in segments {
                        note(line, &s, &format!("super::{s}"));
                    }
                }
            }
        }
    }
    (children, arrows)
}

/// The arrows up the chain and a circle (if any), in words.
fn faults(children: &[String], arrows: &[Arrow]) -> Vec<String> {
    let rank = |m: &str| children.iter().position(|c| c == m).expect("a child");
    let mut out = Vec::new();
    for a in arrows {
        if rank(&a.to) > rank(&a.from) {
            out.push(format!(
                "{}:{}: `{}` uses `{}` ({}), which comes after it in the chain",
                a.file, a.line, a.from, a.to, a.path
            ));
        }
    }
    // A circle: depth-first search over the module graph.
    let n = children.len();
    let mut next: Vec<Vec<usize>> = vec![Vec::new(); n];
    for a in arrows {
        let (f, t) = (rank(&a.from), rank(&a.to));
        if !next[f].contains(&t) {
            next[f].push(t);
        }
    }
    let mut state = vec![0u8; n];
    let mut stack = Vec::new();
    fn visit(
        v: usize,
        next: &[Vec<usize>],
        state: &mut [u8],
        stack: &mut Vec<usize>,
    ) -> Option<Vec<usize>> {
        state[v] = 1;
        stack.push(v);
        for &w in &next[v] {
            if state[w] == 1 {
                let at = stack.iter().position(|&x| x == w).expect("on the stack");
                let mut circle = stack[at..].to_vec();
                circle.push(w);
                return Some(circle);
            }
            if state[w] == 0
                && let Some(c) = visit(w, next, state, stack)
            {
                return Some(c);
            }
        }
        stack.pop();
        state[v] = 2;
        None
    }
    for v in 0..n {
        if state[v] == 0
            && let Some(circle) = visit(v, &next, &mut state, &mut stack)
        {
            let words: Vec<&str> = circle.iter().map(|&i| children[i].as_str()).collect();
            out.push(format!("a circle: {}", words.join(" -> ")));
            break;
        }
    }
    out
}

/// Every module with submodules under `src`, the root first.
fn parents(src: &Path) -> Vec<Vec<String>> {
    let mut out = vec![Vec::new()];
    let mut at = 0;
    while at < out.len() {
        let p = out[at].clone();
        at += 1;
        let file = if p.is_empty() {
            src.join("lib.rs")
        } else {
            module_file(src, &p).expect("listed")
        };
        let code = code_of(&fs::read_to_string(&file).expect("readable"));
        for child in declared_modules(&code) {
            let mut q = p.clone();
            q.push(child);
            if let Some(f) = module_file(src, &q) {
                let sub = code_of(&fs::read_to_string(&f).expect("readable"));
                if !declared_modules(&sub).is_empty() {
                    out.push(q);
                }
            }
        }
    }
    out
}

/// Every fault of the crate whose sources are in `src`.
fn crate_faults(src: &Path) -> Vec<String> {
    let mut out = Vec::new();
    for parent in parents(src) {
        let (children, arrows) = arrows_among_children(src, &parent);
        let scope = if parent.is_empty() {
            "the crate root".to_owned()
        } else {
            parent.join("::")
        };
        out.extend(
            faults(&children, &arrows)
                .into_iter()
                .map(|f| format!("{scope}: {f}")),
        );
    }
    out
}

fn crates_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("crates/")
        .to_owned()
}

#[test]
fn the_core_is_a_one_way_chain() {
    let faults = crate_faults(&crates_dir().join("graspforce-core/src"));
    assert!(faults.is_empty(), "{}", faults.join("\n"));
}

#[test]
fn the_std_crate_is_a_one_way_chain() {
    let faults = crate_faults(&crates_dir().join("graspforce/src"));
    assert!(faults.is_empty(), "{}", faults.join("\n"));
}

/// The reader itself: it sees `use` groups, inline paths and `super::`, not comments or
/// strings, and it finds an arrow up and a circle.
#[test]
fn the_reader_finds_an_arrow_up_and_a_circle() {
    let code = code_of(
        "// crate::zeta in a comment\n/// crate::zeta in a doc\nuse crate::{alpha::A, \
         beta};\nfn f() { let s = \"crate::zeta\"; crate::gamma::g(); super::delta::d(); }\n\
         #[cfg(test)]\nmod tests {\n use crate::zeta; }\n",
    );
    let crate_paths: Vec<String> = paths(&code, "crate::")
        .into_iter()
        .flat_map(|(_, _, s)| s)
        .collect();
    assert_eq!(crate_paths, ["alpha", "beta", "gamma"]);
    let super_paths: Vec<(usize, Vec<String>)> = paths(&code, "super::")
        .into_iter()
        .map(|(_, line, s)| (line, s))
        .collect();
    assert_eq!(super_paths, [(4, vec!["delta".to_owned()])]);
    let children: Vec<String> = ["a", "b", "c"].map(String::from).to_vec();
    let arrow = |from: &str, to: &str| Arrow {
        from: from.into(),
        to: to.into(),
        file: "f.rs".into(),
        line: 1,
        path: format!("crate::{to}"),
    };
    assert!(faults(&children, &[arrow("b", "a"), arrow("c", "a")]).is_empty());
    let up = faults(&children, &[arrow("a", "b")]);
    assert_eq!(up.len(), 1, "{up:?}");
    let circle = faults(
        &children,
        &[arrow("b", "a"), arrow("a", "c"), arrow("c", "b")],
    );
    assert!(
        circle.iter().any(|f| f.starts_with("a circle")),
        "{circle:?}"
    );
}
