//! The layer order of `docs/architecture.md`, kept true.
//!
//! Reads every file of `src/` as text, takes the paths its `use`
//! declarations and its code name (`crate::…`, `super::…`, `self::…`, and
//! a module's own submodules), and resolves each to the file that defines
//! the item, through re-exports and imports. Comments and string literals
//! are not read, so doc links do not count; unit tests inside a file do.
//! A module's `pub use` of its own submodules' items is its face, not a
//! dependency. Fails on
//!
//! - a cycle between files or between top-level modules;
//! - an import from a lower layer into a higher one, or inside the
//!   simulation, from the trait and event types into a formulation or the
//!   driver, or from a formulation into the driver;
//! - a top-level module that has no layer;
//! - an item with two public paths (a `pub mod` whose items its parent
//!   also re-exports).
//!
//! The checker itself is tested on small made-up trees with a planted
//! cycle, upward import and double path.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The layers, bottom up: each top-level module of the crate in one.
const LAYERS: &[(&str, &[&str])] = &[
    ("scalars, errors, tables and numerical methods", &["scalar", "error", "table", "integrate"]),
    ("spatial algebra", &["spatial"]),
    ("the model", &["model"]),
    ("the workspace", &["data"]),
    ("the algorithms", &["algorithms"]),
    ("contact, motion and the human body", &["contact", "motion", "human"]),
    ("file formats", &["io"]),
    ("simulation", &["sim"]),
    ("inverse dynamics", &["inverse"]),
    ("the scenario assembler", &["scenario"]),
];

/// Floors inside a layer, by file path prefix (the rest of the layer's
/// files stand on floor 0): the simulation's driver above both
/// formulations, and both above the formulation trait, the event types
/// and the forces they share.
const FLOORS: &[(&str, u32)] = &[("sim/run.rs", 2), ("sim/reduced", 1), ("sim/constrained", 1), ("sim/body", 1)];

// ---------------------------------------------------------------- reading

/// `src` with comments, string and character literals blanked (lines kept).
fn strip(src: &str) -> String {
    let b = src.as_bytes();
    let n = b.len();
    let mut out = b.to_vec();
    let blank = |out: &mut Vec<u8>, from: usize, to: usize| {
        for c in &mut out[from..to.min(n)] {
            if *c != b'\n' {
                *c = b' ';
            }
        }
    };
    let ident = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    let mut i = 0;
    while i < n {
        let next = if i + 1 < n { b[i + 1] } else { 0 };
        if b[i] == b'/' && next == b'/' {
            let end = b[i..].iter().position(|&c| c == b'\n').map_or(n, |k| i + k);
            blank(&mut out, i, end);
            i = end;
        } else if b[i] == b'/' && next == b'*' {
            let (mut depth, mut j) = (1, i + 2);
            while j < n && depth > 0 {
                if b[j] == b'/' && j + 1 < n && b[j + 1] == b'*' {
                    depth += 1;
                    j += 2;
                } else if b[j] == b'*' && j + 1 < n && b[j + 1] == b'/' {
                    depth -= 1;
                    j += 2;
                } else {
                    j += 1;
                }
            }
            blank(&mut out, i, j);
            i = j;
        } else if (b[i] == b'r' || (b[i] == b'b' && next == b'r')) && (i == 0 || !ident(b[i - 1])) && {
            let k = if b[i] == b'b' { i + 2 } else { i + 1 };
            let h = b[k..].iter().take_while(|&&c| c == b'#').count();
            k + h < n && b[k + h] == b'"'
        } {
            let k = if b[i] == b'b' { i + 2 } else { i + 1 };
            let hashes = b[k..].iter().take_while(|&&c| c == b'#').count();
            let close: Vec<u8> = std::iter::once(b'"').chain(std::iter::repeat_n(b'#', hashes)).collect();
            let start = k + hashes + 1;
            let end = b[start..].windows(close.len()).position(|w| w == close.as_slice()).map_or(n, |p| start + p);
            blank(&mut out, start, end);
            i = end + close.len();
        } else if b[i] == b'"' {
            let mut j = i + 1;
            while j < n && b[j] != b'"' {
                j += if b[j] == b'\\' { 2 } else { 1 };
            }
            blank(&mut out, i + 1, j);
            i = j + 1;
        } else if b[i] == b'\'' {
            // a character literal ('x', '\n', '\u{1F600}', 'é'), or a lifetime
            if next == b'\\' {
                let end = b[i + 2..].iter().position(|&c| c == b'\'').map_or(n, |k| i + 2 + k);
                blank(&mut out, i + 1, end);
                i = end + 1;
            } else {
                let width = src[i + 1..].chars().next().map_or(1, char::len_utf8);
                if i + 1 + width < n && b[i + 1 + width] == b'\'' {
                    blank(&mut out, i + 1, i + 1 + width);
                    i += 2 + width;
                } else {
                    i += 1;
                }
            }
        } else {
            i += 1;
        }
    }
    String::from_utf8(out).expect("blanking keeps UTF-8")
}

/// A token of the stripped text: an identifier or keyword, `::`, or one
/// punctuation character; with its line.
#[derive(Clone, Debug, PartialEq)]
struct Token {
    text: String,
    line: usize,
}

fn tokens(stripped: &str) -> Vec<Token> {
    let mut out = vec![];
    let mut line = 1;
    let mut chars = stripped.char_indices().peekable();
    while let Some((i, c)) = chars.next() {
        if c == '\n' {
            line += 1;
        } else if c.is_alphanumeric() || c == '_' {
            let mut end = i + c.len_utf8();
            while let Some(&(j, d)) = chars.peek() {
                if d.is_alphanumeric() || d == '_' {
                    end = j + d.len_utf8();
                    chars.next();
                } else {
                    break;
                }
            }
            out.push(Token { text: stripped[i..end].to_string(), line });
        } else if c == ':' && chars.peek().is_some_and(|&(_, d)| d == ':') {
            chars.next();
            out.push(Token { text: "::".into(), line });
        } else if !c.is_whitespace() {
            out.push(Token { text: c.to_string(), line });
        }
    }
    out
}

/// One imported path of a `use` tree: its segments as written (`*` for a
/// glob) and the name it brings in.
#[derive(Clone, Debug, PartialEq)]
struct UseEntry {
    path: Vec<String>,
    name: String,
}

/// Expands the `use` tree in `t[*i..]` (up to its `;`) under `prefix`.
fn use_tree(t: &[Token], i: &mut usize, prefix: &[String], out: &mut Vec<UseEntry>) {
    let mut path = prefix.to_vec();
    while *i < t.len() {
        match t[*i].text.as_str() {
            "{" => {
                *i += 1;
                while *i < t.len() && t[*i].text != "}" {
                    use_tree(t, i, &path, out);
                    if *i < t.len() && t[*i].text == "," {
                        *i += 1;
                    }
                }
                *i += 1;
                return;
            }
            "::" => *i += 1,
            "*" => {
                path.push("*".into());
                *i += 1;
                out.push(UseEntry { path, name: "*".into() });
                return;
            }
            "," | "}" | ";" => {
                if path.len() > prefix.len() {
                    let last = path.last().cloned().unwrap_or_default();
                    // `use a::b::{self}` names the module `b`
                    if last == "self" {
                        path.pop();
                    }
                    let name = path.last().cloned().unwrap_or_default();
                    out.push(UseEntry { path, name });
                }
                return;
            }
            "as" => {
                let alias = t.get(*i + 1).map(|x| x.text.clone()).unwrap_or_default();
                *i += 2;
                if path.last().is_some_and(|l| l == "self") {
                    path.pop();
                }
                out.push(UseEntry { path: path.clone(), name: alias });
                // skip to the end of this entry
                while *i < t.len() && !matches!(t[*i].text.as_str(), "," | "}" | ";") {
                    *i += 1;
                }
                return;
            }
            seg => {
                path.push(seg.to_string());
                *i += 1;
            }
        }
    }
}

/// A `use` declaration or a path in code, in the module it is written in.
#[derive(Clone, Debug)]
struct Reference {
    /// The module the path is written in (inline modules included).
    module: Vec<String>,
    path: Vec<String>,
    line: usize,
    /// A `pub use` (a public re-export).
    public: bool,
    /// A `pub use` or `pub(crate) use` (a re-export) rather than a use.
    reexport: bool,
    /// Written in a `use` declaration at the file's top level, so a name
    /// the module's children can reach through `super::`.
    top_import: Option<String>,
}

/// What one file holds.
#[derive(Debug, Default)]
struct FileInfo {
    /// Its module path (`[]` for `lib.rs`).
    module: Vec<String>,
    /// Items defined at its top level.
    defs: BTreeSet<String>,
    /// Submodules it declares, and whether each is `pub`.
    submodules: BTreeMap<String, bool>,
    references: Vec<Reference>,
}

const ITEM_KEYWORDS: [&str; 8] = ["struct", "enum", "trait", "type", "fn", "const", "static", "union"];

fn read_file(module: Vec<String>, src: &str) -> FileInfo {
    let t = tokens(&strip(src));
    let mut info = FileInfo { module: module.clone(), ..Default::default() };
    // inline modules: (name, brace depth inside it)
    let mut inline: Vec<(String, usize)> = vec![];
    let mut depth = 0usize;
    let mut i = 0;
    let current = |inline: &[(String, usize)]| -> Vec<String> {
        module.iter().cloned().chain(inline.iter().map(|(n, _)| n.clone())).collect()
    };
    while i < t.len() {
        let tok = t[i].text.as_str();
        let prev = if i > 0 { t[i - 1].text.as_str() } else { "" };
        let at_top = depth == 0 && inline.is_empty();
        match tok {
            "{" => depth += 1,
            "}" => {
                depth = depth.saturating_sub(1);
                if inline.last().is_some_and(|(_, d)| *d == depth + 1) {
                    inline.pop();
                }
            }
            "mod" if t.get(i + 1).is_some() => {
                let name = t[i + 1].text.clone();
                match t.get(i + 2).map(|x| x.text.as_str()) {
                    Some(";") if at_top => {
                        let public = visibility_before(&t, i);
                        info.submodules.insert(name, public);
                    }
                    Some("{") => {
                        inline.push((name, depth + 1));
                        depth += 1;
                        i += 3;
                        continue;
                    }
                    _ => {}
                }
            }
            "use" if prev != "." => {
                let public = visibility_before(&t, i);
                let reexport = public || (prev == ")" && i >= 4 && t[i - 4].text == "pub");
                let mut j = i + 1;
                let mut entries = vec![];
                use_tree(&t, &mut j, &[], &mut entries);
                let line = t[i].line;
                for e in entries {
                    let top_import = (at_top).then(|| e.name.clone());
                    info.references.push(Reference {
                        module: current(&inline),
                        path: e.path,
                        line,
                        public,
                        reexport,
                        top_import,
                    });
                }
                i = j;
                continue;
            }
            "macro_rules" if at_top && t.get(i + 1).is_some_and(|x| x.text == "!") => {
                if let Some(name) = t.get(i + 2) {
                    info.defs.insert(name.text.clone());
                }
            }
            kw if at_top && ITEM_KEYWORDS.contains(&kw) => {
                if let Some(name) = t.get(i + 1).filter(|x| x.text.chars().all(|c| c.is_alphanumeric() || c == '_')) {
                    // `const fn f`, `unsafe fn f`: the name follows the last keyword
                    if !ITEM_KEYWORDS.contains(&name.text.as_str()) {
                        info.defs.insert(name.text.clone());
                    }
                }
            }
            _ => {}
        }
        // a path in code: crate::…, super::…, self::…, or a submodule's
        if t.get(i + 1).is_some_and(|x| x.text == "::")
            && prev != "::"
            && (matches!(tok, "crate" | "super" | "self") || info.submodules.contains_key(tok))
        {
            let mut path = vec![tok.to_string()];
            let mut j = i + 1;
            while j + 1 < t.len()
                && t[j].text == "::"
                && t[j + 1].text.chars().next().is_some_and(|c| c.is_alphanumeric() || c == '_')
            {
                path.push(t[j + 1].text.clone());
                j += 2;
            }
            info.references.push(Reference {
                module: current(&inline),
                path,
                line: t[i].line,
                public: false,
                reexport: false,
                top_import: None,
            });
            i = j;
            continue;
        }
        i += 1;
    }
    info
}

/// Whether the item whose keyword is at `t[k]` is `pub` (plain `pub`; a
/// `pub(crate)` item is not a public path).
fn visibility_before(t: &[Token], k: usize) -> bool {
    k >= 1 && t[k - 1].text == "pub"
}

// ---------------------------------------------------------------- resolving

/// The crate as files, by path relative to `src/`.
struct Crate {
    files: BTreeMap<String, FileInfo>,
    /// Module path to file.
    by_module: BTreeMap<Vec<String>, String>,
}

/// A resolved dependency: `from` uses an item of `to` at `line`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Edge {
    from: String,
    to: String,
    line: usize,
    path: String,
}

fn module_of(rel: &str) -> Vec<String> {
    let rel = rel.trim_end_matches(".rs");
    let mut parts: Vec<String> = rel.split('/').map(String::from).collect();
    if parts.last().is_some_and(|p| p == "mod" || p == "lib") {
        parts.pop();
    }
    parts
}

impl Crate {
    fn new(sources: &BTreeMap<String, String>) -> Crate {
        let mut files = BTreeMap::new();
        let mut by_module = BTreeMap::new();
        for (rel, src) in sources {
            let module = module_of(rel);
            by_module.insert(module.clone(), rel.clone());
            files.insert(rel.clone(), read_file(module, src));
        }
        Crate { files, by_module }
    }

    /// The path as absolute segments, from the module it is written in.
    fn absolute(&self, module: &[String], path: &[String]) -> Option<Vec<String>> {
        let (first, rest) = path.split_first()?;
        let mut base: Vec<String> = match first.as_str() {
            "crate" => vec![],
            "super" => {
                let mut m = module.to_vec();
                m.pop()?;
                m
            }
            "self" => module.to_vec(),
            _ => {
                // a submodule of the module written in, or an item it
                // defines or imports; otherwise another crate's path
                let mut m = module.to_vec();
                m.push(first.clone());
                if self.by_module.contains_key(&m) {
                    return Some(m.into_iter().chain(rest.iter().cloned()).collect());
                }
                let file = self.by_module.get(module)?;
                let info = &self.files[file];
                if info.defs.contains(first) {
                    return Some(module.iter().chain(path).cloned().collect());
                }
                return None;
            }
        };
        let mut rest = rest;
        while let Some(("super", tail)) = rest.split_first().map(|(h, t)| (h.as_str(), t)) {
            base.pop()?;
            rest = tail;
        }
        base.extend(rest.iter().cloned());
        Some(base)
    }

    /// The file that defines what `path` (absolute) names, following
    /// imports and re-exports.
    fn resolve(&self, path: &[String], hops: usize) -> Option<String> {
        if hops > 16 {
            return None;
        }
        let mut module: Vec<String> = vec![];
        let mut k = 0;
        while k < path.len() {
            let mut m = module.clone();
            m.push(path[k].clone());
            if !self.by_module.contains_key(&m) {
                break;
            }
            module = m;
            k += 1;
        }
        let file = self.by_module.get(&module)?;
        let Some(name) = path.get(k) else { return Some(file.clone()) };
        let info = &self.files[file];
        if info.defs.contains(name) {
            return Some(file.clone());
        }
        let imported = |glob: bool| {
            info.references
                .iter()
                .filter(move |r| r.top_import.as_ref().is_some_and(|n| if glob { n == "*" } else { n == name }))
        };
        if let Some(r) = imported(false).next() {
            // an import of this crate's item, else another crate's
            let abs = self.absolute(&r.module, &r.path)?;
            return self.resolve(&abs, hops + 1).or(Some(file.clone()));
        }
        for r in imported(true) {
            if let Some(mut abs) = self.absolute(&r.module, &r.path) {
                abs.pop();
                abs.push(name.clone());
                if let Some(f) = self.resolve(&abs, hops + 1) {
                    return Some(f);
                }
            }
        }
        Some(file.clone())
    }

    /// Every dependency between two different files.
    fn edges(&self) -> Vec<Edge> {
        let mut out = BTreeSet::new();
        for (rel, info) in &self.files {
            for r in &info.references {
                let Some(abs) = self.absolute(&r.module, &r.path) else { continue };
                let Some(to) = self.resolve(&abs, 0) else { continue };
                if &to == rel || to == "lib.rs" {
                    continue;
                }
                // a module's face: re-exports of its own submodules' items
                let own = abs.starts_with(&info.module) && abs.len() > info.module.len();
                if r.reexport && own {
                    continue;
                }
                out.insert(Edge { from: rel.clone(), to, line: r.line, path: r.path.join("::") });
            }
        }
        out.into_iter().collect()
    }
}

// ---------------------------------------------------------------- checking

fn top(rel: &str) -> String {
    module_of(rel).first().cloned().unwrap_or_default()
}

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|(_, ms)| ms.contains(&module))
}

fn floor_of(rel: &str) -> u32 {
    FLOORS.iter().filter(|(p, _)| rel.starts_with(p)).map(|(_, f)| *f).max().unwrap_or(0)
}

/// The strongly connected components of more than one node (Tarjan).
fn cycles(nodes: &BTreeSet<String>, edges: &[(String, String)]) -> Vec<Vec<String>> {
    let index: BTreeMap<&str, usize> = nodes.iter().enumerate().map(|(k, n)| (n.as_str(), k)).collect();
    let names: Vec<&String> = nodes.iter().collect();
    let mut adj = vec![vec![]; nodes.len()];
    for (a, b) in edges {
        if let (Some(&x), Some(&y)) = (index.get(a.as_str()), index.get(b.as_str()))
            && x != y
        {
            adj[x].push(y);
        }
    }
    struct State {
        next: usize,
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        stack: Vec<usize>,
        on: Vec<bool>,
        out: Vec<Vec<usize>>,
    }
    fn visit(v: usize, adj: &[Vec<usize>], s: &mut State) {
        s.index[v] = Some(s.next);
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on[v] = true;
        for &w in &adj[v] {
            match s.index[w] {
                None => {
                    visit(w, adj, s);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(iw) if s.on[w] => s.low[v] = s.low[v].min(iw),
                _ => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut comp = vec![];
            while let Some(w) = s.stack.pop() {
                s.on[w] = false;
                comp.push(w);
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                s.out.push(comp);
            }
        }
    }
    let n = nodes.len();
    let mut s =
        State { next: 0, index: vec![None; n], low: vec![0; n], stack: vec![], on: vec![false; n], out: vec![] };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(v, &adj, &mut s);
        }
    }
    s.out
        .into_iter()
        .map(|c| {
            let mut c: Vec<String> = c.into_iter().map(|k| names[k].clone()).collect();
            c.sort();
            c
        })
        .collect()
}

/// A shortest cycle through the first node of `comp` (a strongly
/// connected set), as `a → b → … → a` with the first path of each hop.
fn shortest_cycle(comp: &[String], hops: &[(String, String, String)]) -> String {
    let start = &comp[0];
    let mut parent: BTreeMap<&String, (&String, &String)> = BTreeMap::new();
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(a) = queue.pop_front() {
        for (from, to, how) in hops.iter().filter(|h| &h.0 == a && comp.contains(&h.1)) {
            if to == start {
                let mut chain = vec![format!("{from} → {to} ({how})")];
                let mut at = from;
                while at != start {
                    let (prev, how) = parent[at];
                    chain.push(format!("{prev} → {at} ({how})"));
                    at = prev;
                }
                chain.reverse();
                return chain.join(", ");
            }
            if to != start && !parent.contains_key(to) {
                parent.insert(to, (from, how));
                queue.push_back(to);
            }
        }
    }
    comp.join(", ")
}

/// Every breach of the architecture, in words (empty when it holds).
fn breaches(krate: &Crate) -> Vec<String> {
    let edges = krate.edges();
    let mut out = vec![];
    let at = |e: &Edge| format!("{}:{} {}", e.from, e.line, e.path);
    // cycles between files
    let files: BTreeSet<String> = krate.files.keys().cloned().collect();
    let pairs: Vec<(String, String)> = edges.iter().map(|e| (e.from.clone(), e.to.clone())).collect();
    let file_hops: Vec<(String, String, String)> =
        edges.iter().map(|e| (e.from.clone(), e.to.clone(), format!("line {}: {}", e.line, e.path))).collect();
    for c in cycles(&files, &pairs) {
        out.push(format!("a cycle between files {}: {}", c.join(", "), shortest_cycle(&c, &file_hops)));
    }
    // cycles between top-level modules
    let modules: BTreeSet<String> = files.iter().map(|f| top(f)).filter(|m| !m.is_empty()).collect();
    let top_pairs: Vec<(String, String)> = edges.iter().map(|e| (top(&e.from), top(&e.to))).collect();
    let top_hops: Vec<(String, String, String)> = edges
        .iter()
        .filter(|e| top(&e.from) != top(&e.to) && !top(&e.from).is_empty())
        .map(|e| (top(&e.from), top(&e.to), at(e)))
        .collect();
    for c in cycles(&modules, &top_pairs) {
        out.push(format!("a cycle between modules {}: {}", c.join(", "), shortest_cycle(&c, &top_hops)));
    }
    // every module in a layer
    for m in &modules {
        if layer_of(m).is_none() {
            out.push(format!("module `{m}` has no layer: give it one in LAYERS and in docs/architecture.md"));
        }
    }
    // no import points up (one line per pair of files)
    let mut upward: BTreeMap<(String, String), (usize, Vec<String>, String)> = BTreeMap::new();
    for e in &edges {
        let (a, b) = (top(&e.from), top(&e.to));
        if a.is_empty() {
            continue;
        }
        let (Some(la), Some(lb)) = (layer_of(&a), layer_of(&b)) else { continue };
        let why = if la < lb {
            format!("layer {} ({}) onto layer {} ({})", la + 1, LAYERS[la].0, lb + 1, LAYERS[lb].0)
        } else if a == b && floor_of(&e.from) < floor_of(&e.to) {
            format!("inside `{a}`, floor {} onto floor {}", floor_of(&e.from), floor_of(&e.to))
        } else {
            continue;
        };
        let entry = upward.entry((e.from.clone(), e.to.clone())).or_insert((e.line, vec![], why));
        entry.1.push(e.path.clone());
    }
    for ((from, to), (line, paths, why)) in upward {
        out.push(format!("an upward import, {why}: {from}:{line} uses {to} ({})", paths.join(", ")));
    }
    // one public path per item (one line per re-export)
    let mut doubled: BTreeMap<(String, usize, String), Vec<String>> = BTreeMap::new();
    for (rel, info) in &krate.files {
        for r in info.references.iter().filter(|r| r.public && r.top_import.is_some()) {
            let Some(abs) = krate.absolute(&r.module, &r.path) else { continue };
            let Some(child) = abs.get(info.module.len()) else { continue };
            if abs.starts_with(&info.module)
                && abs.len() > info.module.len() + 1
                && info.submodules.get(child) == Some(&true)
            {
                doubled.entry((rel.clone(), r.line, child.clone())).or_default().push(r.path.join("::"));
            }
        }
    }
    for ((rel, line, child), paths) in doubled {
        out.push(format!(
            "{rel}:{line} re-exports {} from `pub mod {child}`: each has two public paths",
            paths.join(", ")
        ));
    }
    out
}

fn sources(dir: &Path) -> BTreeMap<String, String> {
    fn walk(dir: &Path, base: &Path, out: &mut BTreeMap<String, String>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, base, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let rel = p.strip_prefix(base).unwrap().to_string_lossy().replace('\\', "/");
                out.insert(rel, std::fs::read_to_string(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

#[test]
fn the_crate_keeps_its_layers() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let krate = Crate::new(&sources(&src));
    // the reading found the crate's dependencies at all
    let edges = krate.edges();
    assert!(edges.len() > 100, "only {} dependencies read: the reader is broken", edges.len());
    assert!(edges.iter().any(|e| e.from.starts_with("algorithms/") && e.to == "model/mod.rs"), "{edges:#?}");
    let found = breaches(&krate);
    assert!(found.is_empty(), "{} breaches of docs/architecture.md:\n{}", found.len(), found.join("\n"));
}

// ------------------------------------------------------ the checker's tests

fn tree(files: &[(&str, &str)]) -> Crate {
    Crate::new(&files.iter().map(|(p, s)| (p.to_string(), s.to_string())).collect())
}

const BASE: [(&str, &str); 5] = [
    ("lib.rs", "pub mod model;\npub mod algorithms;\nmod data;\npub use data::Data;\n"),
    ("model/mod.rs", "mod joint;\npub use joint::Joint;\npub struct Model;\n"),
    ("model/joint.rs", "pub struct Joint;\n"),
    ("data.rs", "use crate::model::Model;\n/// uses [`crate::algorithms::rnea`]\npub struct Data;\n"),
    ("algorithms/mod.rs", "mod rnea;\npub use rnea::rnea;\n"),
];

fn with(extra: &[(&'static str, &'static str)]) -> Crate {
    let mut files: BTreeMap<&str, &str> = BASE.iter().copied().collect();
    files.extend(extra.iter().copied());
    tree(&files.into_iter().collect::<Vec<_>>())
}

#[test]
fn the_checker_passes_a_clean_tree_and_resolves_through_faces() {
    let k = with(&[(
        "algorithms/rnea.rs",
        "use crate::{Data, model::{Joint, Model as M}};\nuse super::super::model;\npub fn rnea() { let s = \"crate::sim::X\"; }\n",
    )]);
    let edges = k.edges();
    let pairs: BTreeSet<(&str, &str)> = edges.iter().map(|e| (e.from.as_str(), e.to.as_str())).collect();
    assert!(pairs.contains(&("algorithms/rnea.rs", "data.rs")), "{edges:#?}");
    assert!(pairs.contains(&("algorithms/rnea.rs", "model/joint.rs")), "{edges:#?}");
    assert!(pairs.contains(&("algorithms/rnea.rs", "model/mod.rs")), "{edges:#?}");
    assert!(pairs.contains(&("data.rs", "model/mod.rs")), "{edges:#?}");
    // faces, doc links and strings are not dependencies
    assert!(!pairs.iter().any(|(a, _)| *a == "model/mod.rs" || *a == "algorithms/mod.rs"), "{edges:#?}");
    assert!(!pairs.contains(&("data.rs", "algorithms/rnea.rs")), "{edges:#?}");
    assert_eq!(breaches(&k), Vec::<String>::new());
}

#[test]
fn the_checker_finds_a_planted_upward_import_and_cycle() {
    // model (layer 3) using data (layer 4): upward, and a cycle with data
    let k = with(&[
        ("algorithms/rnea.rs", "pub fn rnea() {}\n"),
        ("model/mod.rs", "mod joint;\npub use joint::Joint;\npub struct Model;\nfn f() { crate::Data::new(); }\n"),
    ]);
    let found = breaches(&k);
    assert!(found.iter().any(|b| b.starts_with("a cycle between files data.rs, model/mod.rs")), "{found:#?}");
    assert!(found.iter().any(|b| b.starts_with("a cycle between modules data, model")), "{found:#?}");
    assert!(found.iter().any(|b| b.contains("model/mod.rs:4 uses data.rs")), "{found:#?}");
}

#[test]
fn the_checker_finds_a_cycle_inside_a_module_through_super() {
    let k = with(&[
        ("algorithms/mod.rs", "mod rnea;\nmod aba;\npub use rnea::rnea;\npub use aba::aba;\n"),
        ("algorithms/rnea.rs", "use super::aba;\npub fn rnea() { aba() }\n"),
        ("algorithms/aba.rs", "pub fn aba() { let c = 'x'; let l: &'static str = \"}\"; super::rnea::rnea() }\n"),
    ]);
    let found = breaches(&k);
    assert!(
        found.iter().any(|b| b.starts_with("a cycle between files algorithms/aba.rs, algorithms/rnea.rs")),
        "{found:#?}"
    );
}

#[test]
fn the_checker_finds_two_paths_floors_and_modules_without_a_layer() {
    let k = with(&[
        ("algorithms/rnea.rs", "pub fn rnea() {}\n"),
        ("algorithms/mod.rs", "pub mod rnea;\npub use rnea::rnea;\n"),
        (
            "lib.rs",
            "pub mod model;\npub mod algorithms;\nmod data;\npub use data::Data;\npub mod gadgets;\npub mod sim;\n",
        ),
        ("gadgets.rs", "pub struct G;\n"),
        ("sim/mod.rs", "mod run;\nmod events;\n"),
        ("sim/run.rs", "pub struct Run;\n"),
        ("sim/events.rs", "#[cfg(test)]\nmod tests {\n    use super::super::run::Run;\n}\n"),
    ]);
    let found = breaches(&k);
    assert!(found.iter().any(|b| b.contains("re-exports rnea::rnea from `pub mod rnea`")), "{found:#?}");
    assert!(found.iter().any(|b| b.starts_with("module `gadgets` has no layer")), "{found:#?}");
    assert!(
        found.iter().any(|b| b.contains("inside `sim`, floor 0 onto floor 2: sim/events.rs:3 uses sim/run.rs")),
        "{found:#?}"
    );
}
