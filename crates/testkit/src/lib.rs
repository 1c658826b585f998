//! Test-only helpers shared by the crates' integration tests: where the external reference tools
//! are, what a test does without them, and running a child process with a watchdog.
//!
//! A test that needs a tool calls [`require_or_skip`] first. Outside CI a missing tool skips
//! the test with a printed reason (so `cargo test` works on a fresh checkout); under `CI=true`
//! it fails, because `scripts/test.sh` installs every tool before the tests run.

mod process;
mod tool;

pub use process::{run_with_watchdog, ChildOutput};
pub use tool::{chromium, pyref_python, require_or_skip, workspace_root, Tool};
