//! `steerfeel population`: drive N drivers around the recognition course and write their logs.

use anyhow::{bail, Result};
use clap::Args;
use std::path::PathBuf;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::population::{drive_population, write_population};
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

use crate::bars::{default_threads, progress_bar};
use steerfeel_demo::population::simulated_s;

const EXAMPLES: &str = "Examples:
  steerfeel population --drivers 30 --seed 1 --out pop
  steerfeel population --drivers 20 --seed 99 --out new-drivers --vehicle rav4-2017";

/// Arguments of `population`.
#[derive(Args)]
#[command(after_help = EXAMPLES)]
pub struct PopulationArgs {
    /// Number of drivers (1:2:1 aggressive / normal / conservative).
    #[arg(long, default_value_t = 30)]
    drivers: usize,
    /// Seed of the draw and of every driver's noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output directory (created; logs and truth.csv go inside).
    #[arg(long)]
    out: PathBuf,
    /// A vehicle preset or TOML file.
    #[arg(long, default_value = "paper")]
    vehicle: String,
    /// Worker threads (default: the machine's cores).
    #[arg(long)]
    threads: Option<usize>,
}

/// Runs `population`.
pub fn run(args: &PopulationArgs) -> Result<()> {
    if args.drivers == 0 {
        bail!("--drivers must be at least 1");
    }
    let plant = PlantConfig {
        vehicle: VehicleParams::from_name_or_file(&args.vehicle)?,
        eps: EpsParams::default(),
        road: RoadSurface::DRY,
    };
    let bar = progress_bar(args.drivers, "driving");
    let start = std::time::Instant::now();
    let runs = drive_population(
        args.drivers,
        args.seed,
        &plant,
        args.threads.unwrap_or_else(default_threads),
        &|done| bar.set_position(done as u64),
    )?;
    bar.finish_and_clear();
    write_population(&args.out, &runs)?;
    let simulated_s = simulated_s(&runs);
    println!(
        "{} drivers, {:.0} s driven, in {:.1} s -> {}",
        runs.len(),
        simulated_s,
        start.elapsed().as_secs_f64(),
        args.out.join("truth.csv").display()
    );
    Ok(())
}
