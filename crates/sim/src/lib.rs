//! `steerfeel-sim`: the plant and the world. Vehicle, tires, road, column EPS mechanics, the sensor
//! model between the plant and the ECU, driver models, scenarios and metrics. Deterministic and
//! fixed-step: plain data in, time series out.

pub mod closed_loop;
pub mod compare;
pub mod controller;
pub mod driver;
pub mod eps;
pub mod fidelity;
pub mod identification;
pub mod loop_margins;
pub mod margin_sweep;
pub mod metrics;
pub mod plant;
pub mod plant_variation;
pub mod population;
pub mod runner;
pub mod scenario;
pub mod sensors;
pub mod trace;
pub mod tune_report;
pub mod validation;
pub mod vehicle;
