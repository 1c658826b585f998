//! `steerfeel tune`: linearizes the steering system (column, torsion bar, wheel, road stiffness,
//! motor lag and sample hold), designs position-loop PID gains for a requested closed-loop
//! bandwidth, and reports gain margin, phase margin and crossover over 0-140 km/h for the
//! calibration's schedule (Table 2 by default) and for the designed gains, hands off and hands on,
//! with Table 2 side by side. These are the margins of the position loop alone, on a linear
//! model; `steerfeel margins` measures the whole controller's loop in the closed-loop simulation
//! (docs/loop-margins.md), where other paths (the torque cancellation through the steering
//! wheel's mode) close as well.

use anyhow::{bail, Result};
use clap::Args;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::tune_report::{schedule_report, MarginsOut, TuneRow};
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

const EXAMPLES: &str =
    "These are the margins of the position loop alone, on a linear model. `steerfeel margins`
measures the whole controller's loop in the closed-loop simulation (docs/loop-margins.md).

Examples:
  steerfeel tune
  steerfeel tune --speed-kph 100 --bandwidth-hz 20
  steerfeel tune --json > tune.json";

/// Arguments of `tune`.
#[derive(Args)]
#[command(after_help = EXAMPLES)]
pub struct TuneArgs {
    /// Also report this speed in detail (0..140 km/h); the table covers 0-140 km/h in any case.
    #[arg(long)]
    speed_kph: Option<f64>,
    /// Desired closed-loop bandwidth of the position loop for the designed gains, Hz.
    #[arg(long, default_value_t = 25.0)]
    bandwidth_hz: f64,
    /// A vehicle preset (paper, paper-as-printed, rav4-2017) or a TOML file.
    #[arg(long, default_value = "paper")]
    vehicle: String,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

fn margins_text(m: &MarginsOut) -> String {
    let f = |x: Option<f64>, p: usize| x.map_or("inf".to_string(), |v| format!("{v:.p$}"));
    format!(
        "{:>6} {:>6} {:>6}{}",
        f(m.gain_margin_db, 1),
        f(m.phase_margin_deg, 1),
        f(m.crossover_hz, 1),
        if m.stable { " " } else { "!" }
    )
}

/// Runs `tune`.
pub fn run(args: &TuneArgs) -> Result<()> {
    if !(args.bandwidth_hz.is_finite() && args.bandwidth_hz > 0.0 && args.bandwidth_hz <= 200.0) {
        bail!(
            "--bandwidth-hz must be in (0, 200], got {}",
            args.bandwidth_hz
        );
    }
    if let Some(v) = args.speed_kph {
        if !(v.is_finite() && (0.0..=140.0).contains(&v)) {
            bail!("--speed-kph must be in 0..140, got {v}");
        }
    }
    let plant = PlantConfig {
        vehicle: VehicleParams::from_name_or_file(&args.vehicle)?,
        eps: EpsParams::default(),
        road: RoadSurface::DRY,
    };
    let report = schedule_report(&plant, args.bandwidth_hz, args.speed_kph);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    println!(
        "Position loop of `{}`: margins GM dB, PM deg, crossover Hz (hands off | hands on; ! = unstable)",
        report.vehicle
    );
    println!(
        "{:>5} | {:>5} {:>5} | {:>5} {:>4} {:>5} | {:>20} | {:>20} | {:>5} {:>5} | {:>20} | {:>20}",
        "km/h",
        "T2 P",
        "T2 D",
        "P",
        "I",
        "D",
        "schedule off",
        "schedule on",
        "des P",
        "des D",
        "designed off",
        "designed on"
    );
    let print = |r: &TuneRow| {
        let (tp, td) = r
            .table2
            .as_ref()
            .map_or(("-".to_string(), "-".to_string()), |t| {
                (format!("{:.2}", t.kp), format!("{:.2}", t.kd_s))
            });
        println!(
            "{:>5.0} | {:>5} {:>5} | {:>5.2} {:>4.1} {:>5.2} | {:>20} | {:>20} | {:>5.2} {:>5.2} | {:>20} | {:>20}",
            r.speed_kph,
            tp,
            td,
            r.scheduled.kp,
            r.scheduled.ki_per_s,
            r.scheduled.kd_s,
            margins_text(&r.scheduled_hands_off),
            margins_text(&r.scheduled_hands_on),
            r.designed.kp,
            r.designed.kd_s,
            margins_text(&r.designed_hands_off),
            margins_text(&r.designed_hands_on),
        );
    };
    for r in &report.schedule {
        print(r);
    }
    if let Some(d) = &report.detail {
        println!(
            "At {:.1} km/h (k_fb {:.1} Nm/rad):",
            d.speed_kph, d.feedback_stiffness_nm_per_rad
        );
        print(d);
    }
    println!(
        "Designed gains: {:.1} Hz first-order closed loop (Kp = c w/k_fb - 1, Kd = J w/k_fb).",
        report.bandwidth_hz
    );
    println!("{}", report.comparison);
    Ok(())
}
