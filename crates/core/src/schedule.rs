//! The breakpoint grids every calibration table is laid out on.

/// Number of breakpoints of the coarse speed schedules (Table 2's 0, 20, ..., 140 km/h).
pub const SCHEDULE_POINTS: usize = 8;
/// Number of breakpoints of the fine low-speed tables (chassis inverse, steering hold).
pub const CHASSIS_POINTS: usize = 12;
/// Number of angle breakpoints of the hysteresis tables.
pub const ANGLE_POINTS: usize = 4;

/// Table 2's speeds, 0..140 km/h in 20 km/h steps, in m/s.
pub const SCHEDULE_SPEEDS_MPS: [f64; SCHEDULE_POINTS] = [
    0.0,
    20.0 / 3.6,
    40.0 / 3.6,
    60.0 / 3.6,
    80.0 / 3.6,
    100.0 / 3.6,
    120.0 / 3.6,
    140.0 / 3.6,
];

/// Speeds of the chassis-inverse and hold tables, m/s: dense where the intensity blend and the
/// 1/v^2 kinematics change fast.
pub const CHASSIS_SPEEDS_MPS: [f64; CHASSIS_POINTS] = [
    0.0, 3.0, 3.75, 4.5, 5.25, 6.0, 8.0, 11.0, 15.0, 21.0, 29.0, 39.0,
];
