//! Load transfer and combined slip ([`TireForceModel::Combined`]): the wheel loads from the
//! body's (lagged) accelerations, two load-sensitive brush tires per axle with peak and sliding
//! friction, the brake and drive forces through the tires, and a friction circle per wheel.
//! Derivation and sources: `docs/plant.md`, "Load transfer and combined slip".

use super::params::{VehicleParams, GRAVITY_MPS2};
use super::tire::{brush_force_from_tan_n, brush_peak_share, brush_sliding_ratio_for};
use super::tire_force_model::TireForceModel;

/// Share of a wheel's grip the brake or drive force may take: an ABS / traction-control cap
/// (assumed, not a measured ABS figure), so a braking wheel keeps sqrt(1 - 0.9^2) = 44 % of its
/// grip for cornering.
pub const LONGITUDINAL_GRIP_SHARE: f64 = 0.9;
/// Lag of the load transfer behind the body's accelerations, standing in for the roll and pitch
/// motion of the sprung mass (assumed: about 2 zeta / omega_n of a 1.5 Hz body mode damped at
/// 0.5); it also keeps the loads out of an algebraic loop with the forces they make.
pub const LOAD_TRANSFER_LAG_S: f64 = 0.1;

/// The combined model's constants for one vehicle, computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CombinedSlip {
    mass_kg: f64,
    front_wheel_static_load_n: f64,
    rear_wheel_static_load_n: f64,
    /// m h / L: the load moved to the rear axle per m/s^2 of forward acceleration.
    longitudinal_transfer_kg: f64,
    /// chi_f m h / t: the load moved to the outer front wheel per m/s^2 of lateral acceleration.
    front_lateral_transfer_kg: f64,
    /// (1 - chi_f) m h / t.
    rear_lateral_transfer_kg: f64,
    load_sensitivity: f64,
    /// The brush model's mu_s / mu_a, for the vehicle's sliding over peak friction.
    brush_sliding_ratio: f64,
    /// mu_a / mu: the brush model's adhesion coefficient over the road's peak friction.
    adhesion_over_peak: f64,
    front_wheel_stiffness_n_per_rad: f64,
    rear_wheel_stiffness_n_per_rad: f64,
    front_brake_share: f64,
    front_drive_share: f64,
}

/// One axle's forces in its wheel frame and its load.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AxleForces {
    /// Longitudinal (brake negative, drive positive), both wheels.
    pub longitudinal_n: f64,
    /// Lateral, both wheels.
    pub lateral_n: f64,
    /// Sum over both wheels of the lateral force times its remaining pneumatic-trail fraction
    /// (1 - z, linear in the slip angle's tangent, zero at full sliding): the aligning moment is
    /// this times the zero-slip trail.
    pub trail_weighted_lateral_n: f64,
    /// Vertical load, both wheels.
    pub load_n: f64,
}

/// Accelerations that set the loads and the demand, each from a state (no algebraic loop).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LoadInputs {
    /// Lagged longitudinal acceleration of the body.
    pub longitudinal_accel_mps2: f64,
    /// Lagged lateral acceleration of the body.
    pub lateral_accel_mps2: f64,
    /// Longitudinal acceleration the driver or cruise control asks for (lagged command).
    pub demand_mps2: f64,
}

impl CombinedSlip {
    /// The constants for `p`, or `None` when its tire-force model is [`TireForceModel::Static`].
    pub fn for_vehicle(p: &VehicleParams) -> Option<Self> {
        if p.tire_force_model != TireForceModel::Combined {
            return None;
        }
        let l = p.cg_to_front_axle_m + p.cg_to_rear_axle_m;
        let u = brush_sliding_ratio_for(p.sliding_friction_ratio);
        let lateral_kg = p.mass_kg * p.cg_height_m / p.track_width_m;
        Some(CombinedSlip {
            mass_kg: p.mass_kg,
            front_wheel_static_load_n: 0.5 * p.mass_kg * GRAVITY_MPS2 * p.cg_to_rear_axle_m / l,
            rear_wheel_static_load_n: 0.5 * p.mass_kg * GRAVITY_MPS2 * p.cg_to_front_axle_m / l,
            longitudinal_transfer_kg: p.mass_kg * p.cg_height_m / l,
            front_lateral_transfer_kg: p.front_roll_stiffness_share * lateral_kg,
            rear_lateral_transfer_kg: (1.0 - p.front_roll_stiffness_share) * lateral_kg,
            load_sensitivity: p.tire_load_sensitivity,
            brush_sliding_ratio: u,
            adhesion_over_peak: 1.0 / brush_peak_share(u),
            front_wheel_stiffness_n_per_rad: 0.5 * p.front_cornering_stiffness_n_per_rad,
            rear_wheel_stiffness_n_per_rad: 0.5 * p.rear_cornering_stiffness_n_per_rad,
            front_brake_share: p.front_brake_share,
            front_drive_share: p.front_drive_share,
        })
    }

    /// Both axles' forces on a road of peak friction `mu`, for the tangents of the axles' slip
    /// angles. `(front, rear)`.
    pub fn axle_forces(
        &self,
        mu: f64,
        tan_front: f64,
        tan_rear: f64,
        inputs: &LoadInputs,
    ) -> (AxleForces, AxleForces) {
        // Longitudinal transfer m a_x h / L, at most the whole of an axle's static load.
        let (f0, r0) = (
            2.0 * self.front_wheel_static_load_n,
            2.0 * self.rear_wheel_static_load_n,
        );
        let to_rear =
            (self.longitudinal_transfer_kg * inputs.longitudinal_accel_mps2).clamp(-r0, f0);
        let (front_load, rear_load) = (f0 - to_rear, r0 + to_rear);
        let demand_n = self.mass_kg * inputs.demand_mps2;
        let front_share = if demand_n < 0.0 {
            self.front_brake_share
        } else {
            self.front_drive_share
        };
        let ay = inputs.lateral_accel_mps2;
        let front = self.axle(
            mu,
            tan_front,
            front_load,
            self.front_lateral_transfer_kg * ay,
            self.front_wheel_static_load_n,
            self.front_wheel_stiffness_n_per_rad,
            front_share * demand_n,
        );
        let rear = self.axle(
            mu,
            tan_rear,
            rear_load,
            self.rear_lateral_transfer_kg * ay,
            self.rear_wheel_static_load_n,
            self.rear_wheel_stiffness_n_per_rad,
            (1.0 - front_share) * demand_n,
        );
        (front, rear)
    }

    #[allow(clippy::too_many_arguments)]
    fn axle(
        &self,
        mu: f64,
        tan_slip: f64,
        load_n: f64,
        lateral_transfer_n: f64,
        wheel_static_load_n: f64,
        wheel_stiffness_n_per_rad: f64,
        longitudinal_demand_n: f64,
    ) -> AxleForces {
        // Load goes to the outer wheel (the right one in a left turn, a_y > 0); a wheel cannot
        // carry less than nothing.
        let half = 0.5 * load_n;
        let shift = lateral_transfer_n.clamp(-half, half);
        let mut out = AxleForces {
            load_n,
            ..AxleForces::default()
        };
        for wheel_load_n in [half - shift, half + shift] {
            let sensitivity = 1.0
                - self.load_sensitivity * (wheel_load_n - wheel_static_load_n)
                    / wheel_static_load_n;
            let grip_n = mu * sensitivity.max(0.0) * wheel_load_n;
            let cap_n = LONGITUDINAL_GRIP_SHARE * grip_n;
            let fx = (0.5 * longitudinal_demand_n).clamp(-cap_n, cap_n);
            // Friction circle: the lateral force has what the longitudinal one leaves.
            let lateral_grip_n = (grip_n * grip_n - fx * fx).max(0.0).sqrt();
            let (fy, z) = brush_force_from_tan_n(
                tan_slip,
                wheel_stiffness_n_per_rad,
                self.adhesion_over_peak * lateral_grip_n,
                self.brush_sliding_ratio,
            );
            out.longitudinal_n += fx;
            out.lateral_n += fy;
            out.trail_weighted_lateral_n += fy * (1.0 - z);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn combined() -> (VehicleParams, CombinedSlip) {
        let p = VehicleParams {
            tire_force_model: TireForceModel::Combined,
            ..VehicleParams::paper()
        };
        let c = CombinedSlip::for_vehicle(&p).unwrap();
        (p, c)
    }

    #[test]
    fn static_vehicle_has_no_combined_model() {
        let p = VehicleParams {
            tire_force_model: TireForceModel::Static,
            ..VehicleParams::paper()
        };
        assert!(CombinedSlip::for_vehicle(&p).is_none());
    }

    #[test]
    fn loads_move_by_m_a_h_over_l_and_t_and_sum_to_the_weight() {
        let (p, c) = combined();
        let w = p.mass_kg * GRAVITY_MPS2;
        let l = p.cg_to_front_axle_m + p.cg_to_rear_axle_m;
        let inputs = LoadInputs {
            longitudinal_accel_mps2: -4.0,
            lateral_accel_mps2: 3.0,
            demand_mps2: 0.0,
        };
        let (f, r) = c.axle_forces(1.0, 0.0, 0.0, &inputs);
        assert!((f.load_n + r.load_n - w).abs() < 1e-9);
        let static_front = w * p.cg_to_rear_axle_m / l;
        let expected = p.mass_kg * 4.0 * p.cg_height_m / l;
        assert!((f.load_n - static_front - expected).abs() < 1e-9);
    }

    #[test]
    fn every_wheel_stays_in_its_friction_circle_and_the_sum_within_mu_m_g() {
        let (p, c) = combined();
        let w = p.mass_kg * GRAVITY_MPS2;
        for mu in [0.3, 1.0] {
            for ax in [-9.0, -4.0, 0.0, 3.0] {
                for ay in [-8.0, 0.0, 2.0, 9.0] {
                    for demand in [-12.0, -4.0, 0.0, 2.0] {
                        for t in [-0.3, -0.05, 0.0, 0.02, 0.1, 0.6] {
                            let inputs = LoadInputs {
                                longitudinal_accel_mps2: ax,
                                lateral_accel_mps2: ay,
                                demand_mps2: demand,
                            };
                            let (f, r) = c.axle_forces(mu, t, t, &inputs);
                            let total = f.longitudinal_n.hypot(f.lateral_n)
                                + r.longitudinal_n.hypot(r.lateral_n);
                            assert!(
                                total <= mu * w * (1.0 + 1e-12),
                                "{mu} {ax} {ay} {demand} {t}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn lateral_transfer_lowers_the_axle_peak_by_the_load_sensitivity() {
        // With dF moved across an axle whose wheels carry Fz0 each, the axle's grip is
        // mu (2 Fz0 - 2 kappa dF^2 / Fz0): the two wheels' losses and gains do not cancel.
        let (p, c) = combined();
        let fz0 = c.front_wheel_static_load_n;
        let ay = 5.0;
        let df = p.front_roll_stiffness_share * p.mass_kg * ay * p.cg_height_m / p.track_width_m;
        let inputs = LoadInputs {
            lateral_accel_mps2: ay,
            ..LoadInputs::default()
        };
        // Past full sliding the force is the sliding one, mu_s/mu_a of the adhesion limit.
        let (f, _) = c.axle_forces(1.0, 10.0, 0.0, &inputs);
        let peak = 2.0 * fz0 - 2.0 * p.tire_load_sensitivity * df * df / fz0;
        let sliding = peak * c.brush_sliding_ratio * c.adhesion_over_peak;
        assert!(
            (f.lateral_n - sliding).abs() < 1e-6 * peak,
            "{} {sliding}",
            f.lateral_n
        );
        assert!((sliding / peak - p.sliding_friction_ratio).abs() < 1e-9);
    }
}
