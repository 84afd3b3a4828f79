//! The manual's relative links resolve: every `[text](path)`, `![alt](path)` and
//! `[label]: path` in README.md, CHANGELOG.md and docs/*.md names a file or folder of the
//! repository,
//! and a `path#anchor` (or a bare `#anchor`) into a Markdown file names one of its
//! headings (GitHub's heading ids). README.md stays the front door: at most 200 lines.
//!
//! Links inside code (fenced blocks and inline code spans) are text, not links, and
//! absolute URLs (`https:`, `mailto:`) are left to their sites.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

/// The README's length limit, in lines.
const README_MAX_LINES: usize = 200;

/// The repository's root, two folders above this crate.
fn repo_root() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    root.canonicalize().unwrap_or(root)
}

/// Every `docs/*.md`, in name order.
fn docs_files(root: &Path) -> Vec<PathBuf> {
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .expect("docs/ can be listed")
        .map(|entry| entry.expect("a docs/ entry").path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "md"))
        .collect();
    docs.sort();
    docs
}

/// README.md, CHANGELOG.md (where there is one), then every `docs/*.md`.
fn manual_files(root: &Path) -> Vec<PathBuf> {
    let mut files = vec![root.join("README.md")];
    let changelog = root.join("CHANGELOG.md");
    if changelog.exists() {
        files.push(changelog);
    }
    files.extend(docs_files(root));
    files
}

/// One link of a Markdown file: its 1-based line and its target as written.
#[derive(Debug, PartialEq)]
struct Link {
    line: usize,
    target: String,
}

/// The text of a line with its inline code spans blanked out (a span opened by a run
/// of backticks ends at the next run of the same length, as in CommonMark).
fn without_code_spans(line: &str) -> String {
    let bytes = line.as_bytes();
    let mut out = String::with_capacity(line.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'`' {
            let run = bytes[i..].iter().take_while(|&&b| b == b'`').count();
            let fence = &line[i..i + run];
            if let Some(end) = line[i + run..].find(fence) {
                let close = i + run + end + run;
                out.extend(std::iter::repeat_n(' ', close - i));
                i = close;
                continue;
            }
            out.push_str(fence);
            i += run;
            continue;
        }
        let ch = line[i..].chars().next().expect("a char at a char boundary");
        out.push(ch);
        i += ch.len_utf8();
    }
    out
}

/// The target of a link's parenthesised part, which starts just after `(`: up to the
/// matching `)`, without an optional title; `<...>` targets may hold spaces.
fn link_target(rest: &str) -> Option<String> {
    let rest = rest.trim_start();
    if let Some(inner) = rest.strip_prefix('<') {
        return inner.find('>').map(|end| inner[..end].to_string());
    }
    let mut depth = 0usize;
    for (i, ch) in rest.char_indices() {
        match ch {
            '(' => depth += 1,
            ')' if depth == 0 => {
                let target = rest[..i].split_whitespace().next().unwrap_or("");
                return Some(target.to_string());
            }
            ')' => depth -= 1,
            _ => {}
        }
    }
    None
}

/// Every link of a Markdown text, outside fenced code blocks and code spans.
fn links(text: &str) -> Vec<Link> {
    let mut found = Vec::new();
    let mut fence: Option<String> = None;
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let trimmed = raw.trim_start();
        let marker: String = trimmed
            .chars()
            .take_while(|&c| c == '`' || c == '~')
            .collect();
        if marker.len() >= 3 && marker.chars().all(|c| c == marker.chars().next().unwrap()) {
            match &fence {
                None => fence = Some(marker),
                Some(open) if marker.starts_with(open.as_str()) => fence = None,
                Some(_) => {}
            }
            continue;
        }
        if fence.is_some() {
            continue;
        }
        let plain = without_code_spans(raw);
        // A reference definition: `[label]: target`.
        let lead = plain.trim_start();
        if lead.starts_with('[')
            && let Some(close) = lead.find("]:")
            && !lead[..close].contains("](")
        {
            let target = lead[close + 2..].split_whitespace().next().unwrap_or("");
            let target = target.trim_start_matches('<').trim_end_matches('>');
            found.push(Link {
                line,
                target: target.to_string(),
            });
            continue;
        }
        // Inline links and images: `](target)`.
        let mut from = 0;
        while let Some(at) = plain[from..].find("](") {
            let start = from + at + 2;
            if let Some(target) = link_target(&plain[start..]) {
                found.push(Link { line, target });
            }
            from = start;
        }
    }
    found
}

/// GitHub's id of a heading: lower case, punctuation dropped (but `-` and `_`), each
/// space a `-`.
fn heading_id(heading: &str) -> String {
    heading
        .trim()
        .chars()
        .flat_map(char::to_lowercase)
        .filter(|&c| c.is_alphanumeric() || c == '-' || c == '_' || c == ' ')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// The ids of a Markdown text's headings (ATX `#` headings outside code blocks), with
/// GitHub's `-1`, `-2`, ... on repeated ones.
fn anchors(text: &str) -> HashSet<String> {
    let mut seen: HashMap<String, usize> = HashMap::new();
    let mut ids = HashSet::new();
    let mut in_fence = false;
    for raw in text.lines() {
        let trimmed = raw.trim_start();
        if trimmed.starts_with("```") || trimmed.starts_with("~~~") {
            in_fence = !in_fence;
            continue;
        }
        if in_fence {
            continue;
        }
        let hashes = trimmed.chars().take_while(|&c| c == '#').count();
        if !(1..=6).contains(&hashes) || !trimmed[hashes..].starts_with(' ') {
            continue;
        }
        let title = trimmed[hashes..].trim().trim_end_matches('#').trim();
        let title = title.replace('`', "");
        let base = heading_id(&title);
        let count = seen.entry(base.clone()).or_insert(0);
        let id = if *count == 0 {
            base.clone()
        } else {
            format!("{base}-{count}")
        };
        *count += 1;
        ids.insert(id);
    }
    ids
}

/// Whether a target is an absolute URL (a scheme before the first `:`, such as
/// `https:` or `mailto:`), which this test leaves alone.
fn is_url(target: &str) -> bool {
    match target.find(':') {
        Some(colon) => {
            let scheme = &target[..colon];
            !scheme.is_empty()
                && scheme
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c))
                && !target.starts_with('/')
        }
        None => false,
    }
}

/// What is wrong with the links of one file (`name` as reported, `text` its contents,
/// `dir` the folder its relative links start from): one message per broken link, naming
/// the file, the line and the link.
fn broken_links(name: &str, text: &str, dir: &Path) -> Vec<String> {
    let mut problems = Vec::new();
    for Link { line, target } in links(text) {
        if target.is_empty() {
            problems.push(format!("{name}:{line}: an empty link target"));
            continue;
        }
        if is_url(&target) {
            continue;
        }
        let (path, anchor) = match target.split_once('#') {
            Some((path, anchor)) => (path, Some(anchor)),
            None => (target.as_str(), None),
        };
        let file = if path.is_empty() {
            None
        } else if path.starts_with('/') {
            problems.push(format!(
                "{name}:{line}: `{target}` is an absolute path; link relative to the file"
            ));
            continue;
        } else {
            let resolved = dir.join(path);
            if !resolved.exists() {
                problems.push(format!(
                    "{name}:{line}: `{target}` names {}, which does not exist",
                    resolved.display()
                ));
                continue;
            }
            Some(resolved)
        };
        let Some(anchor) = anchor else { continue };
        let heading_text = match &file {
            None => text.to_string(),
            Some(file) if file.extension().is_some_and(|ext| ext == "md") => {
                std::fs::read_to_string(file).unwrap_or_default()
            }
            // Anchors into other files (source lines, pictures) are not headings.
            Some(_) => continue,
        };
        if !anchors(&heading_text).contains(anchor) {
            problems.push(format!(
                "{name}:{line}: `{target}`: no heading has the id `{anchor}`"
            ));
        }
    }
    problems
}

#[test]
fn readme_and_docs_links_resolve() {
    let root = repo_root();
    let mut problems = Vec::new();
    let mut checked = 0;
    for file in manual_files(&root) {
        let text = std::fs::read_to_string(&file)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", file.display()));
        let name = file
            .strip_prefix(&root)
            .unwrap_or(&file)
            .display()
            .to_string();
        checked += links(&text).len();
        problems.extend(broken_links(
            &name,
            &text,
            file.parent().expect("a file's folder"),
        ));
    }
    assert!(
        checked > 0,
        "no link found in the manual: the reader is broken"
    );
    assert!(
        problems.is_empty(),
        "{} broken link(s) in the manual:\n{}",
        problems.len(),
        problems.join("\n")
    );
}

#[test]
fn readme_is_at_most_200_lines() {
    let text = std::fs::read_to_string(repo_root().join("README.md")).expect("README.md");
    let lines = text.lines().count();
    assert!(
        lines <= README_MAX_LINES,
        "README.md has {lines} lines, more than {README_MAX_LINES}: move the detail into docs/"
    );
}

#[test]
fn every_docs_file_is_reached_from_the_readme() {
    let root = repo_root();
    let readme = std::fs::read_to_string(root.join("README.md")).expect("README.md");
    let targets: HashSet<String> = links(&readme)
        .into_iter()
        .map(|link| link.target.split('#').next().unwrap_or("").to_string())
        .collect();
    let missing: Vec<String> = docs_files(&root)
        .into_iter()
        .map(|file| {
            format!(
                "docs/{}",
                file.file_name().expect("a name").to_string_lossy()
            )
        })
        .filter(|doc| !targets.contains(doc))
        .collect();
    assert!(
        missing.is_empty(),
        "README.md links to none of: {}",
        missing.join(", ")
    );
}

/// The checker itself: each kind of broken link is reported with its file and line, and
/// what resolves (files, folders, headings, URLs, links in code) is not.
#[test]
fn the_checker_finds_broken_links_and_passes_good_ones() {
    let root = repo_root();
    let text = "\
# Title

## Exact forces at degenerate vertices

[fine](README.md) ![picture](docs/teapot_a_view.png) [folder](crates/graspforce)
[heading](#exact-forces-at-degenerate-vertices) [site](https://example.org/x)
[missing](docs/no-such-file.md)
![missing picture](docs/no-such.png)
[bad anchor](#no-such-heading)
`[in code](nowhere.md)`

```text
[in a block](nowhere.md)
```

[ref]: docs/also-missing.md
";
    let problems = broken_links("sample.md", text, &root);
    let lines: Vec<&str> = problems
        .iter()
        .map(|p| p.split(": ").next().unwrap_or(""))
        .collect();
    assert_eq!(
        lines,
        ["sample.md:7", "sample.md:8", "sample.md:9", "sample.md:16"],
        "{problems:#?}"
    );
    assert!(
        problems[0].contains("docs/no-such-file.md"),
        "{}",
        problems[0]
    );
    assert!(problems[2].contains("no-such-heading"), "{}", problems[2]);

    // GitHub's heading ids.
    assert_eq!(
        heading_id("Speed: Table I, side by side"),
        "speed-table-i-side-by-side"
    );
    assert_eq!(heading_id("The `walk` method"), "the-walk-method");
    let ids = anchors("# A\n## A\n```\n# not a heading\n```\n### B `c` d\n");
    let expected: HashSet<String> = ["a", "a-1", "b-c-d"].map(String::from).into();
    assert_eq!(ids, expected);
}
