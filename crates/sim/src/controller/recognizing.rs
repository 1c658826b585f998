//! The whole system of the paper on the ECU: the online style recognizer watches the same
//! sensors as the feel controller and, once it has recognized the driver (one-shot Flag) or
//! whenever its continuous decision changes, switches the controller's feel map. The map change
//! blends over the calibration's blend time, never in one step.

use crate::controller::personalized::{feel_signals, PersonalizedController, CONTROL_PERIOD_S};
use crate::controller::{EcuOutput, EcuSensors, EpsController};
use steerfeel_core::recognizer::{
    update, RecognizerConfig, RecognizerConfigError, RecognizerInput, RecognizerOutput,
    RecognizerState,
};
use steerfeel_core::Style;

/// A style switch the recognizer caused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StyleSwitch {
    /// When, s since the start.
    pub time_s: f64,
    /// The style switched to.
    pub style: Style,
}

/// The personalized controller with the online recognizer choosing its style.
#[derive(Debug, Clone)]
pub struct RecognizingController {
    controller: PersonalizedController,
    config: RecognizerConfig,
    state: RecognizerState,
    time_s: f64,
    last: Option<RecognizerOutput>,
    switches: Vec<StyleSwitch>,
}

impl RecognizingController {
    /// `controller` starts on its own style (the default before any event is recognized);
    /// `config` is the trained recognizer, validated here.
    pub fn new(
        controller: PersonalizedController,
        config: RecognizerConfig,
    ) -> Result<Self, RecognizerConfigError> {
        config.validate()?;
        Ok(Self {
            controller,
            config,
            state: RecognizerState::new(),
            time_s: 0.0,
            last: None,
            switches: Vec::new(),
        })
    }

    /// The recognizer's last output (`None` before the first step).
    pub fn recognizer_output(&self) -> Option<&RecognizerOutput> {
        self.last.as_ref()
    }

    /// The style the feel controller is asked for now.
    pub fn style(&self) -> Style {
        self.controller.style()
    }

    /// Every style switch so far, in order.
    pub fn switches(&self) -> &[StyleSwitch] {
        &self.switches
    }

    /// The wrapped feel controller.
    pub fn controller(&self) -> &PersonalizedController {
        &self.controller
    }
}

impl EpsController for RecognizingController {
    fn name(&self) -> &str {
        "personalized-recognizing"
    }

    fn target_feel(&self) -> Option<(&steerfeel_core::Calibration, steerfeel_core::Style)> {
        self.controller.target_feel()
    }

    fn step(&mut self, sensors: &EcuSensors) -> EcuOutput {
        let rec = update(
            &self.config,
            &mut self.state,
            &RecognizerInput {
                time_s: self.time_s,
                speed_mps: sensors.speed_mps,
                steering_wheel_angle_rad: sensors.steering_wheel_angle_rad,
                steering_wheel_rate_radps: sensors.steering_wheel_rate_radps,
                torsion_bar_torque_nm: sensors.torsion_bar_torque_nm,
                lateral_accel_mps2: sensors.lateral_accel_mps2,
                yaw_rate_radps: sensors.yaw_rate_radps,
            },
        );
        if let Some(style) = rec.style {
            if style != self.controller.style() {
                self.controller.set_style(style);
                self.switches.push(StyleSwitch {
                    time_s: self.time_s,
                    style,
                });
            }
        }
        self.last = Some(rec);
        self.time_s += CONTROL_PERIOD_S;
        let out = self.controller.core_step(sensors);
        EcuOutput {
            assist_torque_nm: out.assist_torque_nm,
            signals: feel_signals(&out),
        }
    }
}
