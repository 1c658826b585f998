//! Test-only helpers shared by the crates' integration tests: where the external reference tools
//! are, what a test does without them, running a child process with a watchdog, and loading a
//! page in headless Chromium.
//!
//! A test that needs a tool calls [`require_or_skip`] first. Outside CI a missing tool skips
//! the test with a printed reason (so `cargo test` works on a fresh checkout); under `CI=true`
//! it fails, because `scripts/test.sh` installs every tool before the tests run.

mod browser;
mod margins_ref;
mod process;
mod tool;

pub use browser::{
    assert_figure_rendered, assert_quiet_self_contained_load, console_lines, dump_dom, loaded_urls,
    run_chromium, DomDump, CHROMIUM_FLAGS,
};
pub use margins_ref::python_control_margins;
pub use process::{run_with_watchdog, ChildOutput};
pub use tool::{chromium, pyref_python, require_or_skip, workspace_root, Tool};
