//! The crate boundaries of ARCHITECTURE.md, as the manifests draw them (the compiler then
//! enforces them): the wire crate (`wire/`) depends on no HTTP machinery and keeps utoipa and
//! arrow behind features; the Python extension stands on the wire crate without those features
//! and not on the service; the solver crate depends on nalgebra, rayon and thiserror, and for the
//! parameter studies on sobol_burley and cobyla (numerics without dependencies of their own),
//! only: so it cannot know about serde, serde_json, axum, tokio or utoipa.

use std::path::Path;

/// The `[dependencies]` of a workspace member's manifest: `(name, optional)` each.
fn dependencies(member: &str) -> Vec<(String, bool)> {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(member)
        .join("Cargo.toml");
    let text = std::fs::read_to_string(manifest).unwrap();
    let mut section = "";
    let mut out = Vec::new();
    for line in text.lines().map(str::trim) {
        if line.starts_with('[') {
            section = line;
        } else if section == "[dependencies]" && !line.is_empty() && !line.starts_with('#') {
            let name = line.split(['=', ' ']).next().unwrap().to_string();
            out.push((name, line.contains("optional = true")));
        }
    }
    out
}

#[test]
fn the_wire_crate_needs_no_http_and_keeps_schemas_and_arrow_optional() {
    let deps = dependencies("wire");
    let required: Vec<&str> = deps
        .iter()
        .filter(|(_, optional)| !optional)
        .map(|(name, _)| name.as_str())
        .collect();
    assert_eq!(
        required,
        [
            "double-support-solver",
            "serde",
            "serde_json",
            "serde_path_to_error",
            "zmij",
            "thiserror",
            "sha2"
        ]
    );
    for (name, optional) in &deps {
        assert!(
            ![
                "axum",
                "tokio",
                "tower",
                "hyper",
                "tower-http",
                "hyper-util"
            ]
            .contains(&name.as_str()),
            "wire/Cargo.toml depends on {name}"
        );
        if name == "utoipa" || name.starts_with("arrow") {
            assert!(optional, "{name} must stay behind a feature");
        }
    }
}

#[test]
fn the_python_extension_stands_on_the_wire_crate_without_its_optional_parts() {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("python/Cargo.toml");
    let text = std::fs::read_to_string(manifest).unwrap();
    let wire = text
        .lines()
        .find(|l| l.starts_with("double-support-wire"))
        .expect("python/Cargo.toml depends on the wire crate");
    assert!(wire.contains("default-features = false"), "{wire}");
    assert!(
        !wire.contains("openapi") && !wire.contains("arrow"),
        "{wire}"
    );
    let names: Vec<String> = dependencies("python").into_iter().map(|(n, _)| n).collect();
    for forbidden in [
        "axum",
        "tokio",
        "tower",
        "hyper",
        "utoipa",
        "double-support",
    ] {
        assert!(
            !names.iter().any(|n| n == forbidden),
            "python/Cargo.toml depends on {forbidden}"
        );
    }
}

#[test]
fn the_solver_crate_depends_on_numerical_crates_only() {
    let names: Vec<String> = dependencies("solver").into_iter().map(|(n, _)| n).collect();
    assert_eq!(
        names,
        ["nalgebra", "rayon", "thiserror", "sobol_burley", "cobyla"]
    );
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("solver/Cargo.toml");
    let text = std::fs::read_to_string(manifest).unwrap();
    assert!(
        !text.contains("[target"),
        "no platform-specific dependencies either"
    );
}

#[test]
fn the_map_and_the_python_glue_stay_within_their_sizes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let map = std::fs::read(root.join("ARCHITECTURE.md")).expect("ARCHITECTURE.md");
    assert!(
        map.len() <= 20_000,
        "ARCHITECTURE.md is {} bytes: a map of at most 20 kB (details go in docs/design.md)",
        map.len()
    );
    let mut lines = 0;
    for entry in std::fs::read_dir(root.join("python/src")).expect("python/src") {
        let path = entry.expect("an entry").path();
        if path.extension().is_some_and(|e| e == "rs") {
            lines += std::fs::read_to_string(&path)
                .expect("a source")
                .lines()
                .count();
        }
    }
    assert!(
        lines < 800,
        "python/src is {lines} lines: the PyO3 glue stays below 800 (the contract is the wire crate's)"
    );
}

/// The string literals of a source file, doc comments left out (`#[doc = "…"]` attributes).
fn string_literals(text: &str) -> Vec<String> {
    use proc_macro2::{TokenStream, TokenTree};
    use std::str::FromStr;
    fn walk(stream: TokenStream, out: &mut Vec<String>) {
        let tokens: Vec<TokenTree> = stream.into_iter().collect();
        for (i, token) in tokens.iter().enumerate() {
            match token {
                TokenTree::Group(group) => {
                    let inner: Vec<TokenTree> = group.stream().into_iter().collect();
                    let is_doc =
                        matches!(inner.first(), Some(TokenTree::Ident(word)) if *word == "doc");
                    if !is_doc {
                        walk(group.stream(), out);
                    }
                }
                TokenTree::Literal(literal) => {
                    let text = literal.to_string();
                    if text.ends_with('"')
                        && !(i > 0
                            && matches!(&tokens[i - 1], TokenTree::Punct(p) if p.as_char() == '#'))
                    {
                        out.push(text);
                    }
                }
                _ => {}
            }
        }
    }
    let mut out = Vec::new();
    walk(
        TokenStream::from_str(text).expect("the source lexes"),
        &mut out,
    );
    out
}

#[test]
fn the_solver_writes_no_wire_paths() {
    // Issue 20: the solver speaks of its quantities by their names (`duration_max`); where they
    // sit in a request (`numerics.duration_max`, `params.mass`) is the wire crate's to say.
    let roots = [
        "params.",
        "numerics.",
        "subject.",
        "vary.",
        "inputs[",
        "trace.",
        "targets.",
    ];
    let mut found = Vec::new();
    let mut files = vec![Path::new(env!("CARGO_MANIFEST_DIR")).join("solver/src")];
    let mut scanned = 0;
    while let Some(path) = files.pop() {
        if path.is_dir() {
            for entry in std::fs::read_dir(&path).expect("a directory") {
                files.push(entry.expect("an entry").path());
            }
        } else if path.extension().is_some_and(|e| e == "rs") {
            scanned += 1;
            let text = std::fs::read_to_string(&path).expect("a source");
            for literal in string_literals(&text) {
                if let Some(root) = roots.iter().find(|r| literal.contains(*r)) {
                    found.push(format!("{}: {root} in {literal}", path.display()));
                }
            }
        }
    }
    assert!(scanned > 30, "only {scanned} solver sources found");
    assert!(
        found.is_empty(),
        "wire paths in the solver:\n{}",
        found.join("\n")
    );
}
