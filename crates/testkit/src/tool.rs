//! The external tools some tests check against, and the skip-or-fail rule when one is missing.

use std::path::{Path, PathBuf};

/// An external tool a test needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tool {
    /// The Python reference venv (scikit-learn, scikit-fuzzy, python-control).
    PyrefPython,
    /// Headless Chromium.
    Chromium,
}

impl Tool {
    /// Where the tool is, if it is there.
    pub fn find(self) -> Option<PathBuf> {
        match self {
            Tool::PyrefPython => pyref_python(),
            Tool::Chromium => chromium(),
        }
    }

    /// What the tool is, for messages.
    pub fn description(self) -> &'static str {
        match self {
            Tool::PyrefPython => {
                "Python reference venv (.venv-pyref/bin/python or $STEERFEEL_PYREF_PYTHON)"
            }
            Tool::Chromium => "headless Chromium (/usr/bin/chromium or $STEERFEEL_CHROMIUM)",
        }
    }

    /// The script that installs it.
    pub fn setup_script(self) -> &'static str {
        match self {
            Tool::PyrefPython => "scripts/setup-pyref.sh",
            Tool::Chromium => "scripts/setup-chromium.sh",
        }
    }
}

/// The workspace root (the directory holding `scripts/` and `crates/`).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The Python reference interpreter: `$STEERFEEL_PYREF_PYTHON`, else
/// `<workspace>/.venv-pyref/bin/python` (made by `scripts/setup-pyref.sh`), if it exists.
pub fn pyref_python() -> Option<PathBuf> {
    existing(
        std::env::var_os("STEERFEEL_PYREF_PYTHON")
            .map(PathBuf::from)
            .unwrap_or_else(|| workspace_root().join(".venv-pyref/bin/python")),
    )
}

/// The Chromium binary: `$STEERFEEL_CHROMIUM`, else `/usr/bin/chromium` (Debian's, installed by
/// `scripts/setup-chromium.sh`), if it exists.
pub fn chromium() -> Option<PathBuf> {
    existing(
        std::env::var_os("STEERFEEL_CHROMIUM")
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from("/usr/bin/chromium")),
    )
}

fn existing(path: PathBuf) -> Option<PathBuf> {
    path.exists().then_some(path)
}

/// The path of `tool` for the test named `test`. When the tool is missing: under `CI=true`
/// this panics (CI installs every tool, so a missing one is a broken setup); elsewhere it prints
/// `skipped: <test>: ...` to stderr and returns `None`, and the test should return.
pub fn require_or_skip(tool: Tool, test: &str) -> Option<PathBuf> {
    if let Some(path) = tool.find() {
        return Some(path);
    }
    if std::env::var("CI").as_deref() == Ok("true") {
        panic!(
            "{} missing under CI=true: run {}",
            tool.description(),
            tool.setup_script()
        );
    }
    eprintln!(
        "skipped: {test}: {} not found; run {}",
        tool.description(),
        tool.setup_script()
    );
    None
}
