//! python-control's stability margins of a sampled frequency response
//! (`scripts/pyref/margins_ref.py`), for the margin checks of `steerfeel-core` and
//! `steerfeel-sim`.

use std::path::Path;
use std::process::Command;

use crate::workspace_root;

/// python-control's `stability_margins` of the response `points` (`(omega_radps, re, im)`,
/// increasing frequency) as `[gain_margin_db, phase_margin_deg, phase_crossover_radps,
/// gain_crossover_radps]`. `tag` names the scratch directory (removed afterwards). Panics with
/// the script's stderr if it fails.
pub fn python_control_margins(python: &Path, points: &[(f64, f64, f64)], tag: &str) -> [f64; 4] {
    let mut text = String::new();
    for (w, re, im) in points {
        text.push_str(&format!("{w:.17e},{re:.17e},{im:.17e}\n"));
    }
    let dir = std::env::temp_dir().join(format!("steerfeel-margins-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let csv = dir.join("frd.csv");
    std::fs::write(&csv, text).expect("write");
    let out = Command::new(python)
        .arg(workspace_root().join("scripts/pyref/margins_ref.py"))
        .arg(&csv)
        .output()
        .expect("python runs");
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        out.status.success(),
        "margins_ref.py failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line = String::from_utf8_lossy(&out.stdout);
    let r: Vec<f64> = line
        .split_whitespace()
        .map(|x| x.parse().expect("number"))
        .collect();
    assert_eq!(r.len(), 4, "{line}");
    [r[0], r[1], r[2], r[3]]
}
