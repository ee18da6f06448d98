//! The rooms of the crate and the arrows between them (docs/architecture.md): every
//! path a source file of src/ names into another room must be an arrow of [`ALLOWED`].
//!
//! A room is a top-level module of src/ (a file or a folder), and,
//! inside stages, the sub-rooms stages::exact and stages::analysis. The checker reads
//! the sources as Rust tokens, so comments (`//`, `///`, `//!`, `/* */`) and string and
//! character literals name nothing; what it counts as naming a room:
//!
//! - every leaf of a `use` tree, grouped imports included (`use crate::a::{b, c::{d,
//!   e}}`, over any number of lines), `pub use` too;
//! - a path written inline in code (`crate::x::y(..)`, `super::x::Y`, `self::x`);
//! - `super::` (any number of times) and `self::` resolved against the module the
//!   token sits in: the file's module path, plus every inline `mod name { .. }` around
//!   it (so `use super::*` in a file's `mod tests` is the file itself);
//! - a path whose first segment is a child module of the current module (`pub use
//!   findings::Findings` in stages/analysis/mod.rs);
//! - `mesoshock::` (main.rs names the library so) as the crate root;
//! - invoking a macro another room defines (`note!` and `out!` are console's).
//!
//! Rules finer than rooms: stages::analysis is named from outside itself only as
//! `stages::analysis::AnalysisStage`, by the registry (stages::registry); stages::exact
//! names of stages only stages::scene; and some arrows are allowed only from
//! `#[cfg(test)]` code (the unit-test helper `test_random`, for one).

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::Path;

/// Room -> the rooms it may import (besides itself). Taken from what the code imports
/// (as this checker reads it) and from docs/architecture.md's table. The crate root
/// (lib.rs) only declares the rooms and imports nothing. Where the code and the table
/// differed, or the table said nothing:
///
/// - io names `crate::stages::average` in a doc comment of io/schema.rs (an intra-doc
///   link, not an import): io may not import stages, the arrow would point up.
/// - stages (progress) and stages::analysis (the printed report) print with `note!`,
///   console's macro: an arrow to console each (console is the printing that a closed
///   pipe cannot stop and imports nothing, so the arrow makes no cycle; a room that
///   starts printing joins the list here).
/// - stages::exact is the room of exact solutions and may not import the analysis
///   that measures against it; stages::analysis may import stages::exact and what
///   stages may (docs/architecture.md).
/// - studies names stages::exact (the exact wave pattern decides when a stability
///   run's results are unanalysed), beside studies -> stages.
/// - Arrows only unit tests draw ([`TEST_ONLY`]) are not arrows of the table.
const ALLOWED: &[(&str, &[&str])] = &[
    ("lib", &[]),
    ("test_random", &[]),
    ("console", &[]),
    ("physics", &[]),
    ("sph", &["physics"]),
    ("engine", &[]),
    ("config", &["physics"]),
    ("io", &["engine", "physics", "sph"]),
    (
        "stages",
        &[
            "config",
            "console",
            "engine",
            "io",
            "physics",
            "sph",
            "stages::analysis",
        ],
    ),
    ("stages::exact", &["config", "physics", "stages"]),
    (
        "stages::analysis",
        &[
            "config",
            "console",
            "engine",
            "io",
            "physics",
            "sph",
            "stages",
            "stages::exact",
        ],
    ),
    ("figures", &["engine"]),
    (
        "studies",
        &[
            "config",
            "console",
            "engine",
            "estimate",
            "figures",
            "io",
            "physics",
            "resources",
            "sph",
            "stages",
            "stages::exact",
        ],
    ),
    ("estimate", &["config", "io", "physics"]),
    ("resources", &["config", "estimate"]),
    ("cli", &["console", "engine", "stages", "studies"]),
    ("main", &["cli", "console"]),
];

/// Arrows allowed only from `#[cfg(test)]` code, beside [`ALLOWED`]: test_random (lib.rs,
/// `#[cfg(test)]`, the unit tests' random source) from any room.
const TEST_ONLY: &[(&str, &[&str])] = &[];

/// The only item of stages::analysis named from outside it, and the module that names it.
const ANALYSIS_DOOR: (&str, &str) = ("stages::analysis::AnalysisStage", "stages::registry");

/// The only module of stages that stages::exact names: the scene's materials and domain
/// (docs/architecture.md).
const EXACT_DOOR: &str = "stages::scene";

// ---------------------------------------------------------------------------------
// Tokens.

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Ident(String),
    /// `::`
    Path,
    /// Any other punctuation, one character (`!=` is one token, so that `a != b` is no
    /// macro call).
    Punct(char),
    NotEq,
    /// A literal (string, character, number): names nothing.
    Literal,
}

/// Tokens with their line numbers.
type Tokens = Vec<(Tok, usize)>;

/// The tokens of `text` with their line numbers; comments, strings and characters
/// dropped (a literal becomes [`Tok::Literal`]), lifetimes too.
fn tokens(text: &str) -> Tokens {
    let c: Vec<char> = text.chars().collect();
    let n = c.len();
    let (mut i, mut line) = (0, 1);
    let mut out = vec![];
    let at = |i: usize| if i < n { c[i] } else { '\0' };
    // Skip a quoted literal starting at the quote `i`: the index after its close.
    let quoted = |mut i: usize, line: &mut usize| {
        i += 1;
        while i < n && c[i] != '"' {
            if c[i] == '\\' {
                i += 1;
            }
            if i < n && c[i] == '\n' {
                *line += 1;
            }
            i += 1;
        }
        i + 1
    };
    while i < n {
        let ch = c[i];
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch == '/' && at(i + 1) == '/' {
            while i < n && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            loop {
                if i >= n {
                    break;
                }
                if c[i] == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if c[i] == '\n' {
                        line += 1;
                    }
                    i += 1;
                }
            }
        } else if ch == '"' {
            i = quoted(i, &mut line);
            out.push((Tok::Literal, line));
        } else if ch == '\'' {
            // A character literal ('a', '\n', '\u{7f}') or a lifetime / label ('a).
            if at(i + 1) == '\\' {
                i += 3; // the quote, the backslash and the escaped character
                while i < n && c[i] != '\'' {
                    i += 1;
                }
                i += 1;
                out.push((Tok::Literal, line));
            } else if at(i + 2) == '\'' {
                i += 3;
                out.push((Tok::Literal, line));
            } else {
                i += 1;
                while i < n && (c[i].is_alphanumeric() || c[i] == '_') {
                    i += 1;
                }
            }
        } else if ch.is_ascii_digit() {
            while i < n && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            out.push((Tok::Literal, line));
        } else if ch.is_alphabetic() || ch == '_' {
            let start = i;
            while i < n && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            let word: String = c[start..i].iter().collect();
            let prefix = matches!(word.as_str(), "r" | "b" | "br" | "c" | "cr");
            if prefix && word.ends_with('r') && (at(i) == '#' || at(i) == '"') {
                // A raw string r#"..."# (or a raw identifier r#name).
                let mut hashes = 0;
                while at(i + hashes) == '#' {
                    hashes += 1;
                }
                if at(i + hashes) == '"' {
                    i += hashes + 1;
                    loop {
                        if i >= n {
                            break;
                        }
                        if c[i] == '"' && (0..hashes).all(|k| at(i + 1 + k) == '#') {
                            i += 1 + hashes;
                            break;
                        }
                        if c[i] == '\n' {
                            line += 1;
                        }
                        i += 1;
                    }
                    out.push((Tok::Literal, line));
                    continue;
                }
                // r#ident: the identifier after the hash.
                i += 1;
                let start = i;
                while i < n && (c[i].is_alphanumeric() || c[i] == '_') {
                    i += 1;
                }
                out.push((Tok::Ident(c[start..i].iter().collect()), line));
            } else if prefix && at(i) == '"' {
                i = quoted(i, &mut line);
                out.push((Tok::Literal, line));
            } else if word == "b" && at(i) == '\'' {
                i += 1;
                while i < n && c[i] != '\'' {
                    if c[i] == '\\' {
                        i += 1;
                    }
                    i += 1;
                }
                i += 1;
                out.push((Tok::Literal, line));
            } else {
                out.push((Tok::Ident(word), line));
            }
        } else if ch == ':' && at(i + 1) == ':' {
            out.push((Tok::Path, line));
            i += 2;
        } else if ch == '!' && at(i + 1) == '=' {
            out.push((Tok::NotEq, line));
            i += 2;
        } else {
            out.push((Tok::Punct(ch), line));
            i += 1;
        }
    }
    out
}

// ---------------------------------------------------------------------------------
// Names.

/// One source file: its path under src/ and its text.
struct Source {
    path: String,
    text: String,
}

/// A path a source names, resolved to the crate root.
#[derive(Debug)]
struct Named {
    file: String,
    line: usize,
    /// The module the name is written in.
    from: Vec<String>,
    /// Whether that is `#[cfg(test)]` code.
    test: bool,
    /// The resolved path from the crate root (modules, then the item).
    path: Vec<String>,
}

/// The module path of a file under src/: `a/b.rs` and `a/b/mod.rs` are `a::b`, lib.rs
/// the root; main.rs, the binary, is its own room `main`.
fn module_of(path: &str) -> Vec<String> {
    let p = path.trim_end_matches(".rs");
    let p = p.strip_suffix("/mod").unwrap_or(p);
    if p == "lib" {
        return vec![];
    }
    p.split('/').map(String::from).collect()
}

/// The room of a module or item path from the crate root.
fn room_of(path: &[String], macros: &BTreeMap<String, String>) -> String {
    match path {
        [] => "lib".into(),
        [s, sub, ..] if s == "stages" && (sub == "exact" || sub == "analysis") => {
            format!("stages::{sub}")
        }
        [first] if macros.contains_key(first) => macros[first].clone(),
        [first, ..] => first.clone(),
    }
}

/// The room a module of the crate belongs to (a module path, not an item).
fn room_of_module(module: &[String]) -> String {
    room_of(module, &BTreeMap::new())
}

/// Every path each source names into the crate, with the modules it declares (to tell
/// `findings::X`, a child module, from `std::X`), and the macros each room defines.
fn names(sources: &[Source]) -> (Vec<Named>, BTreeMap<String, String>) {
    let files: Vec<(Vec<String>, Tokens)> = sources
        .iter()
        .map(|s| (module_of(&s.path), tokens(&s.text)))
        .collect();
    // Every module: the files' modules and the inline `mod name {` ones; macro
    // definitions by room; modules declared `#[cfg(test)] mod name;`.
    let mut modules: BTreeSet<Vec<String>> = files.iter().map(|f| f.0.clone()).collect();
    let mut macros = BTreeMap::new();
    let mut test_modules = BTreeSet::new();
    for (module, toks) in &files {
        for (k, w) in toks.windows(3).enumerate() {
            if let [(Tok::Ident(m), _), (Tok::Ident(name), _), (next, _)] = w
                && m == "mod"
                && (next == &Tok::Punct('{') || next == &Tok::Punct(';'))
            {
                let mut p = module.clone();
                p.push(name.clone());
                if cfg_test_before(toks, k) {
                    test_modules.insert(p.clone());
                }
                modules.insert(p);
            }
            if let [
                (Tok::Ident(m), _),
                (Tok::Punct('!'), _),
                (Tok::Ident(name), _),
            ] = w
                && m == "macro_rules"
            {
                macros.insert(name.clone(), room_of_module(module));
            }
        }
    }
    let mut named = vec![];
    for ((file_module, toks), source) in files.iter().zip(sources) {
        let mut p = Parser {
            toks,
            i: 0,
            file: &source.path,
            stack: vec![(file_module.clone(), 0, is_test(&test_modules, file_module))],
            depth: 0,
            modules: &modules,
            out: &mut named,
        };
        p.run(&macros);
    }
    (named, macros)
}

fn is_test(test_modules: &BTreeSet<Vec<String>>, module: &[String]) -> bool {
    (0..=module.len()).any(|k| test_modules.contains(&module[..k]))
}

/// Whether the tokens before index `k` (a `mod`, after any `pub` / `pub(..)`) end in
/// an attribute `#[cfg(test)]`.
fn cfg_test_before(toks: &[(Tok, usize)], mut k: usize) -> bool {
    let ident = |t: &Tok, s: &str| matches!(t, Tok::Ident(w) if w == s);
    // Step back over the visibility.
    if k >= 1 && ident(&toks[k - 1].0, "pub") {
        k -= 1;
    } else if k >= 4 && toks[k - 1].0 == Tok::Punct(')') && ident(&toks[k - 4].0, "pub") {
        k -= 4;
    }
    let want = [
        Tok::Punct('#'),
        Tok::Punct('['),
        Tok::Ident("cfg".into()),
        Tok::Punct('('),
        Tok::Ident("test".into()),
        Tok::Punct(')'),
        Tok::Punct(']'),
    ];
    k >= want.len() && toks[k - want.len()..k].iter().map(|t| &t.0).eq(want.iter())
}

struct Parser<'a> {
    toks: &'a [(Tok, usize)],
    i: usize,
    file: &'a str,
    /// The modules around the current token: (path, the brace depth inside it, test).
    stack: Vec<(Vec<String>, usize, bool)>,
    depth: usize,
    modules: &'a BTreeSet<Vec<String>>,
    out: &'a mut Vec<Named>,
}

impl Parser<'_> {
    fn tok(&self, k: usize) -> Option<&Tok> {
        self.toks.get(k).map(|t| &t.0)
    }

    fn ident(&self, k: usize) -> Option<&str> {
        match self.tok(k) {
            Some(Tok::Ident(w)) => Some(w),
            _ => None,
        }
    }

    fn module(&self) -> &Vec<String> {
        &self.stack.last().unwrap().0
    }

    /// Resolve `segments` written in the current module to a path from the crate
    /// root; None for a path outside the crate (std, a dependency, a local name).
    fn resolve(&self, segments: &[String]) -> Option<Vec<String>> {
        let mut base = self.module().clone();
        let mut rest = segments;
        match segments.first().map(String::as_str) {
            Some("crate" | "mesoshock") => {
                base.clear();
                rest = &segments[1..];
            }
            Some("self") => rest = &segments[1..],
            Some("super") => {
                while rest.first().map(String::as_str) == Some("super") {
                    base.pop()?;
                    rest = &rest[1..];
                }
            }
            Some(first) => {
                let mut child = base.clone();
                child.push(first.to_string());
                if !self.modules.contains(&child) {
                    return None;
                }
            }
            None => return None,
        }
        base.extend(rest.iter().cloned());
        Some(base)
    }

    fn record(&mut self, segments: &[String], line: usize) {
        if let Some(path) = self.resolve(segments) {
            let (from, _, test) = self.stack.last().unwrap().clone();
            self.out.push(Named {
                file: self.file.to_string(),
                line,
                from,
                test,
                path,
            });
        }
    }

    fn run(&mut self, macros: &BTreeMap<String, String>) {
        while self.i < self.toks.len() {
            let line = self.toks[self.i].1;
            match self.tok(self.i).unwrap().clone() {
                Tok::Ident(w) if w == "use" => {
                    self.i += 1;
                    let mut leaves = vec![];
                    self.use_tree(vec![], &mut leaves);
                    for (leaf, line) in leaves {
                        self.record(&leaf, line);
                    }
                }
                Tok::Ident(w) if w == "mod" => {
                    if let (Some(name), Some(Tok::Punct('{'))) =
                        (self.ident(self.i + 1), self.tok(self.i + 2))
                    {
                        let mut path = self.module().clone();
                        path.push(name.to_string());
                        let test =
                            self.stack.last().unwrap().2 || cfg_test_before(self.toks, self.i);
                        self.depth += 1;
                        self.stack.push((path, self.depth, test));
                        self.i += 3;
                    } else {
                        self.i += 1;
                    }
                }
                Tok::Punct('{') => {
                    self.depth += 1;
                    self.i += 1;
                }
                Tok::Punct('}') => {
                    if self.stack.len() > 1 && self.stack.last().unwrap().1 == self.depth {
                        self.stack.pop();
                    }
                    self.depth = self.depth.saturating_sub(1);
                    self.i += 1;
                }
                Tok::Ident(w) => {
                    let after_path = self.i > 0
                        && matches!(self.tok(self.i - 1), Some(Tok::Path | Tok::Punct('.')));
                    if !after_path && self.tok(self.i + 1) == Some(&Tok::Path) {
                        // An inline path: its segments up to the first non-identifier.
                        let mut segments = vec![w.clone()];
                        let mut k = self.i + 1;
                        while self.tok(k) == Some(&Tok::Path) {
                            match self.ident(k + 1) {
                                Some(s) => segments.push(s.to_string()),
                                None => break,
                            }
                            k += 2;
                        }
                        self.record(&segments, line);
                        self.i = k;
                    } else if !after_path
                        && self.tok(self.i + 1) == Some(&Tok::Punct('!'))
                        && macros.contains_key(&w)
                    {
                        // A macro call: it names the macro's room (at the crate root,
                        // where #[macro_export] puts it).
                        self.record(&["crate".to_string(), w.clone()], line);
                        self.i += 1;
                    } else {
                        self.i += 1;
                    }
                }
                _ => self.i += 1,
            }
        }
    }

    /// Parse a use tree at the current token, under `prefix`; its leaves (with their
    /// lines) go to `leaves`. Ends after the tree (at `,`, `}` or `;`, not consumed,
    /// except the final `;`).
    fn use_tree(&mut self, mut prefix: Vec<String>, leaves: &mut Vec<(Vec<String>, usize)>) {
        let top = prefix.is_empty();
        if self.tok(self.i) == Some(&Tok::Path) {
            self.i += 1; // a leading `::`: an extern crate, never this one
            prefix.push("::".into());
        }
        loop {
            let line = self.toks.get(self.i).map_or(0, |t| t.1);
            match self.tok(self.i).cloned() {
                Some(Tok::Ident(w)) if w == "self" && !prefix.is_empty() => {
                    // `{self, ..}`: the prefix itself.
                    self.i += 1;
                    self.skip_alias();
                    leaves.push((prefix.clone(), line));
                    break;
                }
                Some(Tok::Ident(w)) => {
                    prefix.push(w);
                    self.i += 1;
                    if self.tok(self.i) == Some(&Tok::Path) {
                        self.i += 1;
                        continue;
                    }
                    self.skip_alias();
                    leaves.push((prefix.clone(), line));
                    break;
                }
                Some(Tok::Punct('*')) => {
                    self.i += 1;
                    leaves.push((prefix.clone(), line));
                    break;
                }
                Some(Tok::Punct('{')) => {
                    self.i += 1;
                    loop {
                        match self.tok(self.i) {
                            Some(Tok::Punct('}')) => {
                                self.i += 1;
                                break;
                            }
                            Some(Tok::Punct(',')) => self.i += 1,
                            None => break,
                            _ => {
                                let before = self.i;
                                self.use_tree(prefix.clone(), leaves);
                                if self.i == before {
                                    self.i += 1; // not a use tree: step over it
                                }
                            }
                        }
                    }
                    break;
                }
                _ => break,
            }
        }
        if top && self.tok(self.i) == Some(&Tok::Punct(';')) {
            self.i += 1;
        }
        if prefix.first().map(String::as_str) == Some("::") {
            leaves.retain(|(l, _)| l.first().map(String::as_str) != Some("::"));
        }
    }

    fn skip_alias(&mut self) {
        if self.ident(self.i) == Some("as") {
            self.i += 2;
        }
    }
}

// ---------------------------------------------------------------------------------
// The checker.

/// Every arrow of `sources` that the table forbids, as one line each (file:line, the
/// rooms, the path); and the arrows found, room -> rooms.
fn check(sources: &[Source]) -> (Vec<String>, BTreeMap<String, BTreeSet<String>>) {
    let allowed: BTreeMap<&str, &[&str]> = ALLOWED.iter().copied().collect();
    let (named, macros) = names(sources);
    let mut bad = vec![];
    let mut arrows: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for n in &named {
        let from = if n.file == "main.rs" {
            "main".to_string()
        } else {
            room_of_module(&n.from)
        };
        let to = room_of(&n.path, &macros);
        let shown = n.path.join("::");
        let at = format!("src/{}:{}", n.file, n.line);
        let Some(may) = allowed.get(from.as_str()) else {
            bad.push(format!("{at}: room {from} is not in the table"));
            continue;
        };
        if !allowed.contains_key(to.as_str()) {
            bad.push(format!("{at}: {from} names crate::{shown}: no room {to}"));
            continue;
        }
        if to == from {
            continue;
        }
        arrows.entry(from.clone()).or_default().insert(to.clone());
        let test_only = to == "test_random"
            || TEST_ONLY
                .iter()
                .any(|(f, t)| *f == from && t.contains(&to.as_str()));
        if may.contains(&to.as_str()) || (test_only && n.test) {
            // An arrow of the table, or a test-only one in test code.
        } else if test_only {
            bad.push(format!(
                "{at}: {from} -> {to} (crate::{shown}) outside #[cfg(test)] code: a test-only arrow"
            ));
        } else {
            bad.push(format!(
                "{at}: {from} -> {to} (crate::{shown}): not an arrow of docs/architecture.md"
            ));
        }
        if to == "stages::analysis"
            && (shown != ANALYSIS_DOOR.0 || n.from.join("::") != ANALYSIS_DOOR.1)
        {
            bad.push(format!(
                "{at}: {} names crate::{shown}: stages::analysis is entered only as {} by {}",
                n.from.join("::"),
                ANALYSIS_DOOR.0,
                ANALYSIS_DOOR.1
            ));
        }
        if from == "stages::exact"
            && to == "stages"
            && !(shown == EXACT_DOOR || shown.starts_with(&format!("{EXACT_DOOR}::")))
        {
            bad.push(format!(
                "{at}: stages::exact names crate::{shown}: it enters stages only through {EXACT_DOOR}"
            ));
        }
    }
    (bad, arrows)
}

fn read_sources(dir: &Path, root: &Path, out: &mut Vec<Source>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            read_sources(&path, root, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(Source {
                path: path.strip_prefix(root).unwrap().display().to_string(),
                text: fs::read_to_string(&path).unwrap(),
            });
        }
    }
}

#[test]
fn every_arrow_between_rooms_is_in_the_table() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut sources = vec![];
    read_sources(&src, &src, &mut sources);
    sources.sort_by(|a, b| a.path.cmp(&b.path));
    let (bad, arrows) = check(&sources);
    for (from, to) in &arrows {
        println!(
            "{from} -> {}",
            to.iter().cloned().collect::<Vec<_>>().join(", ")
        );
    }
    // Every room of the table has sources, and every top-level module is a room.
    let rooms: BTreeSet<String> = sources
        .iter()
        .map(|s| {
            if s.path == "main.rs" {
                "main".into()
            } else {
                room_of_module(&module_of(&s.path))
            }
        })
        .collect();
    let table: BTreeSet<String> = ALLOWED.iter().map(|r| r.0.to_string()).collect();
    assert_eq!(rooms, table, "the rooms of src/ and of the table differ");
    // Arrows the table allows but no code uses (printed: a room may grow into them).
    for (from, may) in ALLOWED {
        for to in *may {
            if !arrows.get(*from).is_some_and(|a| a.contains(*to)) {
                println!("allowed, unused: {from} -> {to}");
            }
        }
    }
    // A sanity floor: the checker sees the imports it must (a parser that read
    // nothing would pass everything). Measured: 67 arrows from 16 rooms.
    let count: usize = arrows.values().map(BTreeSet::len).sum();
    assert!(count >= 30, "only {count} arrows seen: {arrows:?}");
    assert!(arrows["stages::analysis"].contains("stages::exact"));
    assert!(arrows["stages"].contains("stages::analysis"));
    assert!(
        bad.is_empty(),
        "arrows that point the wrong way:\n{}",
        bad.join("\n")
    );
}

#[cfg(test)]
mod checker {
    use super::*;

    /// Each of `expect` begins one line of what the checker reported, and it reported
    /// nothing else.
    fn assert_reported_exactly(bad: &[String], expect: &[&str]) {
        for e in expect {
            assert!(
                bad.iter().any(|b| b.starts_with(e)),
                "not reported: {e}\nreported:\n{}",
                bad.join("\n")
            );
        }
        assert_eq!(bad.len(), expect.len(), "{}", bad.join("\n"));
    }

    fn source(path: &str, text: &str) -> Source {
        Source {
            path: path.into(),
            text: text.into(),
        }
    }

    /// A fake crate with one forbidden arrow of each kind the parser must read, and the
    /// same names in comments and strings, which must not count.
    #[test]
    fn the_checker_reports_each_kind_of_forbidden_arrow() {
        let sources = [
            source(
                "lib.rs",
                "pub mod physics;\npub mod engine;\npub mod sph;\n",
            ),
            source(
                "physics/mod.rs",
                "//! See crate::engine::store (a comment).\n\
                 /// [`crate::sph::Vector`] in a doc comment.\n\
                 pub mod eos;\n\
                 /* crate::engine in a block comment */\n\
                 use crate::{\n    physics::eos::Eos,\n    engine::{key::Key, store::{Store, Lookup}},\n};\n\
                 const S: &str = \"crate::engine::gc\";\n\
                 const R: &str = r#\"use crate::engine::x;\"#;\n\
                 const C: char = '\"';\n\
                 fn f<'a>(x: &'a str) -> usize { x.len() }\n",
            ),
            source(
                "physics/eos/mod.rs",
                "pub mod gas;\n\
                 fn g() -> f64 {\n    let v = crate::sph::Vector::<1>::zeros();\n    v[0]\n}\n\
                 #[cfg(test)]\nmod tests {\n    use super::*;\n    use super::super::super::sph::lattice;\n}\n",
            ),
            source(
                "physics/eos/gas.rs",
                "use super::super::super::engine::atomic::write;\n",
            ),
            source("engine/mod.rs", "pub mod key;\n"),
            source("sph/mod.rs", "use crate::physics::eos;\n"),
        ];
        let (bad, _) = check(&sources);
        println!("{}", bad.join("\n"));
        let expect = [
            // The grouped import, two leaves of it, over three lines.
            "src/physics/mod.rs:7: physics -> engine (crate::engine::key::Key)",
            "src/physics/mod.rs:7: physics -> engine (crate::engine::store::Store)",
            "src/physics/mod.rs:7: physics -> engine (crate::engine::store::Lookup)",
            // The inline path.
            "src/physics/eos/mod.rs:3: physics -> sph (crate::sph::Vector)",
            // super::super::super from physics::eos::tests is the crate root.
            "src/physics/eos/mod.rs:9: physics -> sph (crate::sph::lattice)",
            // super::super::super from physics::eos::gas, likewise.
            "src/physics/eos/gas.rs:1: physics -> engine (crate::engine::atomic::write)",
        ];
        assert_reported_exactly(&bad, &expect);
    }

    /// The finer rules: stages::exact may not import stages::analysis, and
    /// stages::analysis is entered only as AnalysisStage by the registry; test_random
    /// only from test code; a macro call names its room.
    #[test]
    fn the_checker_reports_the_finer_rules() {
        let sources = [
            source(
                "lib.rs",
                "pub mod stages;\npub mod console;\npub mod physics;\n#[cfg(test)]\nmod test_random;\n",
            ),
            source("test_random.rs", ""),
            source(
                "console.rs",
                "#[macro_export]\nmacro_rules! note { () => {} }\n",
            ),
            source(
                "physics/mod.rs",
                "fn f() { note!(); let a = note != c; }\n\
                 fn g() { crate::test_random::uniform(1); }\n\
                 #[cfg(test)]\nmod tests {\n    fn h() { crate::test_random::uniform(1); }\n}\n",
            ),
            source(
                "stages/mod.rs",
                "pub mod analysis;\npub mod exact;\npub mod registry;\npub mod scene;\n\
                 fn f() { analysis::findings::x(); }\n",
            ),
            source("stages/scene.rs", ""),
            source(
                "stages/registry.rs",
                "use super::analysis::AnalysisStage;\n",
            ),
            source(
                "stages/exact/mod.rs",
                "pub mod waves;\nuse crate::stages::scene;\nuse super::registry::pipeline;\n",
            ),
            source(
                "stages/exact/waves.rs",
                "use crate::stages::analysis::AnalysisStage;\n",
            ),
            source(
                "stages/analysis/mod.rs",
                "pub mod findings;\npub use findings::Findings;\nuse super::exact::waves;\n",
            ),
            source("stages/analysis/findings.rs", ""),
        ];
        let (bad, arrows) = check(&sources);
        println!("{}", bad.join("\n"));
        let expect = [
            "src/physics/mod.rs:1: physics -> console (crate::note)",
            "src/physics/mod.rs:2: physics -> test_random (crate::test_random::uniform) outside #[cfg(test)] code",
            "src/stages/mod.rs:5: stages names crate::stages::analysis::findings::x",
            "src/stages/exact/mod.rs:3: stages::exact names crate::stages::registry::pipeline",
            "src/stages/exact/waves.rs:1: stages::exact -> stages::analysis",
            "src/stages/exact/waves.rs:1: stages::exact::waves names crate::stages::analysis::AnalysisStage",
        ];
        assert_reported_exactly(&bad, &expect);
        assert!(arrows["stages::analysis"].contains("stages::exact"));
        assert!(arrows["stages"].contains("stages::analysis"));
    }

    #[test]
    fn tokens_drop_comments_strings_and_lifetimes() {
        let t =
            tokens("a /* b /* c */ d */ e // f\n'g' '\\'' 'h: loop {} \"i\\\"j\" r##\"k\"#\"## l");
        let idents: Vec<String> = t
            .iter()
            .filter_map(|(t, _)| match t {
                Tok::Ident(w) => Some(w.clone()),
                _ => None,
            })
            .collect();
        assert_eq!(idents, ["a", "e", "loop", "l"]);
        assert_eq!(t.last().unwrap().1, 2);
    }
}
