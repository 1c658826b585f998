//! Every subcommand's `--help` shows usage examples.

use std::process::Command;

#[test]
fn every_subcommand_help_has_examples() {
    for sub in [
        &["vehicle", "info"][..],
        &["simulate"],
        &["population"],
        &["train"],
        &["recognize"],
        &["tune"],
        &["compare"],
        &["demo"],
        &["export", "fmu"],
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_steerfeel"))
            .args(sub)
            .arg("--help")
            .output()
            .expect("the binary runs");
        assert!(o.status.success(), "{sub:?}");
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(text.contains("Examples:"), "{sub:?} --help:\n{text}");
        assert!(text.contains(&format!("steerfeel {}", sub[0])), "{sub:?}");
    }
}
