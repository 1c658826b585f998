//! `steerfeel recognize`: the online recognizer over one log, or scored over a population.

use anyhow::{bail, Context, Result};
use clap::Args;
use std::path::PathBuf;
use steerfeel_style::text::{population_text, recognition_text};
use steerfeel_style::{recognize_log, score_population, ColumnMap, Model};

use crate::args::ModeArg;

/// Shown at the end of `--help`.
const EXAMPLES: &str = "Examples:
  steerfeel recognize --model model.json --log pop/driver_003.csv
  steerfeel recognize --model model.json --log drive.csv --mode continuous --json
  steerfeel recognize --model model.json --log comma2k19-rav4-60s.csv \\
      --columns crates/style/maps/comma2k19-rav4.toml
  steerfeel recognize --model model.json --population new-drivers --json";

/// Arguments of `recognize`.
///
/// Runs the model through the online recognizer (the same per-sample update as on the ECU).
/// Once mode (the paper's) decides on the first steering event and locks; continuous mode
/// follows a sustained change of style (confidence + hysteresis, thresholds in the model).
#[derive(Args)]
#[command(verbatim_doc_comment, after_help = EXAMPLES)]
pub struct RecognizeArgs {
    /// Model artifact written by `steerfeel train`.
    #[arg(long)]
    model: PathBuf,
    /// One log (CSV with a header; our column names in SI unless --columns maps them).
    #[arg(
        long,
        conflicts_with = "population",
        required_unless_present = "population"
    )]
    log: Option<PathBuf>,
    /// A population directory (truth.csv + logs): score against the latent and FCM labels.
    #[arg(long)]
    population: Option<PathBuf>,
    /// Once: decide on the first event and lock. Continuous: keep following.
    #[arg(long, value_enum, default_value_t = ModeArg::Once)]
    mode: ModeArg,
    /// Column map (TOML) from the log's names and units onto ours (with --log only).
    #[arg(long, requires = "log")]
    columns: Option<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

/// Runs `recognize`.
pub fn run(args: &RecognizeArgs) -> Result<()> {
    let model = Model::load(&args.model)?;
    let mode = args.mode.into();
    if let Some(dir) = &args.population {
        let score = score_population(&model, dir, mode)?;
        if args.json {
            emit(&format!("{}\n", to_json(&score)?))?;
        } else {
            emit(&population_text(&score))?;
        }
        return Ok(());
    }
    let Some(log) = &args.log else {
        bail!("give --log FILE.csv or --population DIR");
    };
    let map = match &args.columns {
        Some(p) => Some(ColumnMap::from_file(p)?),
        None => None,
    };
    let report = recognize_log(&model, log, mode, map.as_ref())?;
    if args.json {
        emit(&format!("{}\n", to_json(&report)?))?;
    } else {
        emit(&recognition_text(&report))?;
    }
    Ok(())
}

/// Writes to stdout; a closed pipe (`| head`) ends quietly instead of panicking.
pub fn emit(text: &str) -> Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e).context("writing to stdout"),
        _ => Ok(()),
    }
}

fn to_json<T: serde::Serialize>(value: &T) -> Result<String> {
    serde_json::to_string_pretty(value).context("serializing the result")
}
