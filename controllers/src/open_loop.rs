use slung_plant::{Input, State};

use crate::{ControlError, Controller};

/// One piece of an open-loop schedule: `input` from `start` until the next piece begins.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScheduleSegment {
    /// Start time, s.
    pub start: f64,
    /// The input held from `start` on.
    pub input: Input,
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
            .any(|s| !s.start.is_finite() || !s.input.is_finite())
        {
            return Err("an open-loop schedule has a non-finite time or input".into());
        }
        segments.sort_by(|a, b| a.start.total_cmp(&b.start));
        Ok(Self { segments })
    }

    /// The same input for all time.
    pub fn constant(input: Input) -> Self {
        Self {
            segments: vec![ScheduleSegment { start: 0.0, input }],
        }
    }

    /// The segments, sorted.
    pub fn segments(&self) -> &[ScheduleSegment] {
        &self.segments
    }

    /// The input in force at time `t`.
    pub fn at(&self, t: f64) -> Input {
        // Tolerate round-off in t: a step starting 1e-9 s before a boundary is on it.
        let idx = self
            .segments
            .partition_point(|s| s.start <= t + 1e-9)
            .saturating_sub(1);
        self.segments[idx].input
    }
}

impl Controller for OpenLoopSchedule {
    fn name(&self) -> &str {
        "open-loop"
    }

    fn step(&mut self, measured: &State, _dt: f64) -> Result<Input, ControlError> {
        Ok(self.at(measured.t))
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
                input: input(2.0),
            },
            ScheduleSegment {
                start: 0.0,
                input: input(1.0),
            },
        ])
        .unwrap();
        assert_eq!(s.at(0.0).f, 1.0);
        assert_eq!(s.at(0.999).f, 1.0);
        assert_eq!(s.at(1.0 - 1e-12).f, 2.0);
        assert_eq!(s.at(5.0).f, 2.0);
    }
}
