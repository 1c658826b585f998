//! The `steerfeel` binary: parses flags into validated arguments and calls the libraries.
//! Errors print as one line on stderr with a non-zero exit.

mod args;
mod bars;
mod cmd;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Personalized EPS steering feel: recognize the driver, control the feel, prove it in simulation.
#[derive(Parser)]
#[command(name = "steerfeel", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Vehicle presets and files: handling figures.
    #[command(subcommand)]
    Vehicle(cmd::vehicle::VehicleCommand),
    /// Run one scenario in closed loop and write its time series and metrics.
    Simulate(cmd::simulate::SimulateArgs),
    /// Drive a population of drivers around the recognition course (logs + truth.csv).
    Population(cmd::population::PopulationArgs),
    /// The whole paper end to end on built-in defaults: recognition, feel runs, margins, report.
    Demo(cmd::demo::DemoArgs),
    /// PID against MPC position tracking: feel, tracking and compute cost per step.
    Compare(cmd::compare::CompareArgs),
    /// Train the style recognition model from a population's logs.
    Train(cmd::train::TrainArgs),
    /// Recognize the driving style of a log, or score a population against its truth.
    Recognize(cmd::recognize::RecognizeArgs),
    /// Position-loop gains and the linearized position loop's margins over 0-140 km/h, beside
    /// Table 2 (`margins` measures the whole controller's loop).
    Tune(cmd::tune::TuneArgs),
    /// Stability margins of the EPS loop measured by sine injection in the closed loop.
    Margins(cmd::margins::MarginsArgs),
    /// Export the controller for other toolchains: an FMI 2.0 Co-Simulation FMU.
    #[command(subcommand)]
    Export(cmd::export::ExportCommand),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Vehicle(c) => cmd::vehicle::run(c),
        Command::Simulate(a) => cmd::simulate::run(&a),
        Command::Population(a) => cmd::population::run(&a),
        Command::Demo(a) => cmd::demo::run(&a),
        Command::Compare(a) => cmd::compare::run(&a),
        Command::Train(a) => cmd::train::run(&a),
        Command::Recognize(a) => cmd::recognize::run(&a),
        Command::Tune(a) => cmd::tune::run(&a),
        Command::Margins(a) => cmd::margins::run(&a),
        Command::Export(c) => cmd::export::run(c),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", one_line(&e));
            ExitCode::FAILURE
        }
    }
}

/// The error and its causes on one line, each cause once: a library error whose text already
/// carries its cause (an OS error, say) does not print that cause again.
fn one_line(e: &anyhow::Error) -> String {
    let mut text = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if !text.contains(&c) {
            text.push_str(": ");
            text.push_str(&c);
        }
    }
    text
}
