//! The repository is self-contained: no tracked file names a path outside the clone, so a clone
//! anywhere passes its own tests. Every relative path with a `..` component must lead, from its
//! file's folder or from the repository's root, to something inside the clone that exists; no
//! file names this workplace's folders by absolute path. The hostile paths the tests feed to the
//! loader on purpose (which it must refuse) are listed, each once.

use std::path::{Component, Path, PathBuf};
use std::process::Command;

/// The repository's root.
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Inputs the tests give the loader and the page as hostile paths, which must be refused: they
/// are meant to lead out of the folder.
const HOSTILE_PATHS: &[&str] = &[
    "../../etc/shadow",
    "../../x",
    "../../x.bin",
    "../x.bin",
    "sub/../../x.bin",
    "../outside.bin",
    "sub/../../outside.bin",
];

/// The top folders of the machines this project is built on (`/NAME/`), which a clone elsewhere
/// lacks. Named without their slashes, so that this file itself passes the check.
const MACHINE_FOLDERS: &[&str] = &["work", "root", "home"];

/// A parent folder's component, put together so that this file names no path itself.
const UP: &str = concat!("..", "/");

/// The files git tracks (or, outside a git checkout, every file but the build's outputs).
fn tracked_files() -> Vec<PathBuf> {
    let listed = Command::new("git")
        .args([
            "ls-files",
            "-z",
            "--cached",
            "--others",
            "--exclude-standard",
        ])
        .current_dir(ROOT)
        .output();
    match listed {
        Ok(out) if out.status.success() => out
            .stdout
            .split(|&b| b == 0)
            .filter(|name| !name.is_empty())
            .map(|name| PathBuf::from(String::from_utf8_lossy(name).into_owned()))
            .collect(),
        _ => {
            let mut files = Vec::new();
            walk(Path::new(ROOT), Path::new(""), &mut files);
            files
        }
    }
}

fn walk(root: &Path, relative: &Path, files: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(root.join(relative)) else {
        return;
    };
    for entry in entries.flatten() {
        let name = relative.join(entry.file_name());
        let skipped = ["target", ".git", "node_modules", "pkg"]
            .iter()
            .any(|s| entry.file_name() == *s);
        match entry.file_type() {
            Ok(t) if t.is_dir() && !skipped => walk(root, &name, files),
            Ok(t) if t.is_file() => files.push(name),
            _ => {}
        }
    }
}

/// Characters a path in a source or text file is made of.
fn is_path_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || "_.-/~%@+".contains(c)
}

/// Every token of `line` made of path characters that holds a `../` component.
fn parent_tokens(line: &str) -> Vec<&str> {
    let mut tokens = Vec::new();
    let mut rest = 0;
    while let Some(found) = line[rest..].find("../") {
        let at = rest + found;
        let start = line[..at]
            .rfind(|c: char| !is_path_char(c))
            .map_or(0, |i| i + line[i..].chars().next().unwrap().len_utf8());
        let end = line[at..]
            .find(|c: char| !is_path_char(c))
            .map_or(line.len(), |i| at + i);
        tokens.push(&line[start..end]);
        rest = end;
    }
    tokens
}

/// `path` taken from the folder `base` (relative to the root), or None where it leaves the root.
fn resolve(base: &Path, path: &str) -> Option<PathBuf> {
    let mut parts: Vec<_> = base.components().collect();
    for component in Path::new(path.trim_start_matches('/')).components() {
        match component {
            Component::ParentDir => {
                parts.pop()?;
            }
            Component::Normal(_) => parts.push(component),
            _ => {}
        }
    }
    Some(parts.iter().collect())
}

/// What is wrong with `line` of `file`, if it names a path outside the clone.
fn outside_paths(file: &Path, line: &str) -> Vec<String> {
    let folder = file.parent().unwrap_or(Path::new(""));
    let mut found = Vec::new();
    for token in parent_tokens(line) {
        let token = token.trim_end_matches(['.', '/']);
        if HOSTILE_PATHS.contains(&token) || !token.contains("../") {
            continue;
        }
        let inside = [folder, Path::new("")]
            .iter()
            .filter_map(|base| resolve(base, token))
            .any(|path| Path::new(ROOT).join(path).exists());
        if !inside {
            found.push(format!("`{token}` leads outside the clone"));
        }
    }
    for name in MACHINE_FOLDERS {
        let folder = format!("/{name}/");
        if let Some(at) = line.find(&folder)
            && !line[..at].ends_with(is_path_char)
        {
            found.push(format!("`{folder}…` is a folder of this machine"));
        }
    }
    found
}

#[test]
fn no_tracked_file_names_a_path_outside_the_clone() {
    let files = tracked_files();
    assert!(files.len() > 100, "{} files found", files.len());
    let mut problems = Vec::new();
    let mut text_files = 0;
    for file in &files {
        let Ok(text) = std::fs::read_to_string(Path::new(ROOT).join(file)) else {
            continue; // binary data (PNG, GLB) names no paths
        };
        text_files += 1;
        // The lock file names crates, not paths.
        if file.ends_with("Cargo.lock") {
            continue;
        }
        for (number, line) in text.lines().enumerate() {
            for why in outside_paths(file, line) {
                problems.push(format!("{}:{}: {why}", file.display(), number + 1));
            }
        }
    }
    println!(
        "{text_files} text files of {} checked for paths outside the clone",
        files.len()
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_check_finds_what_it_looks_for() {
    let web = Path::new("web/plane.test.mjs");
    assert_eq!(
        outside_paths(web, &format!("readFileSync(`${{ROOT}}{UP}shared/x.gltf`)")).len(),
        1
    );
    let tests = Path::new("tests/desktop.rs");
    let manifest =
        format!(r#"concat!(env!("CARGO_MANIFEST_DIR"), "/{UP}shared/data/gltf/Duck.gltf")"#);
    assert_eq!(outside_paths(tests, &manifest).len(), 1);
    for name in MACHINE_FOLDERS {
        let line = format!("see /{name}/shared/paper");
        assert_eq!(outside_paths(tests, &line).len(), 1, "{line}");
    }
    // Paths that stay inside, from the file's folder or the root, pass.
    let bench = Path::new("src/cli/bench.rs");
    let inside = r#"include_bytes!("../../tests/data/exemplars/grass.png")"#;
    assert!(outside_paths(bench, inside).is_empty());
    assert!(outside_paths(bench, "0..n, ..Default::default(), a[..]").is_empty());
    assert!(outside_paths(web, r#"uri: '../../etc/shadow'"#).is_empty());
}
