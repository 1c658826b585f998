//! Gain and phase margins of the steering-position loop over 0-140 km/h, hands off and relaxed
//! hands on (`steerfeel_core::tuning`, the linearized column EPS), for the calibration the
//! personalized controller runs and for the same calibration with the paper's Table 2 gains, and
//! the stability criteria they are judged by.

use serde::Serialize;
use steerfeel_core::calibration::{TABLE2_KD_S, TABLE2_KP};
use steerfeel_core::tuning::{margins, Hands, LoopController, LoopPlantModel, Margins};
use steerfeel_core::Calibration;

use crate::controller::personalized::{core_vehicle_parameters, CONTROL_PERIOD_S};
use crate::plant::PlantConfig;

/// Required gain margin, dB.
pub const MIN_GAIN_MARGIN_DB: f64 = 6.0;
/// Required phase margin, deg.
pub const MIN_PHASE_MARGIN_DEG: f64 = 45.0;
/// Speed step of the sweep, km/h.
pub const STEP_KPH: f64 = 5.0;
/// Highest speed of the sweep, km/h.
pub const MAX_KPH: f64 = 140.0;

/// Gains and margins of one schedule at one speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoopPoint {
    /// P gain.
    pub kp: f64,
    /// D gain, s.
    pub kd_s: f64,
    /// I gain, 1/s.
    pub ki_per_s: f64,
    /// Gain margin hands off, dB.
    pub gain_margin_hands_off_db: f64,
    /// Phase margin hands off, deg.
    pub phase_margin_hands_off_deg: f64,
    /// Gain margin hands on, dB.
    pub gain_margin_hands_on_db: f64,
    /// Phase margin hands on, deg.
    pub phase_margin_hands_on_deg: f64,
    /// Loop bandwidth hands on, rad/s.
    pub bandwidth_hands_on_radps: f64,
    /// Closed loop stable hands off and on.
    pub stable: bool,
}

impl LoopPoint {
    /// Smallest gain margin of the two hand conditions, dB.
    pub fn min_gain_margin_db(&self) -> f64 {
        self.gain_margin_hands_off_db
            .min(self.gain_margin_hands_on_db)
    }

    /// Smallest phase margin of the two hand conditions, deg.
    pub fn min_phase_margin_deg(&self) -> f64 {
        self.phase_margin_hands_off_deg
            .min(self.phase_margin_hands_on_deg)
    }

    /// Stable with at least [`MIN_GAIN_MARGIN_DB`] and [`MIN_PHASE_MARGIN_DEG`], hands off and on.
    pub fn meets_criteria(&self) -> bool {
        self.stable
            && self.min_gain_margin_db() >= MIN_GAIN_MARGIN_DB
            && self.min_phase_margin_deg() >= MIN_PHASE_MARGIN_DEG
    }
}

/// Both schedules at one speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpeedRow {
    /// Speed, km/h.
    pub speed_kph: f64,
    /// Our schedule (the calibration the personalized controller runs).
    pub ours: LoopPoint,
    /// The paper's Table 2 gains on the same loop.
    pub table2: LoopPoint,
}

/// Which schedule of a [`SpeedRow`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Schedule {
    /// The calibration the personalized controller runs.
    Ours,
    /// The same calibration with Table 2's P and D gains.
    Table2,
}

impl SpeedRow {
    /// The point of `schedule`.
    pub fn point(&self, schedule: Schedule) -> &LoopPoint {
        match schedule {
            Schedule::Ours => &self.ours,
            Schedule::Table2 => &self.table2,
        }
    }
}

/// The sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginsTable {
    /// Every [`STEP_KPH`] from 0 to [`MAX_KPH`].
    pub rows: Vec<SpeedRow>,
}

impl MarginsTable {
    /// Smallest gain margin of `schedule` over the sweep, hands off or on, dB.
    pub fn min_gain_margin_db(&self, schedule: Schedule) -> f64 {
        self.rows
            .iter()
            .map(|r| r.point(schedule).min_gain_margin_db())
            .fold(f64::INFINITY, f64::min)
    }

    /// Smallest phase margin of `schedule` over the sweep, hands off or on, deg.
    pub fn min_phase_margin_deg(&self, schedule: Schedule) -> f64 {
        self.rows
            .iter()
            .map(|r| r.point(schedule).min_phase_margin_deg())
            .fold(f64::INFINITY, f64::min)
    }

    /// `schedule` meets the criteria at every speed.
    pub fn meets_criteria(&self, schedule: Schedule) -> bool {
        self.rows.iter().all(|r| r.point(schedule).meets_criteria())
    }

    /// Speeds where `schedule` misses the criteria, km/h.
    pub fn failing_speeds_kph(&self, schedule: Schedule) -> Vec<f64> {
        self.rows
            .iter()
            .filter(|r| !r.point(schedule).meets_criteria())
            .map(|r| r.speed_kph)
            .collect()
    }
}

/// Gains and margins of `cal` on `plant`'s linearized loop at `speed_mps`.
pub fn loop_point(cal: &Calibration, plant: &PlantConfig, speed_mps: f64) -> LoopPoint {
    let vehicle = core_vehicle_parameters(plant);
    let ctrl = LoopController::from_calibration(cal, speed_mps);
    let m = |hands| -> Margins {
        margins(
            &LoopPlantModel::new(vehicle, speed_mps, hands, CONTROL_PERIOD_S),
            &ctrl,
        )
    };
    let off = m(Hands::Off);
    let on = m(Hands::RELAXED);
    LoopPoint {
        kp: ctrl.gains.kp,
        kd_s: ctrl.gains.kd_s,
        ki_per_s: ctrl.gains.ki_per_s,
        gain_margin_hands_off_db: off.gain_margin_db,
        phase_margin_hands_off_deg: off.phase_margin_deg,
        gain_margin_hands_on_db: on.gain_margin_db,
        phase_margin_hands_on_deg: on.phase_margin_deg,
        bandwidth_hands_on_radps: on.bandwidth_radps,
        stable: off.stable && on.stable,
    }
}

/// Our calibration for `plant` (what `PersonalizedController::for_plant` runs).
pub fn our_calibration(plant: &PlantConfig) -> Calibration {
    Calibration::for_vehicle(&core_vehicle_parameters(plant))
}

/// The same calibration with Table 2's P and D gains.
pub fn table2_calibration(plant: &PlantConfig) -> Calibration {
    let mut cal = our_calibration(plant);
    cal.position_loop.kp = TABLE2_KP;
    cal.position_loop.kd_s = TABLE2_KD_S;
    cal
}

/// Margins every [`STEP_KPH`] over 0-[`MAX_KPH`] for both schedules.
pub fn margins_table(plant: &PlantConfig) -> MarginsTable {
    let ours = our_calibration(plant);
    let table2 = table2_calibration(plant);
    let n = (MAX_KPH / STEP_KPH).round() as usize;
    let rows = (0..=n)
        .map(|i| {
            let kph = i as f64 * STEP_KPH;
            SpeedRow {
                speed_kph: kph,
                ours: loop_point(&ours, plant, kph / 3.6),
                table2: loop_point(&table2, plant, kph / 3.6),
            }
        })
        .collect();
    MarginsTable { rows }
}
