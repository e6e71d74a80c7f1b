//! The vehicle events of a run (issue 11 item 4, DESIGN §7): the runtime's threshold detector
//! ([`vdyn_runtime::events`], twin of the C `vdyn_events_update`) fed at each accepted state
//! with what the output stage computed there (roll, sideslip and speed of the CoG point,
//! each tyre's `Fz` and whether its contact found a road, the chassis' Cardan β); which
//! events stop a run ([`StopOn`], `vdyn sim … --stop-on`); their report ([`EventReport`]).

use serde::Serialize;

use vdyn_formulation::events::{
    Event, EventDetector, EventKind, VehicleSample, EVENT_CARDAN_SINGULARITY, EVENT_ROLLOVER,
};
use vdyn_formulation::model::{ForceKind, Model};
use vdyn_formulation::outputs::{Motion, OutputStage};
use vdyn_formulation::vehicle::Vehicle;

/// The events that end a run (bits of `EVENT_*`). The Cardan singularity always does: past
/// it the chassis' angles cannot go on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StopOn(u32);

impl Default for StopOn {
    /// Rollover (and the singularity).
    fn default() -> Self {
        StopOn(EVENT_ROLLOVER | EVENT_CARDAN_SINGULARITY)
    }
}

impl StopOn {
    /// Only the singularity.
    pub fn none() -> StopOn {
        StopOn(EVENT_CARDAN_SINGULARITY)
    }

    /// `none`, or a comma-separated list of event names (`rollover,spin_out`).
    pub fn parse(text: &str) -> Result<StopOn, String> {
        let mut bits = EVENT_CARDAN_SINGULARITY;
        if text.trim() == "none" {
            return Ok(StopOn(bits));
        }
        for name in text.split(',').map(str::trim) {
            let kind = EventKind::from_name(name).ok_or_else(|| {
                let names: Vec<&str> = EventKind::ALL.iter().map(|k| k.name()).collect();
                format!(
                    "unknown event `{name}` (events: {}; or `none`)",
                    names.join(", ")
                )
            })?;
            bits |= kind.flag();
        }
        Ok(StopOn(bits))
    }

    pub fn stops_on(self, kind: EventKind) -> bool {
        self.0 & kind.flag() != 0
    }
}

/// An event as the CLI and the metrics JSON report it: `kind` (`wheel_lift`, `rollover`,
/// `spin_out`, `off_road`, `cardan_singularity`), the tyre element's name for per-tyre kinds,
/// start and end (null: still going at the end of the run), and the signed value that crossed
/// the threshold (rad: roll for a rollover by angle, sideslip for a spin-out, β for the
/// singularity).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EventReport {
    pub kind: &'static str,
    pub element: Option<String>,
    pub t_start: f64,
    pub t_end: Option<f64>,
    pub value: Option<f64>,
}

impl EventReport {
    /// One line for the CLI summary.
    pub fn line(&self) -> String {
        let mut s = format!("event {}", self.kind);
        if let Some(e) = &self.element {
            s.push_str(&format!(" of `{e}`"));
        }
        s.push_str(&format!(" at t = {:.3} s", self.t_start));
        if let Some(v) = self.value {
            s.push_str(&format!(" ({:.1} deg)", v.to_degrees()));
        }
        match self.t_end {
            Some(t) => s.push_str(&format!(", until {t:.3} s")),
            None => s.push_str(", until the end"),
        }
        s
    }
}

/// The event that ended a run early.
#[derive(Debug, Clone, PartialEq)]
pub struct EventStop {
    pub kind: EventKind,
    pub t: f64,
    /// What crossed its threshold, for the stop reason.
    pub detail: String,
}

impl EventStop {
    /// The run's stop reason: `rollover at t = 5.390 s (roll 45.1 deg)`.
    pub fn reason(&self) -> String {
        format!(
            "{} at t = {:.3} s ({})",
            self.kind.name(),
            self.t,
            self.detail
        )
    }
}

/// The detector on one vehicle of a model.
#[derive(Debug, Clone)]
pub struct EventMonitor {
    detector: EventDetector,
    /// The tyre elements' names, in the detector's order (the vehicle's tyres).
    names: Vec<String>,
    /// The chassis coordinate β (the middle Cardan angle).
    beta: usize,
    fz: Vec<f64>,
    off_road: Vec<bool>,
}

impl EventMonitor {
    pub fn new(model: &Model, vehicle: &Vehicle) -> EventMonitor {
        let sides: Vec<_> = vehicle
            .tyres
            .iter()
            .map(|&f| match &model.forces[f].kind {
                ForceKind::Tyre(t) => t.side,
                _ => unreachable!("Vehicle::tyres are tyre elements"),
            })
            .collect();
        let n = vehicle.tyres.len();
        EventMonitor {
            detector: EventDetector::new(model.events, &sides),
            names: vehicle
                .tyres
                .iter()
                .map(|&f| model.forces[f].name.clone())
                .collect(),
            beta: vehicle.chassis_coordinates[4],
            fz: vec![0.0; n],
            off_road: vec![false; n],
        }
    }

    /// Feeds the state `stage` last evaluated (with `motion` its CoG motion) to the detector;
    /// the flags that hold there (`EVENT_*`).
    pub fn observe(&mut self, stage: &OutputStage, motion: &Motion) -> u32 {
        let data = stage.data();
        // `Data::tyres` is in force order, as `Vehicle::tyres`.
        for (k, slot) in data.tyres.iter().enumerate().take(self.fz.len()) {
            self.fz[k] = slot.output.fz;
            self.off_road[k] = slot.output.off_road;
        }
        let v = motion.velocity;
        let sample = VehicleSample {
            t: data.t,
            roll: motion.angles.x,
            sideslip: v.y.atan2(v.x),
            speed: v.x.hypot(v.y),
            cardan_beta: stage.q()[self.beta],
        };
        self.detector.update(&sample, &self.fz, &self.off_road)
    }

    /// The first event kind in `flags` that `stop_on` stops on (the singularity first), with
    /// what crossed its threshold.
    pub fn stop(&self, flags: u32, stop_on: StopOn, t: f64) -> Option<EventStop> {
        let kind = [
            EventKind::CardanSingularity,
            EventKind::Rollover,
            EventKind::SpinOut,
            EventKind::WheelLift,
            EventKind::OffRoad,
        ]
        .into_iter()
        .find(|&k| flags & k.flag() != 0 && stop_on.stops_on(k))?;
        // The open event of that kind (the latest one started).
        let event = self
            .detector
            .events()
            .iter()
            .rev()
            .find(|e| e.kind == kind && e.t_end.is_none())?;
        let detail = match kind {
            EventKind::CardanSingularity => format!(
                "chassis beta {:.1} deg, near the 90 deg singularity of its x-y-z Cardan angles",
                event.value.to_degrees()
            ),
            EventKind::Rollover if event.value.abs() > self.detector.limits().rollover_angle => {
                format!("roll {:.1} deg", event.value.to_degrees())
            }
            EventKind::Rollover => format!(
                "every tyre of one side lifted, roll {:.1} deg",
                event.value.to_degrees()
            ),
            EventKind::SpinOut => format!("sideslip {:.1} deg", event.value.to_degrees()),
            EventKind::WheelLift => {
                format!("`{}` lifted since {:.3} s", self.name(event), event.t_start)
            }
            EventKind::OffRoad => format!("`{}` off the road", self.name(event)),
        };
        Some(EventStop { kind, t, detail })
    }

    fn name(&self, e: &Event) -> &str {
        e.tyre.map_or("", |k| self.names[k].as_str())
    }

    /// Every event so far.
    pub fn reports(&self) -> Vec<EventReport> {
        self.detector
            .events()
            .iter()
            .map(|e| EventReport {
                kind: e.kind.name(),
                element: e.tyre.map(|k| self.names[k].clone()),
                t_start: e.t_start,
                t_end: e.t_end,
                value: match e.kind {
                    EventKind::Rollover | EventKind::SpinOut | EventKind::CardanSingularity => {
                        Some(e.value)
                    }
                    EventKind::WheelLift | EventKind::OffRoad => None,
                },
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stop_on_parses_lists_and_none_and_always_keeps_the_singularity() {
        let s = StopOn::parse("rollover,spin_out").unwrap();
        assert!(s.stops_on(EventKind::Rollover) && s.stops_on(EventKind::SpinOut));
        assert!(!s.stops_on(EventKind::WheelLift) && !s.stops_on(EventKind::OffRoad));
        assert!(s.stops_on(EventKind::CardanSingularity));
        let none = StopOn::parse("none").unwrap();
        assert_eq!(none, StopOn::none());
        assert!(!none.stops_on(EventKind::Rollover));
        assert!(none.stops_on(EventKind::CardanSingularity));
        assert!(StopOn::default().stops_on(EventKind::Rollover));
        assert!(!StopOn::default().stops_on(EventKind::SpinOut));
        let e = StopOn::parse("rollover,flip").unwrap_err();
        assert!(e.contains("unknown event `flip`"), "{e}");
    }
}
