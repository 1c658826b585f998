//! `steerfeel vehicle check-log`: replays a real car's log (speed and steering-wheel angle) through a
//! vehicle preset and reports how well it predicts the measured yaw rate, and the understeer
//! gradient fitted from the log with 95 % intervals (docs/plant.md, "Checked against a real car").

use super::recognize::emit;
use anyhow::{bail, Context, Result};
use clap::Args;
use serde::Serialize;
use std::path::PathBuf;
use steerfeel_sim::validation::{
    fit_understeer_gradient, replay_yaw_rate, ReplayLog, ReplayReport, UndersteerFit,
    UndersteerFits,
};
use steerfeel_sim::vehicle::VehicleParams;
use steerfeel_style::{read_log, ColumnMap};

pub(crate) const EXAMPLES: &str = "Examples:
  steerfeel vehicle check-log --vehicle rav4-2017 --log data/real/comma2k19-rav4-60s.csv \\
      --columns crates/style/maps/comma2k19-rav4.toml
  steerfeel vehicle check-log --vehicle my-car.toml --log drive.csv --columns my-map.toml --json";

/// Arguments of `vehicle check-log`.
#[derive(Args)]
pub struct CheckLogArgs {
    /// A preset (paper, paper-as-printed, rav4-2017) or a TOML file.
    #[arg(long, default_value = "rav4-2017")]
    vehicle: String,
    /// The log: a CSV that `recognize --log` reads (every signal mapped); the check uses its time,
    /// speed, steering-wheel angle and yaw rate.
    #[arg(long)]
    log: PathBuf,
    /// Column map of the log (TOML, as `recognize --columns` reads); without it the columns must
    /// carry the simulator's names and SI units.
    #[arg(long)]
    columns: Option<PathBuf>,
    /// Speed floor of the steady-state understeer fit, m/s.
    #[arg(long, default_value_t = 10.0)]
    min_speed_mps: f64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct CheckLogReport {
    log: String,
    replay: ReplayReport,
    understeer: UndersteerFits,
}

/// Runs `vehicle check-log`.
pub fn check_log(args: &CheckLogArgs) -> Result<()> {
    if !(args.min_speed_mps.is_finite() && args.min_speed_mps > 0.0) {
        bail!(
            "--min-speed-mps must be a positive number of m/s, got {}",
            args.min_speed_mps
        );
    }
    let vehicle = VehicleParams::from_name_or_file(&args.vehicle)?;
    let map = match &args.columns {
        Some(p) => ColumnMap::from_file(p)?,
        None => ColumnMap::default(),
    };
    let signals = read_log(&args.log, &map)?;
    let mut log = ReplayLog::default();
    for s in &signals.samples {
        log.time_s.push(s.time_s);
        log.speed_mps.push(s.speed_mps);
        log.steering_wheel_angle_rad
            .push(s.steering_wheel_angle_rad);
        log.yaw_rate_radps.push(s.yaw_rate_radps);
    }
    let context = || format!("replaying {}", args.log.display());
    let replay = replay_yaw_rate(&vehicle, &log).with_context(context)?;
    let understeer =
        fit_understeer_gradient(&vehicle, &log, args.min_speed_mps).with_context(context)?;
    let report = CheckLogReport {
        log: args.log.display().to_string(),
        replay,
        understeer,
    };
    if args.json {
        emit(&format!("{}\n", serde_json::to_string_pretty(&report)?))
    } else {
        emit(&text(&report))
    }
}

fn text(r: &CheckLogReport) -> String {
    let (p, u) = (&r.replay, &r.understeer);
    let fit_line = |name: &str, f: &UndersteerFit| {
        format!(
            "  {name:<14} {:+.5} rad/(m/s^2), 95 % {:+.5} to {:+.5}{} ({:.0} effective of {} samples){}\n",
            f.gradient_rad_per_mps2,
            f.ci95_low_rad_per_mps2,
            f.ci95_high_rad_per_mps2,
            if f.ci95_clipped_by_grid { " (clipped by the grid)" } else { "" },
            f.effective_samples,
            f.samples,
            if f.contains(u.preset_gradient_rad_per_mps2) {
                ", preset inside"
            } else {
                ", preset OUTSIDE"
            }
        )
    };
    let mut s = format!(
        "log                     {}\nvehicle                 {}\nsamples                 {}\n\
         sensor offsets fitted   angle {:+.2} deg, yaw-rate bias {:+.2} deg/s\n\
         yaw rate                RMS {:.3} deg/s, model error RMS {:.3} deg/s (max {:.3}), R^2 {:.3}, gain measured/model {:.3}\n\
         understeer gradient     preset {:+.5} rad/(m/s^2); log excites v*r at {:.3} m/s^2 RMS\n",
        r.log,
        p.vehicle,
        p.samples,
        p.angle_offset_deg,
        p.yaw_rate_bias_degps,
        p.yaw_rate_rms_degps,
        p.error_rms_degps,
        p.error_max_degps,
        p.r_squared,
        p.gain_measured_over_model,
        u.preset_gradient_rad_per_mps2,
        u.lateral_accel_rms_mps2,
    );
    s += &fit_line("steady state", &u.steady_state);
    s += &fit_line("dynamic replay", &u.dynamic);
    s
}
