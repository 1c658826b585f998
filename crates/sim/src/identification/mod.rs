//! Identification of the closed driver-vehicle loop against McRuer's crossover model.
//!
//! A known sum of sines is added to the driver's intended steering-wheel angle, the point where
//! all the driver's feedback paths (near and far point, heading, yaw rate) join before the
//! neuromuscular system. With `u = i + n + f` the signal entering the neuromuscular system
//! (intended angle, remnant noise, forcing) and the loop closing from `u` back to `i`
//! through arms, column, tires, vehicle, vision and reaction delay, `i = -L u`, so at each forcing
//! frequency `L(jw) = -I(jw) / U(jw)`: the open-loop describing function of the whole
//! driver-vehicle system, broken at the driver's output. McRuer's crossover model says that
//! near crossover `L(jw) ~ w_c exp(-j w tau_e) / (j w)` (McRuer & Jex 1967; McRuer et al. 1977,
//! Human Factors 19(4), "New results in driver steering control models"). [`CrossoverFit`]
//! reads `w_c` where `|L|` crosses 1 and `tau_e` from the phase near it.

pub mod crossover_fit;
pub mod fourier;
pub mod loop_run;
pub mod sum_of_sines;

pub use crossover_fit::{fit_crossover, CrossoverFit, CrossoverFitError};
pub use fourier::fourier_coefficient;
pub use loop_run::{identify_driver_loop, LoopIdentification, LoopIdentificationSpec};
pub use sum_of_sines::SumOfSines;
