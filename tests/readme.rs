//! The README's own commands do what it says, in a fresh copy of the repository.
//!
//! The commands are read from README.md (the shell blocks of "Set up on a fresh machine"),
//! never copied here, so changing the README changes what is run. The copy holds the files
//! a clone would (`git ls-files`, plus untracked files git does not ignore) and nothing
//! else: no `out/`, no build. It builds into a target folder of its own under this
//! repository's `target/` (kept between runs, so a second run builds little).
//!
//! - The render command must exit 0 and leave the demo's 48 frames and its manifest in
//!   `out/demo/` of the copy.
//! - The test command must build the tests and run them; so that it does not run this
//!   suite inside itself, it is run with one fast test named after it (`-- --exact ...`),
//!   and that test must be reported as passed.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The shell commands of one section of README.md, in order.
fn section_commands(readme: &str, heading: &str) -> Vec<String> {
    let start = readme.find(heading).unwrap_or_else(|| panic!("README.md has no '{heading}'"));
    let section = &readme[start + heading.len()..];
    let section = &section[..section.find("\n## ").unwrap_or(section.len())];
    let mut commands = Vec::new();
    let mut in_block = false;
    for line in section.lines() {
        let trimmed = line.trim();
        if trimmed.starts_with("```") {
            in_block = !in_block && trimmed == "```sh";
            continue;
        }
        if in_block && !trimmed.is_empty() && !trimmed.starts_with('#') {
            commands.push(trimmed.to_string());
        }
    }
    commands
}

/// A copy of the repository as a clone would have it, at a fixed place under `target/`.
fn fresh_copy(root: &Path, scratch: &Path) -> PathBuf {
    let listed = Command::new("git")
        .current_dir(root)
        .args(["ls-files", "-z", "--cached", "--others", "--exclude-standard"])
        .output()
        .expect("git lists the repository's files");
    assert!(listed.status.success(), "git ls-files failed");
    let copy = scratch.join("repository");
    if copy.exists() {
        std::fs::remove_dir_all(&copy).unwrap();
    }
    for name in listed.stdout.split(|&b| b == 0).filter(|n| !n.is_empty()) {
        let name = std::str::from_utf8(name).unwrap();
        let (from, to) = (root.join(name), copy.join(name));
        if !from.is_file() {
            continue; // Deleted in the working tree, not yet in the index.
        }
        std::fs::create_dir_all(to.parent().unwrap()).unwrap();
        std::fs::copy(&from, &to).unwrap();
    }
    copy
}

fn run_shell(command: &str, dir: &Path, target: &Path) -> (bool, String) {
    let output = Command::new("sh")
        .arg("-c")
        .arg(command)
        .current_dir(dir)
        .env("CARGO_TARGET_DIR", target)
        .output()
        .expect("sh runs");
    let text = format!(
        "{}\n{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    (output.status.success(), text)
}

#[test]
fn the_readme_commands_render_the_demo_and_run_the_tests_in_a_fresh_copy() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let commands = section_commands(&readme, "## Set up on a fresh machine");
    let render: Vec<&String> = commands.iter().filter(|c| !c.contains("cargo test")).collect();
    let test: Vec<&String> = commands.iter().filter(|c| c.contains("cargo test")).collect();
    assert_eq!(render.len(), 1, "one command renders the demo: {commands:?}");
    assert_eq!(test.len(), 1, "one command runs the tests: {commands:?}");

    let scratch = root.join("target").join("readme-copy");
    let copy = fresh_copy(root, &scratch);
    let target = scratch.join("target");
    assert!(!copy.join("out").exists());

    let (ok, output) = run_shell(render[0], &copy, &target);
    assert!(ok, "`{}` failed in a fresh copy:\n{output}", render[0]);
    let demo = copy.join("out").join("demo");
    for f in 0..48 {
        let frame = demo.join(format!("frame_{f:04}.png"));
        assert!(frame.is_file(), "`{}` did not write {}:\n{output}", render[0], frame.display());
    }
    assert!(demo.join("manifest.json").is_file(), "no manifest.json in out/demo");

    let fast = "image::tests::srgb_encoding_matches_the_standard_at_known_points";
    let command = format!("{} -- --exact {fast}", test[0]);
    let (ok, output) = run_shell(&command, &copy, &target);
    assert!(ok, "`{command}` failed in a fresh copy:\n{output}");
    assert!(output.contains(&format!("test {fast} ... ok")), "the tests did not run:\n{output}");
}
