use slung_plant::{Input, SystemState};

use crate::{ControlError, Controller};

/// One piece of an open-loop schedule: `inputs` (one per vehicle, model order) from
/// `start` until the next piece begins.
#[derive(Clone, Debug, PartialEq)]
pub struct ScheduleSegment {
    /// Start time, s.
    pub start: f64,
    /// The inputs held from `start` on, one per vehicle.
    pub inputs: Vec<Input>,
}

/// A piecewise-constant input schedule (open loop). Before the first segment's start
/// the first input applies. The input of a control step is the one in force at the
/// step's start; the scenario loader requires segment starts on the control grid, so
/// this is exact.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenLoopSchedule {
    segments: Vec<ScheduleSegment>,
}

impl OpenLoopSchedule {
    /// A schedule from segments sorted by start time (at least one).
    pub fn new(mut segments: Vec<ScheduleSegment>) -> Result<Self, String> {
        if segments.is_empty() {
            return Err("an open-loop schedule needs at least one segment".into());
        }
        if segments
            .iter()
            .any(|s| !s.start.is_finite() || !s.inputs.iter().all(Input::is_finite))
        {
            return Err("an open-loop schedule has a non-finite time or input".into());
        }
        if segments
            .iter()
            .any(|s| s.inputs.len() != segments[0].inputs.len())
        {
            return Err(
                "the segments of an open-loop schedule hold different numbers of inputs".into(),
            );
        }
        segments.sort_by(|a, b| a.start.total_cmp(&b.start));
        Ok(Self { segments })
    }

    /// The same inputs (one per vehicle) for all time.
    pub fn constant(inputs: Vec<Input>) -> Self {
        Self {
            segments: vec![ScheduleSegment { start: 0.0, inputs }],
        }
    }

    /// The segments, sorted.
    pub fn segments(&self) -> &[ScheduleSegment] {
        &self.segments
    }

    /// The inputs in force at time `t`.
    pub fn at(&self, t: f64) -> &[Input] {
        // Tolerate round-off in t: a step starting 1e-9 s before a boundary is on it.
        let idx = self
            .segments
            .partition_point(|s| s.start <= t + 1e-9)
            .saturating_sub(1);
        &self.segments[idx].inputs
    }
}

impl Controller for OpenLoopSchedule {
    fn name(&self) -> &str {
        "open-loop"
    }

    fn step(
        &mut self,
        measured: &SystemState,
        _dt: f64,
        inputs: &mut [Input],
    ) -> Result<(), ControlError> {
        let held = self.at(measured.t());
        if held.len() != inputs.len() {
            return Err(ControlError::Failed {
                name: "open-loop".into(),
                t: measured.t(),
                problem: format!(
                    "the schedule holds {} inputs for {} vehicles",
                    held.len(),
                    inputs.len()
                ),
            });
        }
        inputs.copy_from_slice(held);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use slung_geometry::Vec3;

    fn input(f: f64) -> Input {
        Input {
            f,
            moment: Vec3::zeros(),
        }
    }

    #[test]
    fn holds_each_segment_from_its_start() {
        let s = OpenLoopSchedule::new(vec![
            ScheduleSegment {
                start: 1.0,
                inputs: vec![input(2.0)],
            },
            ScheduleSegment {
                start: 0.0,
                inputs: vec![input(1.0)],
            },
        ])
        .unwrap();
        assert_eq!(s.at(0.0)[0].f, 1.0);
        assert_eq!(s.at(0.999)[0].f, 1.0);
        assert_eq!(s.at(1.0 - 1e-12)[0].f, 2.0);
        assert_eq!(s.at(5.0)[0].f, 2.0);
    }
}
