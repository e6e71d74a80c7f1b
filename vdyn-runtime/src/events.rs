//! Vehicle events (issue 11 item 4, DESIGN §7): wheel lift, rollover, spin-out, a tyre off the
//! road, and the Cardan singularity of the chassis free joint, detected from the values the
//! output stage computes at each accepted state (roll, sideslip, speed, the chassis β, the
//! tyre loads and whether each tyre's contact found a road). One plain threshold algorithm,
//! [`EventDetector::update`]; its C twin is `c/vdyn_events.c` (`vdyn_events_update`, the same
//! tests in the same order, the same flag bits).
//!
//! | event | condition | ends |
//! |---|---|---|
//! | wheel lift (per tyre) | `Fz ≤ 0` on the road for more than [`EventLimits::wheel_lift_time`]; starts where `Fz` first was 0 | first sample with `Fz > 0` (landing) |
//! | rollover | `|roll| > rollover_angle`, or every tyre of one side lifted (confirmed) | both conditions clear |
//! | spin-out | `|sideslip| > spin_out_angle` at a ground speed above [`EventLimits::spin_out_min_speed`] | the condition clears |
//! | off road (per tyre) | the contact found no road under the tyre (off a mesh, outside a CRG's extent) | back on the road |
//! | Cardan singularity | `|β| > cardan_limit` (β the middle angle of the chassis' x-y-z Cardan angles: `G(θ)` of seed eq. 27 loses rank at `cos β = 0`) | a hard stop: never continued |
//!
//! No hysteresis besides the lift's persistence: a threshold is crossed or not at each sample.
//! Allocation-free in [`EventDetector::update`] except for the event log, which grows by one
//! entry per event (the maneuver loop's, not the Newton step's).

use crate::tyre_force::TyreSide;

/// Any tyre lifted (its lift lasted longer than the persistence time).
pub const EVENT_WHEEL_LIFT: u32 = 1 << 0;
/// Roll beyond the limit, or every tyre of one side lifted.
pub const EVENT_ROLLOVER: u32 = 1 << 1;
/// Sideslip beyond the limit at speed.
pub const EVENT_SPIN_OUT: u32 = 1 << 2;
/// Some tyre's contact found no road.
pub const EVENT_OFF_ROAD: u32 = 1 << 3;
/// The chassis' Cardan β is near ±90° (the free joint's rate matrix becomes singular).
pub const EVENT_CARDAN_SINGULARITY: u32 = 1 << 4;

/// At most this many tyres per detector (the C twin's fixed arrays, and the bits of the
/// per-tyre masks).
pub const MAX_TYRES: usize = 32;

/// The thresholds (SI: radians, seconds, m/s). `repr(C)`: the layout of the C twin's
/// `vdyn_event_limits`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C)]
pub struct EventLimits {
    /// |roll| beyond this is a rollover (model key `events.rollover_angle_deg`, default 45°).
    pub rollover_angle: f64,
    /// |sideslip| beyond this is a spin-out (`events.spin_out_angle_deg`, default 30°).
    pub spin_out_angle: f64,
    /// Below this ground speed of the CoG point the sideslip is not looked at (at standstill
    /// `atan2(vy, vx)` is noise), m/s.
    pub spin_out_min_speed: f64,
    /// A tyre whose `Fz` stays 0 longer than this has lifted (`events.wheel_lift_time`,
    /// default 0.05 s); shorter losses of contact (bounces) are no events.
    pub wheel_lift_time: f64,
    /// |β| of the chassis Cardan angles beyond this stops the run (fixed: 85°, where
    /// `1/cos β` ≈ 11.5; the Newton step still converges there, it fails near 90°).
    pub cardan_limit: f64,
}

impl Default for EventLimits {
    fn default() -> Self {
        EventLimits {
            rollover_angle: 45f64.to_radians(),
            spin_out_angle: 30f64.to_radians(),
            spin_out_min_speed: 2.0,
            wheel_lift_time: 0.05,
            cardan_limit: CARDAN_LIMIT_DEG.to_radians(),
        }
    }
}

/// [`EventLimits::cardan_limit`] in degrees.
pub const CARDAN_LIMIT_DEG: f64 = 85.0;

/// Slack on the lift's persistence comparison, s: `t` is `n · dt` rounded, so "held for
/// 50 steps of 1 ms" must not depend on the last bit of `t − t_start`.
const TIME_SLACK: f64 = 1e-9;

/// The kinds of event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum EventKind {
    WheelLift,
    Rollover,
    SpinOut,
    OffRoad,
    CardanSingularity,
}

impl EventKind {
    pub const ALL: [EventKind; 5] = [
        EventKind::WheelLift,
        EventKind::Rollover,
        EventKind::SpinOut,
        EventKind::OffRoad,
        EventKind::CardanSingularity,
    ];

    /// The name in the CLI, the metrics JSON and `--stop-on`.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::WheelLift => "wheel_lift",
            EventKind::Rollover => "rollover",
            EventKind::SpinOut => "spin_out",
            EventKind::OffRoad => "off_road",
            EventKind::CardanSingularity => "cardan_singularity",
        }
    }

    /// The flag bit of the kind.
    pub fn flag(self) -> u32 {
        match self {
            EventKind::WheelLift => EVENT_WHEEL_LIFT,
            EventKind::Rollover => EVENT_ROLLOVER,
            EventKind::SpinOut => EVENT_SPIN_OUT,
            EventKind::OffRoad => EVENT_OFF_ROAD,
            EventKind::CardanSingularity => EVENT_CARDAN_SINGULARITY,
        }
    }

    pub fn from_name(name: &str) -> Option<EventKind> {
        EventKind::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// One event: its kind, the tyre (index into the detector's tyres) for per-tyre kinds, when
/// it started and ended (`None`: still going when the run ended), and the signed value at
/// the start (rad: roll for a rollover, sideslip for a spin-out, β for the singularity; 0
/// for the per-tyre kinds).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event {
    pub kind: EventKind,
    pub tyre: Option<usize>,
    pub t_start: f64,
    pub t_end: Option<f64>,
    pub value: f64,
}

/// What the detector is given at one accepted state besides the tyres.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VehicleSample {
    pub t: f64,
    /// ISO 8855 roll of the chassis, rad.
    pub roll: f64,
    /// Sideslip `atan2(vy, vx)` of the CoG point, rad.
    pub sideslip: f64,
    /// Ground speed `√(vx² + vy²)` of the CoG point, m/s.
    pub speed: f64,
    /// β, the middle Cardan angle of the chassis free joint, rad.
    pub cardan_beta: f64,
}

/// The detector's state: per tyre the start of its current loss of load, which tyres have
/// lifted and which are off the road; the flags of the last update; the event log.
#[derive(Debug, Clone)]
pub struct EventDetector {
    limits: EventLimits,
    sides: Vec<TyreSide>,
    /// Per tyre: the time its `Fz` became 0 (on the road), while it stays 0.
    unloaded_since: Vec<Option<f64>>,
    /// Per tyre bits: lifted (confirmed), off the road.
    lifted: u32,
    off_road: u32,
    flags: u32,
    /// Index into `events` of each open event: per tyre for wheel lift and off road, one for
    /// the others.
    open_lift: Vec<Option<usize>>,
    open_off_road: Vec<Option<usize>>,
    open_vehicle: [Option<usize>; 3],
    events: Vec<Event>,
}

impl EventDetector {
    /// A detector for tyres on the sides `sides` (the vehicle's tyre elements in force order).
    /// At most [`MAX_TYRES`] tyres; the rest are ignored.
    pub fn new(limits: EventLimits, sides: &[TyreSide]) -> EventDetector {
        let n = sides.len().min(MAX_TYRES);
        EventDetector {
            limits,
            sides: sides[..n].to_vec(),
            unloaded_since: vec![None; n],
            lifted: 0,
            off_road: 0,
            flags: 0,
            open_lift: vec![None; n],
            open_off_road: vec![None; n],
            open_vehicle: [None; 3],
            events: Vec::new(),
        }
    }

    pub fn limits(&self) -> &EventLimits {
        &self.limits
    }

    /// The flags of the last update (`EVENT_*` bits).
    pub fn flags(&self) -> u32 {
        self.flags
    }

    /// Bit `k`: tyre `k` has lifted.
    pub fn lifted(&self) -> u32 {
        self.lifted
    }

    /// Bit `k`: tyre `k` is off the road.
    pub fn off_road(&self) -> u32 {
        self.off_road
    }

    /// Every event so far, in the order they started.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// One accepted state: `fz[k]` the normal load of tyre `k` (N), `off_road[k]` whether its
    /// contact found no road. Returns the flags (`EVENT_*`) that hold now; events that start
    /// here are appended to [`EventDetector::events`], events that end here get their end.
    pub fn update(&mut self, s: &VehicleSample, fz: &[f64], off_road: &[bool]) -> u32 {
        let l = self.limits;
        let n = self.sides.len();
        let mut lifted = 0u32;
        let mut off = 0u32;
        for k in 0..n {
            let bit = 1u32 << k;
            let is_off = off_road.get(k).copied().unwrap_or(false);
            let load = fz.get(k).copied().unwrap_or(0.0);
            if is_off {
                // Off the road the load is 0 because there is no road: not a lift.
                off |= bit;
                self.unloaded_since[k] = None;
            } else if load > 0.0 {
                self.unloaded_since[k] = None;
            } else {
                let since = *self.unloaded_since[k].get_or_insert(s.t);
                let was_lifted = self.lifted & bit != 0;
                if was_lifted || s.t - since > l.wheel_lift_time + TIME_SLACK {
                    lifted |= bit;
                }
            }
        }
        // Rollover by a whole side in the air: every tyre of a side (with tyres) lifted.
        let side_lifted = |side: TyreSide| {
            let mask = (0..n)
                .filter(|&k| self.sides[k] == side)
                .fold(0u32, |m, k| m | (1 << k));
            mask != 0 && lifted & mask == mask
        };
        let rollover = s.roll.abs() > l.rollover_angle
            || side_lifted(TyreSide::Left)
            || side_lifted(TyreSide::Right);
        let spin_out = s.speed > l.spin_out_min_speed && s.sideslip.abs() > l.spin_out_angle;
        let singular = s.cardan_beta.abs() > l.cardan_limit;

        let mut flags = 0u32;
        if lifted != 0 {
            flags |= EVENT_WHEEL_LIFT;
        }
        if rollover {
            flags |= EVENT_ROLLOVER;
        }
        if spin_out {
            flags |= EVENT_SPIN_OUT;
        }
        if off != 0 {
            flags |= EVENT_OFF_ROAD;
        }
        if singular {
            flags |= EVENT_CARDAN_SINGULARITY;
        }

        // The log: per-tyre events, then the vehicle's.
        for k in 0..n {
            let bit = 1u32 << k;
            let start = self.unloaded_since[k].unwrap_or(s.t);
            Self::track(
                &mut self.events,
                &mut self.open_lift[k],
                lifted & bit != 0,
                EventKind::WheelLift,
                Some(k),
                start,
                s.t,
                0.0,
            );
            Self::track(
                &mut self.events,
                &mut self.open_off_road[k],
                off & bit != 0,
                EventKind::OffRoad,
                Some(k),
                s.t,
                s.t,
                0.0,
            );
        }
        for (slot, (on, kind, value)) in [
            (rollover, EventKind::Rollover, s.roll),
            (spin_out, EventKind::SpinOut, s.sideslip),
            (singular, EventKind::CardanSingularity, s.cardan_beta),
        ]
        .into_iter()
        .enumerate()
        {
            Self::track(
                &mut self.events,
                &mut self.open_vehicle[slot],
                on,
                kind,
                None,
                s.t,
                s.t,
                value,
            );
        }
        self.lifted = lifted;
        self.off_road = off;
        self.flags = flags;
        flags
    }

    /// Opens an event when `on` and none is open, closes the open one at `t` when not.
    #[allow(clippy::too_many_arguments)]
    fn track(
        events: &mut Vec<Event>,
        open: &mut Option<usize>,
        on: bool,
        kind: EventKind,
        tyre: Option<usize>,
        t_start: f64,
        t: f64,
        value: f64,
    ) {
        match (on, *open) {
            (true, None) => {
                *open = Some(events.len());
                events.push(Event {
                    kind,
                    tyre,
                    t_start,
                    t_end: None,
                    value,
                });
            }
            (false, Some(i)) => {
                events[i].t_end = Some(t);
                *open = None;
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use TyreSide::{Left, Right};

    const DT: f64 = 1e-3;

    fn sample(n: usize) -> VehicleSample {
        VehicleSample {
            t: n as f64 * DT,
            speed: 20.0,
            ..VehicleSample::default()
        }
    }

    /// Runs `steps` samples of 1 ms with `fz(n)` for the tyres; the flags of each.
    fn run(
        d: &mut EventDetector,
        steps: std::ops::Range<usize>,
        fz: impl Fn(usize) -> Vec<f64>,
    ) -> Vec<u32> {
        steps
            .map(|n| {
                let f = fz(n);
                d.update(&sample(n), &f, &vec![false; f.len()])
            })
            .collect()
    }

    #[test]
    fn a_wheel_lifts_after_50_ms_at_zero_load_and_lands_again() {
        // (A second tyre on each side: one lifted tyre is not a whole side in the air.)
        let mut d = EventDetector::new(EventLimits::default(), &[Left, Left, Right, Right]);
        // Tyre 0 unloaded from step 100 (t = 0.1 s) to step 299, loaded again at 300.
        let flags = run(&mut d, 0..400, |n| {
            let f = if (100..300).contains(&n) { 0.0 } else { 3000.0 };
            vec![f, 3000.0, 3000.0, 3000.0]
        });
        // 50 ms of zero load is not yet a lift: t − 0.1 = 0.05 at step 150 (not more).
        assert_eq!(flags[150] & EVENT_WHEEL_LIFT, 0);
        assert_eq!(flags[151] & EVENT_WHEEL_LIFT, EVENT_WHEEL_LIFT);
        assert_eq!(flags[299], EVENT_WHEEL_LIFT);
        assert_eq!(flags[300], 0);
        let e = d.events();
        assert_eq!(e.len(), 1, "{e:?}");
        assert_eq!(e[0].kind, EventKind::WheelLift);
        assert_eq!(e[0].tyre, Some(0));
        assert!((e[0].t_start - 0.1).abs() < 1e-12, "{:?}", e[0]);
        assert!((e[0].t_end.unwrap() - 0.3).abs() < 1e-12, "{:?}", e[0]);
    }

    #[test]
    fn a_bounce_shorter_than_50_ms_is_no_event() {
        let mut d = EventDetector::new(EventLimits::default(), &[Left]);
        let flags = run(&mut d, 0..300, |n| {
            vec![if (100..150).contains(&n) || (160..200).contains(&n) {
                0.0
            } else {
                1.0
            }]
        });
        assert!(flags.iter().all(|&f| f == 0));
        assert!(d.events().is_empty());
    }

    #[test]
    fn the_persistence_time_is_the_models() {
        let limits = EventLimits {
            wheel_lift_time: 0.01,
            ..EventLimits::default()
        };
        let mut d = EventDetector::new(limits, &[Left, Left]);
        let flags = run(&mut d, 0..100, |n| {
            vec![if n >= 20 { 0.0 } else { 1.0 }, 1.0]
        });
        assert_eq!(flags[30], 0);
        assert_eq!(flags[31], EVENT_WHEEL_LIFT);
        // A tyre alone on its side lifted is a whole side in the air: a rollover too.
        let mut d = EventDetector::new(limits, &[Left, Right]);
        let flags = run(&mut d, 0..100, |n| {
            vec![if n >= 20 { 0.0 } else { 1.0 }, 1.0]
        });
        assert_eq!(flags[31], EVENT_WHEEL_LIFT | EVENT_ROLLOVER);
    }

    #[test]
    fn one_side_lifted_is_a_rollover_and_its_landing_ends_it() {
        // Two left tyres, two right; one left tyre unloaded at 0.1 s, the other at 0.12 s.
        let mut d = EventDetector::new(EventLimits::default(), &[Left, Right, Left, Right]);
        let flags = run(&mut d, 0..400, |n| {
            let first = if (100..350).contains(&n) { 0.0 } else { 1e3 };
            let second = if (120..300).contains(&n) { 0.0 } else { 1e3 };
            vec![first, 1e3, second, 1e3]
        });
        // One left tyre lifted (0.151 s): a wheel lift, no rollover.
        assert_eq!(flags[160], EVENT_WHEEL_LIFT);
        // Both (the second from 0.171 s): rollover, until the second lands at 0.3 s.
        assert_eq!(flags[171], EVENT_WHEEL_LIFT | EVENT_ROLLOVER);
        assert_eq!(flags[299], EVENT_WHEEL_LIFT | EVENT_ROLLOVER);
        assert_eq!(flags[300], EVENT_WHEEL_LIFT);
        // All landed by the end (the first tyre at 0.35 s).
        assert_eq!(d.lifted(), 0);
        let kinds: Vec<_> = d.events().iter().map(|e| (e.kind, e.tyre)).collect();
        assert_eq!(
            kinds,
            [
                (EventKind::WheelLift, Some(0)),
                (EventKind::WheelLift, Some(2)),
                (EventKind::Rollover, None),
            ]
        );
        let rollover = d.events()[2];
        assert!((rollover.t_start - 0.171).abs() < 1e-12, "{rollover:?}");
        assert!(
            (rollover.t_end.unwrap() - 0.3).abs() < 1e-12,
            "{rollover:?}"
        );
        // The lift of the second tyre started where its load went to 0.
        assert!((d.events()[1].t_start - 0.12).abs() < 1e-12);
    }

    #[test]
    fn rollover_by_roll_angle_beyond_the_limit_either_way() {
        for sign in [1.0, -1.0] {
            let mut d = EventDetector::new(EventLimits::default(), &[Left, Right]);
            let mut s = sample(1);
            s.roll = sign * 44.9f64.to_radians();
            assert_eq!(d.update(&s, &[1.0, 1.0], &[false, false]), 0);
            s.t += DT;
            s.roll = sign * 45.1f64.to_radians();
            assert_eq!(d.update(&s, &[1.0, 1.0], &[false, false]), EVENT_ROLLOVER);
            let e = d.events()[0];
            assert_eq!((e.kind, e.value), (EventKind::Rollover, s.roll));
        }
        let limits = EventLimits {
            rollover_angle: 30f64.to_radians(),
            ..EventLimits::default()
        };
        let mut d = EventDetector::new(limits, &[Left]);
        let mut s = sample(1);
        s.roll = 31f64.to_radians();
        assert_eq!(d.update(&s, &[1.0], &[false]), EVENT_ROLLOVER);
    }

    #[test]
    fn spin_out_beyond_30_deg_keeps_the_sign_of_the_sideslip() {
        for sign in [1.0, -1.0] {
            let mut d = EventDetector::new(EventLimits::default(), &[Left]);
            let mut s = sample(1);
            s.sideslip = sign * 29.9f64.to_radians();
            assert_eq!(d.update(&s, &[1.0], &[false]), 0);
            s.t += DT;
            s.sideslip = sign * 30.5f64.to_radians();
            assert_eq!(d.update(&s, &[1.0], &[false]), EVENT_SPIN_OUT);
            s.t += DT;
            s.sideslip = sign * 10f64.to_radians();
            assert_eq!(d.update(&s, &[1.0], &[false]), 0);
            let e = d.events()[0];
            assert_eq!(e.kind, EventKind::SpinOut);
            assert_eq!(e.value.signum(), sign);
            assert!((e.value - sign * 30.5f64.to_radians()).abs() < 1e-15);
            assert!((e.t_end.unwrap() - s.t).abs() < 1e-15);
        }
        // At standstill the sideslip is not looked at.
        let mut d = EventDetector::new(EventLimits::default(), &[Left]);
        let s = VehicleSample {
            sideslip: 1.5,
            speed: 0.5,
            ..VehicleSample::default()
        };
        assert_eq!(d.update(&s, &[1.0], &[false]), 0);
    }

    #[test]
    fn off_the_road_is_its_own_event_not_a_lift() {
        let mut d = EventDetector::new(EventLimits::default(), &[Left, Right]);
        let mut flags = Vec::new();
        for n in 0..300 {
            let off = (100..250).contains(&n);
            flags.push(d.update(
                &sample(n),
                &[if off { 0.0 } else { 1.0 }, 1.0],
                &[off, false],
            ));
        }
        assert_eq!(flags[100], EVENT_OFF_ROAD);
        assert_eq!(flags[249], EVENT_OFF_ROAD);
        assert_eq!(flags[250], 0);
        let e = d.events();
        assert_eq!(e.len(), 1);
        assert_eq!((e[0].kind, e[0].tyre), (EventKind::OffRoad, Some(0)));
        assert!((e[0].t_start - 0.1).abs() < 1e-12 && (e[0].t_end.unwrap() - 0.25).abs() < 1e-12);
    }

    #[test]
    fn the_cardan_singularity_is_flagged_before_90_deg() {
        let mut d = EventDetector::new(EventLimits::default(), &[Left]);
        let mut s = sample(1);
        s.cardan_beta = -84.9f64.to_radians();
        assert_eq!(d.update(&s, &[1.0], &[false]), 0);
        s.cardan_beta = -85.1f64.to_radians();
        assert_eq!(d.update(&s, &[1.0], &[false]), EVENT_CARDAN_SINGULARITY);
    }

    #[test]
    fn names_round_trip() {
        for k in EventKind::ALL {
            assert_eq!(EventKind::from_name(k.name()), Some(k));
        }
        assert_eq!(EventKind::from_name("roll"), None);
    }
}
