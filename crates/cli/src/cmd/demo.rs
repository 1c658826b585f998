//! `steerfeel demo`: the whole paper end to end on built-in defaults, no input files
//! (`steerfeel_demo::run`).

use anyhow::{bail, Result};
use clap::Args;
use std::path::PathBuf;
use steerfeel_demo::{stdout_table::stdout_table, DemoConfig};

use crate::bars::{default_threads, Bars};

const EXAMPLES: &str = "Examples:
  steerfeel demo
  steerfeel demo --out report --seed 7
  steerfeel demo --quick --out /tmp/quick";

/// Arguments of `demo`.
///
/// Drives a population around the recognition course, trains the recognition model, recognizes
/// new drivers online, runs static steering, double lane change, on-center and return-to-center
/// for each style with the personalized controller (PID and MPC trackers) and the baseline on
/// dry, wet and snowy roads, computes the position loop's margins against Table 2, and writes
/// DIR/index.html (one self-contained page), DIR/summary.json (every metric), DIR/timings.json,
/// DIR/compare.json and DIR/plots/*.svg|png.
#[derive(Args)]
#[command(verbatim_doc_comment, after_help = EXAMPLES)]
pub struct DemoArgs {
    /// Output directory (created; a previous report there is replaced).
    #[arg(long, default_value = "steerfeel-demo")]
    out: PathBuf,
    /// Seed of the training population (new drivers and test drivers derive from it).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Fewer drivers, dry road only, MPC for the aggressive style only.
    #[arg(long)]
    quick: bool,
    /// Worker threads (default: the machine's cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Training drivers (default 28, about 300 steering events; 8 with --quick).
    #[arg(long)]
    drivers: Option<usize>,
    /// New drivers recognized online (default 20; 8 with --quick).
    #[arg(long)]
    new_drivers: Option<usize>,
}

/// Runs `demo`.
pub fn run(args: &DemoArgs) -> Result<()> {
    let threads = args.threads.unwrap_or_else(default_threads);
    if threads == 0 {
        bail!("--threads must be at least 1");
    }
    if args.drivers == Some(0) || args.new_drivers == Some(0) {
        bail!("--drivers and --new-drivers must be at least 1");
    }
    let config = DemoConfig {
        out: args.out.clone(),
        seed: args.seed,
        quick: args.quick,
        threads,
        drivers: args.drivers,
        new_drivers: args.new_drivers,
    };
    let done = steerfeel_demo::run(&config, &Bars::default())?;
    println!("{}", stdout_table(&done.summary));
    println!("stage times:");
    for (name, s) in &done.times.stages {
        println!("  {name:<22} {s:>7.2} s");
    }
    println!("  {:<22} {:>7.2} s", "total", done.total_s);
    println!("report: {}", done.index_html.display());
    Ok(())
}
