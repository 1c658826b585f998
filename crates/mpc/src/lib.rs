//! `steerfeel-mpc`: a linear MPC for the EPS steering-position loop, the alternative to the PID
//! position loop of `steerfeel-core`.
//!
//! The prediction model is the column-EPS steering system of the plant contract linearized at the
//! current speed ([`SteeringModel`]), discretized exactly ([`DiscreteModel`]) and condensed into a
//! QP over the assist-torque moves per speed bin ([`CondensedQp`]). Each step [`MpcTracker::step`]
//! solves it with clarabel under the torque and torque-rate limits and returns the first move; an
//! infeasible, failed, non-finite or too-slow solve returns the PID's torque instead, with the reason
//! in [`MpcStatus`].
//!
//! What is predicted and tracked is set by [`Prediction`]: the steering-wheel angle with the wheel
//! free under a held hand torque, or the column angle with the measured torsion-bar torque held
//! (what the motor sees whatever holds the wheel; the one to use in a car, and the one the
//! simulator's closed loop uses). With [`SteeringModel::road_friction_mu`] set, the road load
//! saturates at the tire's peak, and its excess over the linear model's is fed to the prediction
//! and the observer as a known column torque.
//!
//! ```
//! use steerfeel_mpc::{MpcConfig, MpcInput, MpcTracker, SteeringModel};
//! let mut mpc = MpcTracker::new(MpcConfig::default(), SteeringModel::default()).unwrap();
//! let out = mpc.step(&MpcInput {
//!     target_angle_rad: 0.1,
//!     speed_mps: 20.0,
//!     ..MpcInput::default()
//! });
//! assert!(out.status.is_solved());
//! assert!(out.assist_torque_nm > 0.0 && out.assist_torque_nm <= 5.0 + 1e-12);
//! ```

pub mod condensed;
pub mod config;
pub mod discrete;
pub mod error;
pub mod model;
pub mod observer;
pub mod position_tracker;
pub mod qp;
pub mod tracker;

pub use condensed::CondensedQp;
pub use config::{MpcConfig, Prediction, QpPolicy};
pub use discrete::DiscreteModel;
pub use error::MpcError;
pub use model::{ContinuousModel, SteeringModel};
pub use observer::ObserverGain;
pub use position_tracker::{MpcPositionTracker, TrackerCounts};
pub use tracker::{FallbackReason, MoveConstraints, MpcInput, MpcOutput, MpcStatus, MpcTracker};
