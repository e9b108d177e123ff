//! The repository is self-contained: a user who clones it has no `../shared` folder, so no
//! tracked file may point to it, to the specification file that lived there, or to its
//! numbered sections. What the project takes from the specification is in docs/model.md.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Case-insensitive patterns no file may contain (written in pieces so that this file's own
/// source does not match them either).
const FORBIDDEN: [&str; 3] = [
    concat!("../", "shared"),
    concat!("model", "-spec"),
    concat!("spec ", "section"),
];

/// Directories the fallback walk skips: build output, virtual environments, VCS data.
const SKIP_DIRS: [&str; 7] = [
    "target",
    ".git",
    ".venv",
    "out",
    "design-out",
    "__pycache__",
    ".pytest_cache",
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The tracked files (`git ls-files`), or every file under the root outside `SKIP_DIRS` when
/// the tree is not a git checkout (an unpacked archive).
fn files() -> Vec<PathBuf> {
    let root = root();
    if let Ok(out) = Command::new("git")
        .arg("-C")
        .arg(&root)
        .args(["ls-files", "-z"])
        .output()
    {
        if out.status.success() {
            return out
                .stdout
                .split(|&b| b == 0)
                .filter(|p| !p.is_empty())
                .map(|p| PathBuf::from(String::from_utf8_lossy(p).into_owned()))
                .collect();
        }
    }
    let mut found = Vec::new();
    walk(&root, &root, &mut found);
    found
}

fn walk(root: &Path, dir: &Path, found: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let name = entry.file_name();
        if path.is_dir() {
            if !SKIP_DIRS.iter().any(|s| name == *s) {
                walk(root, &path, found);
            }
        } else if let Ok(rel) = path.strip_prefix(root) {
            found.push(rel.to_path_buf());
        }
    }
}

/// Every (line number, pattern) of `text` that contains a forbidden pattern, case-insensitive.
fn hits(text: &[u8]) -> Vec<(usize, &'static str)> {
    let lower = text.to_ascii_lowercase();
    let mut out = Vec::new();
    for (i, line) in lower.split(|&b| b == b'\n').enumerate() {
        for pat in FORBIDDEN {
            if line.windows(pat.len()).any(|w| w == pat.as_bytes()) {
                out.push((i + 1, pat));
            }
        }
    }
    out
}

#[test]
fn the_scanner_finds_each_pattern() {
    let text = format!(
        "fine\nsee {}/x.md\nThe {}.md file\n{} 9 says\n",
        FORBIDDEN[0],
        FORBIDDEN[1].to_uppercase(),
        "Spec Section"
    );
    let found = hits(text.as_bytes());
    assert_eq!(
        found,
        vec![(2, FORBIDDEN[0]), (3, FORBIDDEN[1]), (4, FORBIDDEN[2])]
    );
    assert!(hits(b"docs/model.md section 9 (the paper's eq. 42)").is_empty());
}

#[test]
fn no_file_points_outside_the_repository() {
    let root = root();
    let this = Path::new(file!());
    let files = files();
    assert!(
        files.iter().any(|f| f == Path::new("docs/model.md")),
        "the file list is wrong: docs/model.md not among {} files",
        files.len()
    );
    let mut bad = Vec::new();
    for rel in &files {
        if rel == this {
            continue;
        }
        // A tracked file deleted in the working tree is not read.
        let Ok(bytes) = std::fs::read(root.join(rel)) else {
            continue;
        };
        for (line, pat) in hits(&bytes) {
            bad.push(format!("{}:{line}: {pat:?}", rel.display()));
        }
    }
    assert!(
        bad.is_empty(),
        "the repository must stand alone (the specification's content lives in docs/model.md); \
         these lines refer outside it:\n{}",
        bad.join("\n")
    );
}
