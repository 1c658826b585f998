//! Helpers shared by the CLI tests: run the binary (and its common commands), a fresh scratch
//! directory, output as text.
#![allow(dead_code)] // each test binary uses its own subset

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `steerfeel` binary with `args`.
pub fn steerfeel(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_steerfeel"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Runs `steerfeel simulate --scenario return` followed by `args`.
pub fn simulate_return(args: &[&str]) -> Output {
    let mut all = vec!["simulate", "--scenario", "return"];
    all.extend_from_slice(args);
    steerfeel(&all)
}

/// Runs `steerfeel train --logs <logs> --out <out>`, with `--report <report>` when given.
pub fn train(logs: &Path, out: &Path, report: Option<&Path>) -> Output {
    let mut args = vec!["train", "--logs", path_str(logs), "--out", path_str(out)];
    if let Some(report) = report {
        args.extend(["--report", path_str(report)]);
    }
    steerfeel(&args)
}

/// A path as an argument (the test paths are UTF-8).
pub fn path_str(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

/// A fresh, empty directory under the system temp dir, unique to this process and `name`.
pub fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("steerfeel-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The workspace root.
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}
