//! The house holds: data flows one way through the layers `lib.rs` names, and no two source
//! files import each other, directly or round a circle.
//!
//! Layers, lowest first (DESIGN.md): ground (`units`, `linalg`, `record`, `report`) ← `model`
//! ← `analysis` ← `optimise` ← `study` ← `commands` ← `main.rs`. A file may name its own layer
//! and those below; naming one above fails. Every `crate::…`, `super::…` and child-module path
//! in code counts — `use` lines and paths written inline, test modules included — while
//! comments (doc links among them) and string literals do not.
//!
//! Circles are looked for between files: a path is followed to the file that defines the item,
//! through `pub use` re-exports, so `super::Thing` re-exported by a `mod.rs` counts as an edge
//! to the file that really holds `Thing`. A child naming its own ancestor `mod.rs` (its
//! parent's types) and a `mod.rs` naming its own descendants (declaring and re-exporting them)
//! are the ordinary shape of a Rust module and are not edges.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Top-level modules by layer rank (higher may import lower). `main.rs` is the binary, above all.
const LAYERS: [(&str, usize); 9] = [
    ("units", 0),
    ("linalg", 0),
    ("record", 0),
    ("report", 0),
    ("model", 1),
    ("analysis", 2),
    ("optimise", 3),
    ("study", 4),
    ("commands", 5),
];

fn rank(top: &str) -> Option<usize> {
    LAYERS.iter().find(|(m, _)| *m == top).map(|&(_, r)| r)
}

/// A source file as a module: `["analysis", "frf"]` for `src/analysis/frf.rs`, `["study"]` for
/// `src/study/mod.rs`, `[]` for `lib.rs`.
#[derive(Clone, Debug)]
struct Source {
    file: String,
    module: Vec<String>,
    /// True for `mod.rs` and `lib.rs`: the file whose children are submodules.
    is_dir: bool,
    code: String,
}

/// Drop comments and the contents of string and char literals, keeping line breaks so line
/// numbers stay true.
fn strip(text: &str) -> String {
    let b: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let next = b.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < b.len() && b[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while i < b.len() {
                if b[i] == '/' && b.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if b[i] == '*' && b.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if b[i] == '\n' {
                        out.push('\n');
                    }
                    i += 1;
                }
            }
        } else if c == 'r' && (next == Some('#') || next == Some('"')) && raw_string_at(&b, i) {
            let mut j = i + 1;
            let mut hashes = 0;
            while b[j] == '#' {
                hashes += 1;
                j += 1;
            }
            j += 1;
            out.push('"');
            while j < b.len() {
                if b[j] == '"' && (0..hashes).all(|h| b.get(j + 1 + h) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                if b[j] == '\n' {
                    out.push('\n');
                }
                j += 1;
            }
            out.push('"');
            i = j;
        } else if c == '"' {
            out.push('"');
            i += 1;
            while i < b.len() && b[i] != '"' {
                if b[i] == '\\' {
                    i += 1;
                }
                if i < b.len() && b[i] == '\n' {
                    out.push('\n');
                }
                i += 1;
            }
            out.push('"');
            i += 1;
        } else if c == '\'' && char_literal_len(&b, i) > 0 {
            i += char_literal_len(&b, i);
            out.push_str("' '");
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

/// True where `r` at `i` opens a raw string (`r"…"`, `r#"…"#`), not an identifier ending in r.
fn raw_string_at(b: &[char], i: usize) -> bool {
    let ident_before = i > 0 && (b[i - 1].is_alphanumeric() || b[i - 1] == '_');
    let mut j = i + 1;
    while j < b.len() && b[j] == '#' {
        j += 1;
    }
    !ident_before && j < b.len() && b[j] == '"'
}

/// Length of a char literal at `i` (`'a'`, `'\n'`, `'\''`), or 0 for a lifetime.
fn char_literal_len(b: &[char], i: usize) -> usize {
    if b.get(i + 1) == Some(&'\\') {
        (i + 2..b.len().min(i + 12))
            .find(|&j| b[j] == '\'' && j > i + 2)
            .map_or(0, |j| j - i + 1)
    } else if b.get(i + 2) == Some(&'\'') {
        3
    } else {
        0
    }
}

fn load(src: &Path) -> Vec<Source> {
    let mut out = Vec::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().and_then(|e| e.to_str()) != Some("rs") {
                continue;
            }
            let rel = path
                .strip_prefix(src)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            // The binary (main.rs and its command-line module) stands above every layer.
            if rel == "main.rs" || rel == "cli.rs" {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            out.push(source(&format!("src/{rel}"), &rel, &text));
        }
    }
    out.sort_by(|a, b| a.file.cmp(&b.file));
    out
}

/// A file at `rel` (relative to `src/`) with `text`.
fn source(file: &str, rel: &str, text: &str) -> Source {
    let mut module: Vec<String> = rel
        .trim_end_matches(".rs")
        .split('/')
        .map(String::from)
        .collect();
    let is_dir = matches!(module.last().map(String::as_str), Some("mod") | Some("lib"));
    if is_dir {
        module.pop();
    }
    Source {
        file: file.to_string(),
        module,
        is_dir,
        code: strip(text),
    }
}

/// A path named in code: its segments (resolved to absolute from the crate root) and line.
#[derive(Clone, Debug)]
struct Named {
    path: Vec<String>,
    line: usize,
}

/// Expand a `use` tree (`crate::a::{b, c::{d, e}}`) into its full paths.
fn expand_use(tree: &str) -> Vec<String> {
    // `X as Y` binds Y, but the dependency is on X: drop the alias, then the spaces.
    let words: Vec<&str> = tree.split_whitespace().collect();
    let mut kept = Vec::new();
    let mut i = 0;
    while i < words.len() {
        if words[i] == "as" && i + 1 < words.len() {
            let alias = words[i + 1];
            // The alias may carry the separator that follows it (`Y,` or `Y}`).
            kept.push(alias.trim_start_matches(|c: char| c.is_alphanumeric() || c == '_'));
            i += 2;
        } else {
            kept.push(words[i]);
            i += 1;
        }
    }
    let tree: String = kept.concat();
    let mut out = Vec::new();
    expand_into("", &tree, &mut out);
    out
}

fn expand_into(prefix: &str, tree: &str, out: &mut Vec<String>) {
    if let Some(open) = tree.find('{') {
        let head = &tree[..open];
        let body = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
        let mut depth = 0;
        let mut start = 0;
        for (i, c) in body.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    expand_into(&format!("{prefix}{head}"), &body[start..i], out);
                    start = i + 1;
                }
                _ => {}
            }
        }
        expand_into(&format!("{prefix}{head}"), &body[start..], out);
    } else if !tree.is_empty() {
        out.push(
            format!("{prefix}{tree}")
                .trim_end_matches("::self")
                .to_string(),
        );
    }
}

/// The paths a file names: `use` trees and inline `crate::`/`super::` paths, made absolute.
fn named(s: &Source, children: &BTreeSet<Vec<String>>) -> Vec<Named> {
    let mut out = Vec::new();
    let code = &s.code;
    let line_at = |at: usize| code[..at].matches('\n').count() + 1;
    let mut used_spans = Vec::new();
    let mut from = 0;
    while let Some(pos) = find_word(code, "use", from) {
        let end = code[pos..].find(';').map_or(code.len(), |e| pos + e);
        for p in expand_use(&code[pos + 3..end]) {
            if let Some(abs) = absolute(s, &p, children) {
                out.push(Named {
                    path: abs,
                    line: line_at(pos),
                });
            }
        }
        used_spans.push(pos..end);
        from = end;
    }
    for start in ["crate::", "super::"] {
        let mut from = 0;
        while let Some(rel) = code[from..].find(start) {
            let pos = from + rel;
            from = pos + start.len();
            let before = code[..pos].chars().next_back();
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':')
                || used_spans.iter().any(|r| r.contains(&pos))
            {
                continue;
            }
            let len = code[pos..]
                .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .unwrap_or(code.len() - pos);
            let path = code[pos..pos + len].trim_end_matches(':');
            if let Some(abs) = absolute(s, path, children) {
                out.push(Named {
                    path: abs,
                    line: line_at(pos),
                });
            }
        }
    }
    out
}

/// Position of `word` as a whole word at or after `from`.
fn find_word(code: &str, word: &str, mut from: usize) -> Option<usize> {
    while let Some(rel) = code[from..].find(word) {
        let pos = from + rel;
        let before = code[..pos].chars().next_back();
        let after = code[pos + word.len()..].chars().next();
        let boundary = |c: Option<char>| !c.is_some_and(|c| c.is_alphanumeric() || c == '_');
        if boundary(before) && boundary(after) {
            return Some(pos);
        }
        from = pos + word.len();
    }
    None
}

/// `path` as written in `s`, from the crate root; None for external crates and `std`.
fn absolute(s: &Source, path: &str, children: &BTreeSet<Vec<String>>) -> Option<Vec<String>> {
    let segs: Vec<&str> = path.split("::").filter(|x| !x.is_empty()).collect();
    let first = *segs.first()?;
    // The module the file's own items live in; `super` is its parent.
    let here = s.module.clone();
    let mut base = match first {
        "crate" => Vec::new(),
        "self" => here.clone(),
        "super" => here[..here.len().saturating_sub(1)].to_vec(),
        _ => {
            let mut child = here.clone();
            child.push(first.to_string());
            if !children.contains(&child) {
                return None;
            }
            here.clone()
        }
    };
    let mut rest = if matches!(first, "crate" | "self" | "super") {
        &segs[1..]
    } else {
        &segs[..]
    };
    while rest.first() == Some(&"super") {
        base.pop();
        rest = &rest[1..];
    }
    base.extend(rest.iter().map(|x| x.to_string()));
    Some(base)
}

/// Files by module, and each file's `use` bindings: (module, name) → the path it stands for.
/// Private imports count too: a child module can name its parent's imports through `super`.
struct Index<'a> {
    by_module: BTreeMap<Vec<String>, &'a Source>,
    reexports: BTreeMap<(Vec<String>, String), Vec<String>>,
}

impl<'a> Index<'a> {
    fn new(sources: &'a [Source]) -> Self {
        let by_module: BTreeMap<_, _> = sources.iter().map(|s| (s.module.clone(), s)).collect();
        let children: BTreeSet<Vec<String>> = by_module.keys().cloned().collect();
        let mut reexports = BTreeMap::new();
        for s in sources {
            let mut from = 0;
            while let Some(pos) = find_word(&s.code, "use", from) {
                let end = s.code[pos..].find(';').map_or(s.code.len(), |e| pos + e);
                for p in expand_use(&s.code[pos + 3..end]) {
                    if let Some(abs) = absolute(s, &p, &children) {
                        if let Some(name) = abs.last() {
                            reexports.insert((s.module.clone(), name.clone()), abs);
                        }
                    }
                }
                from = end;
            }
        }
        Index {
            by_module,
            reexports,
        }
    }

    /// The file that defines what `path` names: the deepest module on the path, followed
    /// through re-exports (a few hops at most).
    fn resolve(&self, path: &[String]) -> Option<&'a Source> {
        let mut path = path.to_vec();
        for _ in 0..8 {
            let depth = (0..=path.len())
                .rev()
                .find(|&d| self.by_module.contains_key(&path[..d]))?;
            let module = path[..depth].to_vec();
            match path.get(depth) {
                Some(item) => match self.reexports.get(&(module.clone(), item.clone())) {
                    Some(target) if target[..] != path[..] => {
                        let mut next = target.clone();
                        next.extend(path[depth + 1..].iter().cloned());
                        path = next;
                    }
                    _ => return self.by_module.get(&module).copied(),
                },
                None => return self.by_module.get(&module).copied(),
            }
        }
        None
    }
}

/// True when `a` is `b` or one of `b`'s enclosing modules.
fn encloses(a: &[String], b: &[String]) -> bool {
    a.len() <= b.len() && a == &b[..a.len()]
}

/// Every breach of the layer order and every circle between files, as messages.
fn breaches(sources: &[Source]) -> Vec<String> {
    let index = Index::new(sources);
    let children: BTreeSet<Vec<String>> = index.by_module.keys().cloned().collect();
    let mut out = Vec::new();
    let mut edges: BTreeMap<&str, BTreeMap<&str, usize>> = BTreeMap::new();
    for s in sources {
        let own = s.module.first().and_then(|m| rank(m));
        for n in named(s, &children) {
            let Some(top) = n.path.first() else { continue };
            if let (Some(own), Some(theirs)) = (own, rank(top)) {
                if theirs > own {
                    out.push(format!(
                        "{}:{} names crate::{} — layer `{top}` is above `{}`",
                        s.file,
                        n.line,
                        n.path.join("::"),
                        s.module[0]
                    ));
                }
            }
            let Some(target) = index.resolve(&n.path) else {
                continue;
            };
            let parent_child = (target.is_dir && encloses(&target.module, &s.module))
                || (s.is_dir && encloses(&s.module, &target.module));
            if target.file != s.file && !parent_child {
                edges
                    .entry(&s.file)
                    .or_default()
                    .entry(&target.file)
                    .or_insert(n.line);
            }
        }
    }
    out.extend(circles(&edges));
    out
}

/// Each strongly connected set of two or more files, with one edge of it for the message.
fn circles(edges: &BTreeMap<&str, BTreeMap<&str, usize>>) -> Vec<String> {
    let reach = |from: &str| {
        let mut seen = BTreeSet::new();
        let mut stack = vec![from.to_string()];
        while let Some(f) = stack.pop() {
            for (to, _) in edges.get(f.as_str()).into_iter().flatten() {
                if seen.insert(to.to_string()) {
                    stack.push(to.to_string());
                }
            }
        }
        seen
    };
    let mut reported = BTreeSet::new();
    let mut out = Vec::new();
    for &a in edges.keys() {
        let ra = reach(a);
        if !ra.contains(a) || reported.contains(a) {
            continue;
        }
        let set: BTreeSet<String> = ra
            .iter()
            .filter(|b| reach(b).contains(a))
            .cloned()
            .collect();
        let lines: Vec<String> = set
            .iter()
            .flat_map(|f| {
                edges[f.as_str()]
                    .iter()
                    .filter(|(to, _)| set.contains(**to))
                    .map(move |(to, line)| format!("{f}:{line} → {to}"))
            })
            .collect();
        out.push(format!("import circle: {}", lines.join(", ")));
        reported.extend(set);
    }
    out
}

#[test]
fn layers_are_one_way_and_files_import_no_circle() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let sources = load(&src);
    assert!(sources.len() > 40, "read only {} files", sources.len());
    let found = breaches(&sources);
    assert!(found.is_empty(), "\n{}", found.join("\n"));
}

#[test]
fn every_top_level_module_has_a_layer_and_lib_rs_states_the_order() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let lib = std::fs::read_to_string(src.join("lib.rs")).unwrap();
    let modules: Vec<&str> = lib
        .lines()
        .filter_map(|l| l.strip_prefix("pub mod "))
        .map(|l| l.trim_end_matches(';'))
        .collect();
    for m in &modules {
        assert!(
            rank(m).is_some(),
            "`{m}` has no layer in tests/architecture.rs"
        );
    }
    let stated = "units`, `linalg`, `record`, `report`) ← `model` ← `analysis` ← `optimise` ← `study` ← `commands` ← `main.rs`";
    assert!(
        lib.contains(stated),
        "lib.rs does not state the layer order"
    );
}

/// The checker itself: an upward import, an inline upward path, a circle through a re-export,
/// and the ordinary parent/child shape that must pass.
#[test]
fn the_checker_finds_upward_imports_and_circles() {
    let tree = [
        ("lib.rs", "pub mod model; pub mod study; pub mod analysis;"),
        ("model/mod.rs", "mod a; mod b; pub use a::Thing;"),
        // A circle through the parent's re-export: b → (model::Thing = a) and a → b.
        ("model/a.rs", "use super::b::helper; pub struct Thing;"),
        ("model/b.rs", "use crate::model::Thing; pub fn helper() {}"),
        // Upward, inline; and a doc link and a string that must not count.
        (
            "analysis/mod.rs",
            "/// [`crate::study::S`]\nfn f() { let s = \"crate::study\"; crate::study::S::new(); }",
        ),
        // study is above model: fine. Child naming its parent's items: fine.
        (
            "study/mod.rs",
            "mod v; pub struct S; use crate::model::Thing;",
        ),
        ("study/v.rs", "use super::S;"),
    ];
    let sources: Vec<Source> = tree
        .iter()
        .map(|(rel, text)| source(&format!("src/{rel}"), rel, text))
        .collect();
    let found = breaches(&sources);
    assert_eq!(found.len(), 2, "{found:#?}");
    assert!(
        found[0].starts_with("src/analysis/mod.rs:2 names crate::study::S::new"),
        "{}",
        found[0]
    );
    assert!(
        found[1].contains("src/model/a.rs:1 → src/model/b.rs")
            && found[1].contains("src/model/b.rs:1 → src/model/a.rs"),
        "{}",
        found[1]
    );
}
