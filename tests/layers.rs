//! The layers import only downward, and the import graph has no cycle: every module of the
//! library may name (`crate::module`) only modules before it in [`ORDER`]. The command line
//! (`src/cli`, `src/main.rs`) is a separate crate on top that uses `mcint::` alone (the
//! compiler sees to that); the library uses none of the crates only the command line needs.

use std::path::Path;

/// The library's modules, lowest first: core utilities, the core (samplers, warps, estimators,
/// discrepancies), then geometry → light → render → experiment → plot.
const ORDER: [&str; 17] = [
    "hash",
    "name",
    "memory",
    "io",
    "stream",
    "work",
    "sampler",
    "discrepancy",
    "warp",
    "estimate",
    "adaptive",
    "measure",
    "geometry",
    "light",
    "render",
    "experiment",
    "plot",
];

/// The text of every `.rs` file under `path` (or of `path` itself), comment lines left out.
fn sources(path: &Path) -> Vec<(String, String)> {
    let mut out = Vec::new();
    if path.is_dir() {
        let mut entries: Vec<_> = std::fs::read_dir(path)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for p in entries {
            out.extend(sources(&p));
        }
    } else if path.extension().is_some_and(|e| e == "rs") {
        let text: String = std::fs::read_to_string(path)
            .unwrap()
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        out.push((path.display().to_string(), text));
    }
    out
}

/// The modules a text names as `crate::module`.
fn named_modules(text: &str) -> Vec<String> {
    text.match_indices("crate::")
        .filter(|(i, _)| !text[..*i].ends_with("mcint::") && !text[..*i].ends_with('$'))
        .map(|(i, m)| {
            text[i + m.len()..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect()
        })
        .collect()
}

#[test]
fn every_module_imports_only_the_layers_below_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut violations = Vec::new();
    for (level, module) in ORDER.iter().enumerate() {
        let dir = src.join(module);
        let file = src.join(format!("{module}.rs"));
        let files = if dir.is_dir() {
            sources(&dir)
        } else {
            sources(&file)
        };
        assert!(!files.is_empty(), "no sources for module {module}");
        for (path, text) in files {
            for named in named_modules(&text) {
                match ORDER.iter().position(|m| *m == named) {
                    Some(l) if l < level || named == *module => {}
                    _ => violations.push(format!("{path}: {module} imports crate::{named}")),
                }
            }
        }
    }
    assert!(violations.is_empty(), "{}", violations.join("\n"));
    // Every library module is in the order (a new one must be placed in a layer).
    let mut modules: Vec<String> = std::fs::read_dir(&src)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            let name = p.file_stem()?.to_str()?.to_owned();
            (p.is_dir() || p.extension().is_some_and(|e| e == "rs")).then_some(name)
        })
        .filter(|m| !["lib", "main", "cli"].contains(&m.as_str()))
        .collect();
    modules.sort();
    modules.dedup();
    for m in modules {
        assert!(ORDER.contains(&m.as_str()), "module {m} has no layer");
    }
}

/// The command line is a separate crate (`src/main.rs`, `src/cli`): the compiler already keeps
/// it to the library's public interface. What can go wrong is the other way: the library taking
/// up a crate that only the command line may use, which would put it back in the core's
/// dependency tree. No library module names one.
#[test]
fn the_library_uses_no_command_line_crate() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut violations = Vec::new();
    for module in ORDER {
        let dir = src.join(module);
        let files = if dir.is_dir() {
            sources(&dir)
        } else {
            sources(&src.join(format!("{module}.rs")))
        };
        for (path, text) in files {
            for krate in ["clap::", "indicatif::", "csv::", "ctrlc::"] {
                if text.contains(krate) {
                    violations.push(format!("{path} uses {krate}"));
                }
            }
        }
    }
    assert!(violations.is_empty(), "{}", violations.join("\n"));
}
