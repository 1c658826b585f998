//! What the demo is told, and the defaults it derives from that: driver counts, seeds, roads, the
//! styles run with the MPC tracker, and the simulated car.

use std::path::PathBuf;
use steerfeel_core::Style;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

/// Everything the demo is told.
#[derive(Debug, Clone)]
pub struct DemoConfig {
    /// Output directory.
    pub out: PathBuf,
    /// Seed of the training population; the new drivers and the test drivers derive from it.
    pub seed: u64,
    /// Fewer drivers, dry road only, MPC for the aggressive style only.
    pub quick: bool,
    /// Worker threads for independent runs.
    pub threads: usize,
    /// Training drivers instead of the default.
    pub drivers: Option<usize>,
    /// New drivers for the online check instead of the default.
    pub new_drivers: Option<usize>,
}

/// Training drivers of the full demo: one course drive gives about 11 steering events, so 28
/// drivers (7 aggressive, 14 normal, 7 conservative) give about the paper's 300 samples.
pub const TRAINING_DRIVERS: usize = 28;
/// Training drivers of `--quick`.
pub const QUICK_TRAINING_DRIVERS: usize = 8;
/// New drivers recognized online (the paper's 20).
pub const NEW_DRIVERS: usize = 20;
/// New drivers of `--quick`.
pub const QUICK_NEW_DRIVERS: usize = 8;
/// Populations the recognition is scored on (the demo's seed and the next ones), for its spread.
pub const RECOGNITION_SEEDS: u64 = 3;
/// The same for `--quick`.
pub const QUICK_RECOGNITION_SEEDS: u64 = 2;
/// Offset of the new drivers' seed from the training population's.
pub const NEW_DRIVER_SEED_OFFSET: u64 = 1_000_000;

impl DemoConfig {
    /// The defaults (seed 1, full run, one thread) writing into `out`.
    pub fn new(out: impl Into<PathBuf>) -> Self {
        DemoConfig {
            out: out.into(),
            seed: 1,
            quick: false,
            threads: 1,
            drivers: None,
            new_drivers: None,
        }
    }

    /// Training drivers.
    pub fn training_drivers(&self) -> usize {
        match (self.drivers, self.quick) {
            (Some(n), _) => n,
            (None, true) => QUICK_TRAINING_DRIVERS,
            (None, false) => TRAINING_DRIVERS,
        }
    }

    /// New drivers for the online check.
    pub fn new_drivers(&self) -> usize {
        match (self.new_drivers, self.quick) {
            (Some(n), _) => n,
            (None, true) => QUICK_NEW_DRIVERS,
            (None, false) => NEW_DRIVERS,
        }
    }

    /// Seed of the new drivers: a different draw from the training population's.
    pub fn new_driver_seed(&self) -> u64 {
        Self::new_driver_seed_for(self.seed)
    }

    /// Training seeds the recognition is scored on: the demo's and the next ones.
    pub fn recognition_seeds(&self) -> Vec<u64> {
        let n = if self.quick {
            QUICK_RECOGNITION_SEEDS
        } else {
            RECOGNITION_SEEDS
        };
        (0..n).map(|k| self.seed.wrapping_add(k)).collect()
    }

    /// Seed of the new drivers scored against a model trained on population `training_seed`.
    pub fn new_driver_seed_for(training_seed: u64) -> u64 {
        training_seed.wrapping_add(NEW_DRIVER_SEED_OFFSET)
    }

    /// Roads of the feel runs.
    pub fn roads(&self) -> Vec<RoadSurface> {
        if self.quick {
            vec![RoadSurface::DRY]
        } else {
            vec![RoadSurface::DRY, RoadSurface::WET, RoadSurface::SNOW]
        }
    }

    /// Styles run with the MPC tracker too (Fig. 12 is the aggressive one).
    pub fn mpc_styles(&self) -> Vec<Style> {
        if self.quick {
            vec![Style::Aggressive]
        } else {
            Style::ALL.to_vec()
        }
    }
}

/// The simulated car on a road: the `paper` vehicle with the default column EPS.
pub fn plant(road: RoadSurface) -> PlantConfig {
    PlantConfig {
        vehicle: VehicleParams::paper(),
        eps: EpsParams::default(),
        road,
    }
}
