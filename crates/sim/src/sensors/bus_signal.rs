//! One chassis signal on the bus: sampled once per bus period, delivered after the transport
//! delay, held by the ECU until the next frame arrives.

use crate::sensors::config::ChassisSignalConfig;
use crate::sensors::quantize::quantize;
use rand_core::RngCore;
use std::collections::VecDeque;

/// A frame in flight: the step it reaches the ECU and the value it carries.
#[derive(Debug, Clone, Copy)]
struct Frame {
    arrival_step: u64,
    value: f64,
}

/// The running state of one bus signal.
#[derive(Debug, Clone)]
pub struct BusSignal {
    config: ChassisSignalConfig,
    in_flight: VecDeque<Frame>,
    held: Option<f64>,
}

impl BusSignal {
    /// Nothing sent yet.
    pub fn new(config: ChassisSignalConfig) -> BusSignal {
        BusSignal {
            config,
            in_flight: VecDeque::new(),
            held: None,
        }
    }

    /// What the ECU holds at 1 ms step `step` when the truth is `truth`: a frame is measured on
    /// every bus period (noise drawn from `rng`), frames arrive `latency_ms` later. Before the
    /// first frame arrives the ECU has the first frame's value (the bus was up before the run).
    pub fn read<R: RngCore + ?Sized>(&mut self, step: u64, truth: f64, rng: &mut R) -> f64 {
        if step.is_multiple_of(u64::from(self.config.bus_period_ms.max(1))) {
            let noise = if self.config.noise_rms > 0.0 {
                self.config.noise_rms * crate::driver::noise::standard_normal(rng)
            } else {
                0.0
            };
            let value = quantize(truth + self.config.bias + noise, self.config.resolution);
            self.in_flight.push_back(Frame {
                arrival_step: step + u64::from(self.config.latency_ms),
                value,
            });
            if self.held.is_none() {
                self.held = Some(value);
            }
        }
        while let Some(frame) = self.in_flight.front() {
            if frame.arrival_step > step {
                break;
            }
            self.held = Some(frame.value);
            self.in_flight.pop_front();
        }
        self.held.unwrap_or(truth)
    }
}

#[cfg(test)]
mod tests {
    use super::BusSignal;
    use crate::sensors::config::ChassisSignalConfig;
    use rand_chacha::ChaCha8Rng;
    use rand_core::SeedableRng;

    #[test]
    fn frames_are_held_and_arrive_after_the_delay() {
        let mut s = BusSignal::new(ChassisSignalConfig {
            resolution: 0.0,
            noise_rms: 0.0,
            bias: 0.5,
            bus_period_ms: 10,
            latency_ms: 3,
        });
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        // The truth is the step number: the ECU sees the frame of step 10 k from step 10 k + 3.
        let seen: Vec<f64> = (0..30).map(|k| s.read(k, k as f64, &mut rng)).collect();
        assert_eq!(seen[0], 0.5);
        assert_eq!(seen[12], 0.5);
        assert_eq!(seen[13], 10.5);
        assert_eq!(seen[22], 10.5);
        assert_eq!(seen[23], 20.5);
    }
}
