//! One direction of dependence (issue 10): no import cycles between the top-level modules of
//! vdyn-runtime and of vdyn-formulation, nor between the sibling modules of a directory module
//! (`tyre/`, `road/`, `table/` in the runtime, `forces/` in the formulation), and the runtime
//! names nothing of the formulation. Reads the crate's source and builds the graph of `crate::…` and
//! `super::…` paths (comments stripped; `use` groups `crate::{a, b}` expanded; names re-exported
//! by `lib.rs` or a directory's `mod.rs` resolved to the module defining them). A name defined
//! in a directory's `mod.rs` itself belongs to the parent, not to a sibling.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// Source with `//` and `/* */` comments removed (string literals are not special-cased: no
/// source string here contains `crate::`).
fn strip_comments(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let b = s.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i..].starts_with(b"/*") {
            let mut depth = 0;
            while i < b.len() {
                if b[i..].starts_with(b"/*") {
                    depth += 1;
                    i += 2;
                } else if b[i..].starts_with(b"*/") {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else {
            let c = s[i..].chars().next().unwrap();
            out.push(c);
            i += c.len_utf8();
        }
    }
    out
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

fn leading_ident(s: &str) -> &str {
    let s = s.trim_start();
    &s[..s.find(|c| !is_ident(c)).unwrap_or(s.len())]
}

/// The first segment of every path starting with `prefix` (`crate::`, `super::`), group
/// members included: `crate::{a::X, b}` gives `a`, `b`.
fn first_segments(src: &str, prefix: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = src;
    while let Some(at) = rest.find(prefix) {
        let before = rest[..at].chars().next_back();
        rest = &rest[at + prefix.len()..];
        if before.is_some_and(is_ident) {
            continue; // `foo_crate::` or `a::super::`
        }
        let tail = rest.trim_start();
        if let Some(group) = tail.strip_prefix('{') {
            let mut depth = 0;
            let mut item = String::new();
            for c in group.chars() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        out.push(leading_ident(&item).to_string());
                        item.clear();
                        continue;
                    }
                    _ => {}
                }
                item.push(c);
            }
            out.push(leading_ident(&item).to_string());
        } else {
            out.push(leading_ident(tail).to_string());
        }
    }
    out.retain(|s| !s.is_empty() && s != "self");
    out
}

/// Modules declared (`mod x;`) and names re-exported (`pub use x::{A, B};`) by a module root.
fn declarations(root_src: &str) -> (BTreeSet<String>, BTreeMap<String, String>) {
    let mut mods = BTreeSet::new();
    let mut reexports = BTreeMap::new();
    for stmt in root_src.split(';') {
        let words: Vec<&str> = stmt.split_whitespace().collect();
        // the declaration ends the statement (attributes, `pub`, a preceding item come first)
        if let [.., "mod", name] = words.as_slice() {
            mods.insert(name.to_string());
        } else if let Some(at) = words.iter().rposition(|&w| w == "use") {
            let path = words[at + 1..].concat();
            if let Some((module, names)) = path.split_once("::") {
                let names = names.trim_start_matches('{').trim_end_matches('}');
                for name in names.split(',') {
                    let name = name.rsplit("::").next().unwrap_or(name);
                    reexports.insert(name.to_string(), module.to_string());
                }
            }
        }
    }
    (mods, reexports)
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

type Graph = BTreeMap<String, BTreeMap<String, BTreeSet<String>>>;

/// Adds the edge `from → to`, remembering the file that makes it.
fn add_edge(graph: &mut Graph, from: &str, to: &str, file: &str) {
    if from != to {
        let files = graph.entry(from.into()).or_default().entry(to.into());
        files.or_default().insert(file.into());
    }
}

/// Every cycle-carrying strongly connected component (Tarjan), rendered as its edges.
fn cycles(graph: &Graph) -> Vec<String> {
    struct Tarjan<'a> {
        graph: &'a Graph,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        components: Vec<Vec<&'a str>>,
    }
    impl<'a> Tarjan<'a> {
        fn visit(&mut self, v: &'a str) {
            let n = self.index.len();
            self.index.insert(v, n);
            self.low.insert(v, n);
            self.stack.push(v);
            for w in self.graph.get(v).into_iter().flat_map(|e| e.keys()) {
                let w = w.as_str();
                if !self.index.contains_key(w) {
                    self.visit(w);
                    let l = self.low[v].min(self.low[w]);
                    self.low.insert(v, l);
                } else if self.stack.contains(&w) {
                    let l = self.low[v].min(self.index[w]);
                    self.low.insert(v, l);
                }
            }
            if self.low[v] == self.index[v] {
                let at = self.stack.iter().rposition(|&x| x == v).unwrap();
                let component = self.stack.split_off(at);
                if component.len() > 1 {
                    self.components.push(component);
                }
            }
        }
    }
    let mut t = Tarjan {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        components: Vec::new(),
    };
    for v in graph.keys() {
        if !t.index.contains_key(v.as_str()) {
            t.visit(v);
        }
    }
    t.components
        .iter()
        .map(|c| {
            let mut lines = vec![format!("cycle among {c:?}:")];
            for &a in c {
                for (b, files) in &graph[a] {
                    if c.contains(&b.as_str()) {
                        lines.push(format!("  {a} -> {b} (in {files:?})"));
                    }
                }
            }
            lines.join("\n")
        })
        .collect()
}

/// `src/` of the runtime (this crate) and of the formulation beside it. In the formulation,
/// `crate::x` of a module re-exported from the runtime (`pub use vdyn_runtime::{…}` in its
/// lib.rs) is an edge into the other crate, which cannot close a cycle, and is left out.
fn src_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn formulation_src_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../vdyn-formulation/src")
}

fn read(path: &Path) -> String {
    strip_comments(&fs::read_to_string(path).unwrap())
}

/// The graph of the top-level modules (`crate::x` from any file under `src/x…`).
fn top_level_graph(src: &Path) -> Graph {
    let (mods, reexports) = declarations(&read(&src.join("lib.rs")));
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let mut graph = Graph::new();
    for file in files {
        let rel = file
            .strip_prefix(src)
            .unwrap()
            .to_string_lossy()
            .into_owned();
        let from = rel.split('/').next().unwrap().trim_end_matches(".rs");
        for name in first_segments(&read(&file), "crate::") {
            let to = if mods.contains(&name) {
                Some(&name)
            } else {
                reexports.get(&name)
            };
            if let Some(to) = to.filter(|t| mods.contains(*t)) {
                add_edge(&mut graph, from, to, &rel);
            }
        }
    }
    graph
}

/// The graph of the sibling modules of directory module `dir` (`super::x`, `crate::dir::x`).
fn directory_graph(src: &Path, dir: &str) -> Graph {
    let root = src.join(dir);
    // the directory's root: `dir/mod.rs` or `dir.rs`
    let root_file = match root.join("mod.rs") {
        f if f.exists() => f,
        _ => src.join(format!("{dir}.rs")),
    };
    let (mods, reexports) = declarations(&read(&root_file));
    let mut graph = Graph::new();
    for file in fs::read_dir(&root).unwrap() {
        let file = file.unwrap().path();
        let stem = file.file_stem().unwrap().to_string_lossy().into_owned();
        if stem == "mod" || !mods.contains(&stem) {
            continue;
        }
        let text = read(&file);
        let crate_prefix = format!("crate::{dir}::");
        let names = first_segments(&text, "super::")
            .into_iter()
            .chain(first_segments(&text, &crate_prefix));
        for name in names {
            let to = if mods.contains(&name) {
                Some(&name)
            } else {
                reexports.get(&name)
            };
            if let Some(to) = to.filter(|t| mods.contains(*t)) {
                add_edge(&mut graph, &stem, to, &format!("{dir}/{stem}.rs"));
            }
        }
    }
    graph
}

#[test]
fn top_level_modules_have_no_import_cycles() {
    let graph = top_level_graph(&src_dir());
    // the graph is really built: the tyre contact element depends on the contact geometry
    assert!(graph["tyre_force"].contains_key("contact"), "{graph:#?}");
    let found = cycles(&graph);
    assert!(found.is_empty(), "vdyn-runtime: {}", found.join("\n"));

    let graph = top_level_graph(&formulation_src_dir());
    // the graph is really built: the generic solver's workspace depends on the kinematics
    assert!(graph["data"].contains_key("kinematics"), "{graph:#?}");
    // and leaves out the runtime's modules (`crate::tyre_force` in data.rs)
    assert!(!graph.contains_key("tyre_force"), "{graph:#?}");
    assert!(!graph["data"].contains_key("tyre_force"), "{graph:#?}");
    let found = cycles(&graph);
    assert!(found.is_empty(), "vdyn-formulation: {}", found.join("\n"));
}

#[test]
fn the_runtime_names_nothing_of_the_formulation() {
    // Cargo already refuses the dependency (the formulation depends on the runtime); this keeps
    // comments and doc links from pointing into it as `crate::` paths that no longer exist.
    let (formulation_mods, _) = declarations(&read(&formulation_src_dir().join("lib.rs")));
    let (runtime_mods, _) = declarations(&read(&src_dir().join("lib.rs")));
    assert!(formulation_mods.contains("model") && runtime_mods.contains("tyre"));
    let mut files = Vec::new();
    rust_files(&src_dir(), &mut files);
    let mut found = Vec::new();
    for file in files {
        let text = fs::read_to_string(&file).unwrap();
        for name in first_segments(&text, "crate::") {
            if formulation_mods.contains(&name) && !runtime_mods.contains(&name) {
                found.push(format!("{}: crate::{name}", file.display()));
            }
        }
        if text.contains("use vdyn_formulation") {
            found.push(format!("{}: uses vdyn_formulation", file.display()));
        }
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}

#[test]
fn directory_modules_have_no_import_cycles() {
    let mut found = Vec::new();
    for (src, dir) in [
        (src_dir(), "tyre"),
        (formulation_src_dir(), "forces"),
        (src_dir(), "road"),
        (src_dir(), "table"),
    ] {
        let graph = directory_graph(&src, dir);
        if dir == "tyre" {
            // the graph is really built: the steady state reads the parameters
            assert!(graph["steady_state"].contains_key("params"), "{graph:#?}");
        }
        found.extend(cycles(&graph).into_iter().map(|c| format!("{dir}/: {c}")));
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}

#[test]
fn a_cycle_is_found() {
    // the detector itself: a → b → c → a, plus an acyclic tail c → d
    let mut graph = Graph::new();
    for (a, b) in [("a", "b"), ("b", "c"), ("c", "a"), ("c", "d")] {
        add_edge(&mut graph, a, b, "x.rs");
    }
    let found = cycles(&graph);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(found[0].contains("c -> a") && !found[0].contains("-> d"));
    assert_eq!(
        first_segments(
            &strip_comments("use crate::{a::X, b::{Y, Z}};\nlet v = crate::c::f(); // crate::d"),
            "crate::"
        ),
        ["a", "b", "c"]
    );
}
