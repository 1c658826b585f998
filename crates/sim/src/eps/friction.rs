//! Column and rack friction at the column: the smoothed Coulomb law (the default, see
//! `docs/plant.md` for why) or Karnopp stick-slip, selected by [`FrictionModel`]. Equations and
//! parameter sources: `docs/plant.md`.
//!
//! Karnopp (1985): outside a small velocity window the column slides and friction is the Coulomb
//! level against the motion, plus a Stribeck rise toward breakaway at low speed. Inside the window the column sticks: friction is whatever holds it,
//! up to the breakaway (static) level. Here the holding torque also brings the residual rate in the
//! window to zero with a short time constant, so a stuck column does not drift, and it never pushes
//! the column along (friction only dissipates). [`FrictionParams::torque_nm`] is a pure function
//! of the state and the other torques on the column, so it fits inside the plant's RK4 stages; the
//! one event, a rate crossing zero inside the window within a step, is resolved after the step by
//! [`FrictionParams::settle_rate_radps`] (the column stops there instead of reversing).

use serde::{Deserialize, Serialize};

/// Which friction law the column uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrictionModel {
    /// Smoothed Coulomb, `coulomb * tanh(rate / smoothing)`: never sticks, the wheel creeps.
    Smooth,
    /// Karnopp stick-slip: the column can stop and stay stopped below breakaway.
    StickSlip,
}

impl Default for FrictionModel {
    /// The default plant fidelity's ([`crate::fidelity::PlantFidelity`]).
    fn default() -> Self {
        crate::fidelity::PlantFidelity::default().friction_model()
    }
}

/// Parameters of the column friction, at the column.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionParams {
    /// Which law.
    pub model: FrictionModel,
    /// Sliding (Coulomb) friction of column and rack. Service data: column rotating torque
    /// <= 1.25 Nm, pinion 0.6-1.3 Nm.
    pub coulomb_nm: f64,
    /// Breakaway (static) friction, the most the column holds before it slips; stick-slip only.
    /// 1.2 times the sliding level: within the 10-50 % excess friction-modelling texts give,
    /// and under the 1.25 Nm service limit on column rotating torque. Not measured.
    pub breakaway_nm: f64,
    /// Stribeck rate: sliding friction falls from breakaway to the Coulomb level as
    /// `exp(-(rate / stribeck)^2)` (the LuGre steady-state curve); stick-slip only.
    pub stribeck_radps: f64,
    /// Column rate below which the column may stick (Karnopp window); stick-slip only. Wider than
    /// the rate change of one 1 ms step under any torque the friction can hold
    /// (2 breakaway / column inertia * 1 ms = 0.015 rad/s), so a column slowing to a stop is
    /// always caught.
    pub stick_window_radps: f64,
    /// Time constant with which a stuck column's rate is brought to zero; stick-slip only. Slow
    /// enough for RK4 at 1 ms (rate 200 1/s), fast enough that the drift in the window is
    /// below 1e-4 rad.
    pub stick_relaxation_s: f64,
    /// Rate over which the Coulomb friction is smoothed (tanh); smooth model only.
    pub smoothing_radps: f64,
}

impl Default for FrictionParams {
    fn default() -> Self {
        FrictionParams {
            model: FrictionModel::default(),
            coulomb_nm: 1.0,
            breakaway_nm: 1.2,
            stribeck_radps: 0.1,
            stick_window_radps: 0.02,
            stick_relaxation_s: 0.005,
            smoothing_radps: 0.02,
        }
    }
}

impl FrictionParams {
    /// Karnopp stick-slip with the default levels.
    pub fn stick_slip() -> Self {
        FrictionParams {
            model: FrictionModel::StickSlip,
            ..FrictionParams::default()
        }
    }

    /// Friction torque on the column, positive opposing a positive rate (the column sees
    /// `-friction`).
    ///
    /// `rate_radps` is the column rate, `other_torque_nm` the sum of every other torque on the
    /// column (torsion bar, assist, damping, road), `inertia_kg_m2` the column inertia.
    pub fn torque_nm(&self, rate_radps: f64, other_torque_nm: f64, inertia_kg_m2: f64) -> f64 {
        match self.model {
            FrictionModel::Smooth => {
                // tanh is exactly +-1 in f64 beyond |x| = 19.1; skip the call there.
                let x = rate_radps / self.smoothing_radps;
                self.coulomb_nm * if x.abs() > 20.0 { x.signum() } else { x.tanh() }
            }
            FrictionModel::StickSlip => {
                if rate_radps.abs() >= self.stick_window_radps {
                    // Stribeck: from breakaway at rest down to the Coulomb level with speed.
                    let x = rate_radps / self.stribeck_radps;
                    let excess = if x.abs() > 6.0 { 0.0 } else { (-x * x).exp() };
                    return (self.coulomb_nm + (self.breakaway_nm - self.coulomb_nm) * excess)
                        * rate_radps.signum();
                }
                // Stuck: the friction that makes the rate decay as -rate / relaxation ...
                let hold = other_torque_nm + inertia_kg_m2 * rate_radps / self.stick_relaxation_s;
                // ... but never pushing the column along: where the other torques already slow
                // it faster than that, friction lets them.
                let hold = if hold * rate_radps < 0.0 { 0.0 } else { hold };
                hold.clamp(-self.breakaway_nm, self.breakaway_nm)
            }
        }
    }

    /// The column rate at the end of a step that began at `rate_before_radps` and ended at
    /// `rate_after_radps`: in stick-slip, a rate that crossed zero inside the stick window has
    /// stopped (zero); otherwise unchanged. Only removes kinetic energy.
    pub fn settle_rate_radps(&self, rate_before_radps: f64, rate_after_radps: f64) -> f64 {
        let crossed = rate_before_radps * rate_after_radps < 0.0;
        if self.model == FrictionModel::StickSlip
            && crossed
            && rate_after_radps.abs() < self.stick_window_radps
        {
            0.0
        } else {
            rate_after_radps
        }
    }
}
