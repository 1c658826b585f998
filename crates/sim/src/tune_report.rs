//! The position loop's gains and margins at Table 2's speeds, for the calibration's schedule and
//! for gains designed to a requested closed-loop bandwidth, hands off and hands on, with Table 2
//! beside them (what `steerfeel tune` prints).

use serde::Serialize;
use steerfeel_core::calibration::{TABLE2_KD_S, TABLE2_KP};
use steerfeel_core::position_loop::PidGains;
use steerfeel_core::tuning::{tune, Margins, TuneReport};
use steerfeel_core::Calibration;

use crate::controller::personalized::{core_vehicle_parameters, CONTROL_PERIOD_S};
use crate::plant::PlantConfig;

/// Margins in report units (`None` for an infinite margin).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MarginsOut {
    /// Gain margin, dB.
    pub gain_margin_db: Option<f64>,
    /// Phase margin, deg.
    pub phase_margin_deg: Option<f64>,
    /// Gain crossover, Hz.
    pub crossover_hz: Option<f64>,
    /// Closed loop stable.
    pub stable: bool,
}

impl From<Margins> for MarginsOut {
    fn from(m: Margins) -> Self {
        let finite = |x: f64| x.is_finite().then_some(x);
        MarginsOut {
            gain_margin_db: finite(m.gain_margin_db),
            phase_margin_deg: finite(m.phase_margin_deg),
            crossover_hz: finite(m.crossover_radps / (2.0 * std::f64::consts::PI)),
            stable: m.stable,
        }
    }
}

/// PID gains in report units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GainsOut {
    /// P gain.
    pub kp: f64,
    /// I gain, 1/s.
    pub ki_per_s: f64,
    /// D gain, s.
    pub kd_s: f64,
}

impl From<PidGains> for GainsOut {
    fn from(p: PidGains) -> Self {
        GainsOut {
            kp: p.kp,
            ki_per_s: p.ki_per_s,
            kd_s: p.kd_s,
        }
    }
}

/// One speed of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TuneRow {
    /// Speed, km/h.
    pub speed_kph: f64,
    /// Feedback stiffness the loop sees, Nm/rad.
    pub feedback_stiffness_nm_per_rad: f64,
    /// Table 2's gains, at Table 2's speeds.
    pub table2: Option<GainsOut>,
    /// The calibration's scheduled gains.
    pub scheduled: GainsOut,
    /// Their margins hands off.
    pub scheduled_hands_off: MarginsOut,
    /// Their margins hands on.
    pub scheduled_hands_on: MarginsOut,
    /// Gains designed for the requested bandwidth.
    pub designed: GainsOut,
    /// Their margins hands off.
    pub designed_hands_off: MarginsOut,
    /// Their margins hands on.
    pub designed_hands_on: MarginsOut,
}

/// The whole report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScheduleReport {
    /// Vehicle name.
    pub vehicle: String,
    /// Requested closed-loop bandwidth, Hz.
    pub bandwidth_hz: f64,
    /// One row per Table 2 speed.
    pub schedule: Vec<TuneRow>,
    /// The extra speed asked for, if any.
    pub detail: Option<TuneRow>,
    /// One sentence comparing the schedule with Table 2.
    pub comparison: String,
}

/// Table 2's speeds, km/h.
pub const SCHEDULE_KPH: [f64; 8] = [0.0, 20.0, 40.0, 60.0, 80.0, 100.0, 120.0, 140.0];

fn row(r: &TuneReport, kph: f64) -> TuneRow {
    let table2 = SCHEDULE_KPH
        .iter()
        .position(|k| (k - kph).abs() < 1e-9)
        .map(|i| GainsOut {
            kp: TABLE2_KP[i],
            ki_per_s: 0.0,
            kd_s: TABLE2_KD_S[i],
        });
    TuneRow {
        speed_kph: kph,
        feedback_stiffness_nm_per_rad: r.feedback_stiffness_nm_per_rad,
        table2,
        scheduled: r.scheduled.into(),
        scheduled_hands_off: r.scheduled_margins_hands_off.into(),
        scheduled_hands_on: r.scheduled_margins_hands_on.into(),
        designed: r.designed.into(),
        designed_hands_off: r.designed_margins_hands_off.into(),
        designed_hands_on: r.designed_margins_hands_on.into(),
    }
}

fn comparison(rows: &[TuneRow]) -> String {
    let differs: Vec<String> = rows
        .iter()
        .filter_map(|r| {
            let t = r.table2.as_ref()?;
            ((t.kp - r.scheduled.kp).abs() > 1e-9 || (t.kd_s - r.scheduled.kd_s).abs() > 1e-9)
                .then(|| format!("{:.0} km/h", r.speed_kph))
        })
        .collect();
    let scheduled = || {
        rows.iter()
            .flat_map(|r| [&r.scheduled_hands_off, &r.scheduled_hands_on])
    };
    let worst_gm = scheduled()
        .filter_map(|m| m.gain_margin_db)
        .fold(f64::INFINITY, f64::min);
    let worst_pm = scheduled()
        .filter_map(|m| m.phase_margin_deg)
        .fold(f64::INFINITY, f64::min);
    let mut s = if differs.is_empty() {
        "The schedule is Table 2's P and D".to_string()
    } else {
        format!(
            "The schedule is Table 2's P and D except at {} (Table 2's points have too little \
             phase margin on this steering: crates/core/src/position_loop.rs)",
            differs.join(", ")
        )
    };
    s.push_str(&format!(
        ", plus a small Ki (Table 2 has none); its worst margins over 0-140 km/h, hands off and on, \
         are {worst_gm:.1} dB and {worst_pm:.1} deg."
    ));
    s
}

/// The report for `plant`'s vehicle with its own calibration, gains designed for a first-order
/// closed loop of `bandwidth_hz`, and optionally one more speed in detail.
pub fn schedule_report(
    plant: &PlantConfig,
    bandwidth_hz: f64,
    detail_kph: Option<f64>,
) -> ScheduleReport {
    let params = core_vehicle_parameters(plant);
    let cal = Calibration::for_vehicle(&params);
    let bw = 2.0 * std::f64::consts::PI * bandwidth_hz;
    let at = |kph: f64| row(&tune(&cal, &params, kph / 3.6, bw, CONTROL_PERIOD_S), kph);
    let schedule: Vec<TuneRow> = SCHEDULE_KPH.iter().map(|k| at(*k)).collect();
    ScheduleReport {
        vehicle: plant.vehicle.name.clone(),
        bandwidth_hz,
        comparison: comparison(&schedule),
        detail: detail_kph.map(at),
        schedule,
    }
}
