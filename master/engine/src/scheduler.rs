//! The co-simulation algorithm: integer ticks, each unit stepping every k ticks, values passed
//! by Gauss–Seidel in a fixed order. Written against the small [`Unit`] trait, so that it is
//! tested with mock units and no shared library (`tests` below).
//!
//! # Time
//! Time is an integer count of ticks of `tick_ns` nanoseconds, never a sum of floats. The
//! instant of tick m is `t(m) = m · tick_ns / 1e9` computed from the integer product, so it is
//! the double nearest to the exact decimal instant, whatever m is.
//!
//! # One base step (end tick m = 1, 2, …, stop)
//! For each unit u in the order, if m is a multiple of u's period k_u (or m is the stop tick):
//! 1. u's inputs are set from the latest outputs of its sources (a source earlier in the
//!    order that also steps at m is already at t(m); any other source is at its last end);
//! 2. u steps from its last end t(m₀) to t(m): `doStep(t(m₀), t(m) − t(m₀))`.
//!
//! A unit whose period does not divide the stop tick takes a shorter last step that ends at
//! the stop time. After all units have stepped, the observer sees every unit at the end of
//! the base step.
//!
//! # Delays this implies (a loop plant → sensor → controller in this order, equal steps h)
//! - plant → sensor and sensor → controller: none. The sensor steps over [t, t+h] with the
//!   plant's outputs at t+h already set (it takes them as the truth at t+h); the controller
//!   steps with the measurements at t+h.
//! - controller → plant: one communication step in the schedule. The command the controller
//!   computes at the end of its step [t−h, t] (from the measurements at t) is set on the plant
//!   before the plant's step [t, t+h] and held over it. The command therefore reaches the plant at
//!   the instant of the measurements it comes from (zero latency plus a zero-order hold), and
//!   is computed one step before the plant step that uses it.
//!
//! # Initialisation
//! Every unit enters initialisation mode; then, in the order, each unit exits it and its
//! outputs are set on all the units they feed before the next unit exits. In the loop above
//! the sensor exits initialisation with the plant's state at t = 0, the controller with the
//! sensor's first sample, and the plant receives the controller's first command.

use std::fmt;

/// What a unit answered, when not OK.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Status::Warning => "fmi2Warning",
            Status::Discard => "fmi2Discard",
            Status::Error => "fmi2Error",
            Status::Fatal => "fmi2Fatal",
            Status::Pending => "fmi2Pending",
        })
    }
}

/// A failed call of one unit.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitError {
    /// The FMI function (`fmi2DoStep`, …).
    pub call: &'static str,
    pub status: Status,
    /// Anything the unit or the wrapper adds (an FMU's log is attached by the runner).
    pub detail: String,
}

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} answered {}", self.call, self.status)?;
        if !self.detail.is_empty() {
            write!(f, ": {}", self.detail)?;
        }
        Ok(())
    }
}

/// One co-simulation unit as the scheduler sees it (an FMU instance, or a mock in tests).
/// Booleans are passed as `bool`; value references are the unit's own.
pub trait Unit {
    fn name(&self) -> &str;
    /// `fmi2SetupExperiment(start, stop)` then `fmi2EnterInitializationMode`.
    fn enter_initialization(&mut self, start_s: f64, stop_s: f64) -> Result<(), UnitError>;
    fn exit_initialization(&mut self) -> Result<(), UnitError>;
    fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<(), UnitError>;
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), UnitError>;
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), UnitError>;
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), UnitError>;
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), UnitError>;
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), UnitError>;
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), UnitError>;
    fn terminate(&mut self) -> Result<(), UnitError>;
}

/// Values of one type passed from a source to a destination: `src_vrs[i]` → `dst_vrs[i]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Transfer<T> {
    pub src_vrs: Vec<u32>,
    pub dst_vrs: Vec<u32>,
    buf: Vec<T>,
}

impl<T: Clone + Default> Transfer<T> {
    pub fn new(pairs: Vec<(u32, u32)>) -> Self {
        let n = pairs.len();
        let (src_vrs, dst_vrs) = pairs.into_iter().unzip();
        Transfer { src_vrs, dst_vrs, buf: vec![T::default(); n] }
    }

    pub fn len(&self) -> usize {
        self.src_vrs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.src_vrs.is_empty()
    }
}

/// Every connection from unit `src` to unit `dst`, grouped by type.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Link {
    pub src: usize,
    pub dst: usize,
    pub real: Transfer<f64>,
    pub integer: Transfer<i32>,
    pub boolean: Transfer<bool>,
}

/// `ticks · tick_ns` [ns] as the nearest double: from u64 arithmetic when the product fits
/// (u64 → f64 rounds the same integer the same way as u128 → f64, which is a software routine
/// on x86-64, called several times per base step), else from u128.
#[inline]
fn ticks_ns_f64(ticks: u64, tick_ns: u64) -> f64 {
    match ticks.checked_mul(tick_ns) {
        Some(ns) => ns as f64,
        None => (ticks as u128 * tick_ns as u128) as f64,
    }
}

/// The fixed plan of a run: ticks, periods, order, links.
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    /// Length of one tick [ns].
    pub tick_ns: u64,
    /// Start time [s] (tick 0).
    pub start_s: f64,
    /// The last tick; the run ends at t(stop_tick).
    pub stop_tick: u64,
    /// Period of each unit, in ticks (≥ 1), indexed like the units.
    pub periods: Vec<u64>,
    /// Unit indices in stepping order (each unit exactly once).
    pub order: Vec<usize>,
    pub links: Vec<Link>,
}

impl Schedule {
    /// t(m) = start + m · tick_ns / 1e9, from the integer product.
    pub fn time_s(&self, tick: u64) -> f64 {
        self.start_s + ticks_ns_f64(tick, self.tick_ns) / 1e9
    }

    pub fn tick_s(&self) -> f64 {
        self.tick_ns as f64 / 1e9
    }

    /// Whether unit `u` ends a step at tick m.
    pub fn steps_at(&self, u: usize, tick: u64) -> bool {
        tick > 0 && (tick % self.periods[u] == 0 || tick == self.stop_tick)
    }
}

/// A unit call that failed during the run: when, which unit, what.
#[derive(Clone, Debug, PartialEq)]
pub struct SimError {
    /// Tick and time of the communication point the call started from (for `fmi2DoStep`) or
    /// happened at.
    pub tick: u64,
    pub time_s: f64,
    pub unit: usize,
    pub unit_name: String,
    pub error: UnitError,
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unit `{}` at t = {} s: {}", self.unit_name, self.time_s, self.error)
    }
}

impl std::error::Error for SimError {}

/// Sees every unit after initialisation (tick 0) and after every base step.
pub trait Observer<U: Unit> {
    fn observe(&mut self, tick: u64, time_s: f64, units: &mut [U]) -> Result<(), SimError>;
}

/// An observer that does nothing.
pub struct NoObserver;

impl<U: Unit> Observer<U> for NoObserver {
    fn observe(&mut self, _tick: u64, _time_s: f64, _units: &mut [U]) -> Result<(), SimError> {
        Ok(())
    }
}

/// Runs a [`Schedule`] over a slice of units.
pub struct Scheduler {
    schedule: Schedule,
    /// Links into each unit.
    inputs_of: Vec<Vec<usize>>,
    /// Links out of each unit.
    outputs_of: Vec<Vec<usize>>,
    /// Tick at which each unit's last step ended.
    last_end: Vec<u64>,
    /// Source's `last_end` at the last transfer of each link (None: never transferred).
    link_done: Vec<Option<u64>>,
    tick: u64,
    initialised: bool,
}

fn find_dup(order: &[usize], n: usize) -> Option<String> {
    let mut seen = vec![false; n];
    for &u in order {
        if u >= n {
            return Some(format!("unit index {u} out of range 0..{n}"));
        }
        if seen[u] {
            return Some(format!("unit {u} appears twice in the order"));
        }
        seen[u] = true;
    }
    seen.iter().position(|s| !s).map(|u| format!("unit {u} is missing from the order"))
}

impl Scheduler {
    /// Checks the schedule's shape (a programming error, not a user one, if it fails).
    pub fn new(schedule: Schedule) -> Result<Scheduler, String> {
        let n = schedule.periods.len();
        if let Some(e) = find_dup(&schedule.order, n) {
            return Err(e);
        }
        if schedule.periods.contains(&0) {
            return Err("a unit period of 0 ticks".into());
        }
        if schedule.tick_ns == 0 {
            return Err("a tick of 0 ns".into());
        }
        let mut inputs_of = vec![Vec::new(); n];
        let mut outputs_of = vec![Vec::new(); n];
        for (k, l) in schedule.links.iter().enumerate() {
            if l.src >= n || l.dst >= n {
                return Err(format!("link {k} names a unit out of range"));
            }
            inputs_of[l.dst].push(k);
            outputs_of[l.src].push(k);
        }
        let nl = schedule.links.len();
        Ok(Scheduler {
            schedule,
            inputs_of,
            outputs_of,
            last_end: vec![0; n],
            link_done: vec![None; nl],
            tick: 0,
            initialised: false,
        })
    }

    pub fn schedule(&self) -> &Schedule {
        &self.schedule
    }

    /// The tick the units have all reached.
    pub fn tick(&self) -> u64 {
        self.tick
    }

    pub fn time_s(&self) -> f64 {
        self.schedule.time_s(self.tick)
    }

    pub fn finished(&self) -> bool {
        self.tick >= self.schedule.stop_tick
    }

    fn err<U: Unit>(&self, units: &[U], u: usize, tick: u64, error: UnitError) -> SimError {
        SimError { tick, time_s: self.schedule.time_s(tick), unit: u, unit_name: units[u].name().to_string(), error }
    }

    /// Copies link `k` from its source to its destination.
    fn transfer<U: Unit>(&mut self, units: &mut [U], k: usize, tick: u64) -> Result<(), SimError> {
        let (src, dst) = (self.schedule.links[k].src, self.schedule.links[k].dst);
        let l = &mut self.schedule.links[k];
        let r = (|| {
            if !l.real.is_empty() {
                units[src].get_real(&l.real.src_vrs, &mut l.real.buf).map_err(|e| (src, e))?;
                units[dst].set_real(&l.real.dst_vrs, &l.real.buf).map_err(|e| (dst, e))?;
            }
            if !l.integer.is_empty() {
                units[src].get_integer(&l.integer.src_vrs, &mut l.integer.buf).map_err(|e| (src, e))?;
                units[dst].set_integer(&l.integer.dst_vrs, &l.integer.buf).map_err(|e| (dst, e))?;
            }
            if !l.boolean.is_empty() {
                units[src].get_boolean(&l.boolean.src_vrs, &mut l.boolean.buf).map_err(|e| (src, e))?;
                units[dst].set_boolean(&l.boolean.dst_vrs, &l.boolean.buf).map_err(|e| (dst, e))?;
            }
            Ok(())
        })();
        match r {
            Ok(()) => {
                self.link_done[k] = Some(self.last_end[src]);
                Ok(())
            }
            Err((u, e)) => Err(self.err(units, u, tick, e)),
        }
    }

    /// Sets up, enters and exits initialisation in the order, passing each unit's outputs to
    /// the units it feeds as soon as it has exited (see the module documentation).
    pub fn initialize<U: Unit>(&mut self, units: &mut [U]) -> Result<(), SimError> {
        assert_eq!(units.len(), self.schedule.periods.len(), "one unit per period");
        let (start, stop) = (self.schedule.start_s, self.schedule.time_s(self.schedule.stop_tick));
        for i in 0..self.schedule.order.len() {
            let u = self.schedule.order[i];
            units[u].enter_initialization(start, stop).map_err(|e| self.err(units, u, 0, e))?;
        }
        for i in 0..self.schedule.order.len() {
            let u = self.schedule.order[i];
            units[u].exit_initialization().map_err(|e| self.err(units, u, 0, e))?;
            for j in 0..self.outputs_of[u].len() {
                let k = self.outputs_of[u][j];
                self.transfer(units, k, 0)?;
            }
        }
        self.initialised = true;
        Ok(())
    }

    /// One base step: advances every unit that ends a step at the next tick (see the module
    /// documentation). Returns the new tick.
    pub fn step<U: Unit>(&mut self, units: &mut [U]) -> Result<u64, SimError> {
        assert!(self.initialised, "initialize before step");
        assert!(!self.finished(), "step after the stop tick");
        let m = self.tick + 1;
        for i in 0..self.schedule.order.len() {
            let u = self.schedule.order[i];
            if !self.schedule.steps_at(u, m) {
                continue;
            }
            for j in 0..self.inputs_of[u].len() {
                let k = self.inputs_of[u][j];
                let src = self.schedule.links[k].src;
                // Inputs keep their values in an FMU: a source that has not stepped since
                // the last transfer has nothing new to pass.
                if self.link_done[k] != Some(self.last_end[src]) {
                    self.transfer(units, k, m)?;
                }
            }
            let m0 = self.last_end[u];
            let t0 = self.schedule.time_s(m0);
            let h = ticks_ns_f64(m - m0, self.schedule.tick_ns) / 1e9;
            units[u].do_step(t0, h).map_err(|e| self.err(units, u, m0, e))?;
            self.last_end[u] = m;
        }
        self.tick = m;
        Ok(m)
    }

    /// Initialises and runs to the stop tick, showing every tick to the observer.
    pub fn run<U: Unit, O: Observer<U>>(&mut self, units: &mut [U], observer: &mut O) -> Result<(), SimError> {
        if !self.initialised {
            self.initialize(units)?;
            observer.observe(0, self.time_s(), units)?;
        }
        while !self.finished() {
            let m = self.step(units)?;
            observer.observe(m, self.schedule.time_s(m), units)?;
        }
        Ok(())
    }

    /// `fmi2Terminate` on every unit in the order; the first failure is returned after all
    /// have been asked.
    pub fn terminate<U: Unit>(&mut self, units: &mut [U]) -> Result<(), SimError> {
        let mut first = None;
        for i in 0..self.schedule.order.len() {
            let u = self.schedule.order[i];
            if let Err(e) = units[u].terminate() {
                first.get_or_insert(self.err(units, u, self.tick, e));
            }
        }
        first.map_or(Ok(()), Err)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truth: the u128 product cast directly. The u64 path gives the same double, including
    /// products above 2⁵³ (rounded) and beyond u64 (the u128 path).
    #[test]
    fn tick_products_round_like_u128() {
        let cases = [
            (0u64, 100_000_000u64),
            (170_300, 100_000_000),
            (1 << 40, 1_000_000_007),
            (u64::MAX / 3, 7),
            (u64::MAX, 3),
        ];
        for (m, ns) in cases.into_iter().chain((0..2000).map(|k| (k * 9_007_199 + 12_345, 100_000_000_003 + k))) {
            assert_eq!(ticks_ns_f64(m, ns).to_bits(), ((m as u128 * ns as u128) as f64).to_bits(), "{m} × {ns}");
        }
    }
    use std::cell::RefCell;
    use std::collections::BTreeMap;
    use std::rc::Rc;

    /// What a mock saw: (unit, call, t, h, the value of its input vr 0 when it stepped).
    type CallLog = Rc<RefCell<Vec<(String, &'static str, f64, f64, f64)>>>;

    /// A mock unit: Real vr 0 is its input; Real vr 1 its output, which after a step is
    /// `gain · input + end time` (and `gain · input` after initialisation); Integer vr 2 counts
    /// its steps; Boolean vr 3 is true once it has stepped. Optionally fails at a step.
    struct Mock {
        name: String,
        real: BTreeMap<u32, f64>,
        int: BTreeMap<u32, i32>,
        boolean: BTreeMap<u32, bool>,
        gain: f64,
        t: f64,
        fail_at_step: Option<i32>,
        sets: usize,
        log: CallLog,
    }

    impl Mock {
        fn new(name: &str, gain: f64, log: &CallLog) -> Mock {
            Mock {
                name: name.into(),
                real: BTreeMap::from([(0, 0.0), (1, 0.0)]),
                int: BTreeMap::from([(2, 0)]),
                boolean: BTreeMap::from([(3, false)]),
                gain,
                t: f64::NAN,
                fail_at_step: None,
                sets: 0,
                log: log.clone(),
            }
        }
        fn rec(&self, call: &'static str, t: f64, h: f64) {
            self.log.borrow_mut().push((self.name.clone(), call, t, h, self.real[&0]));
        }
    }

    fn get<T: Copy>(m: &BTreeMap<u32, T>, vrs: &[u32], out: &mut [T]) -> Result<(), UnitError> {
        for (o, vr) in out.iter_mut().zip(vrs) {
            *o = *m.get(vr).ok_or(UnitError { call: "get", status: Status::Error, detail: format!("vr {vr}") })?;
        }
        Ok(())
    }

    fn set<T: Copy>(m: &mut BTreeMap<u32, T>, vrs: &[u32], v: &[T]) -> Result<(), UnitError> {
        for (x, vr) in v.iter().zip(vrs) {
            *m.get_mut(vr).ok_or(UnitError { call: "set", status: Status::Error, detail: format!("vr {vr}") })? = *x;
        }
        Ok(())
    }

    impl Unit for Mock {
        fn name(&self) -> &str {
            &self.name
        }
        fn enter_initialization(&mut self, start_s: f64, _stop_s: f64) -> Result<(), UnitError> {
            self.t = start_s;
            self.rec("enter", start_s, 0.0);
            Ok(())
        }
        fn exit_initialization(&mut self) -> Result<(), UnitError> {
            let y = self.gain * self.real[&0];
            self.real.insert(1, y);
            self.rec("exit", self.t, 0.0);
            Ok(())
        }
        fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<(), UnitError> {
            // as an FMU does: the communication point is its own time, up to rounding
            assert!(
                (t_s - self.t).abs() <= 1e-12 * t_s.abs().max(1.0),
                "{}: t = {t_s}, own time {}",
                self.name,
                self.t
            );
            let n = self.int[&2] + 1;
            if self.fail_at_step == Some(n) {
                return Err(UnitError { call: "fmi2DoStep", status: Status::Error, detail: "mock failure".into() });
            }
            self.rec("step", t_s, h_s);
            self.t = t_s + h_s;
            let y = self.gain * self.real[&0] + self.t;
            self.real.insert(1, y);
            self.int.insert(2, n);
            self.boolean.insert(3, true);
            Ok(())
        }
        fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), UnitError> {
            get(&self.real, vrs, out)
        }
        fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), UnitError> {
            self.sets += 1;
            set(&mut self.real, vrs, values)
        }
        fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), UnitError> {
            get(&self.int, vrs, out)
        }
        fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), UnitError> {
            set(&mut self.int, vrs, values)
        }
        fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), UnitError> {
            get(&self.boolean, vrs, out)
        }
        fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), UnitError> {
            set(&mut self.boolean, vrs, values)
        }
        fn terminate(&mut self) -> Result<(), UnitError> {
            self.rec("terminate", self.t, 0.0);
            Ok(())
        }
    }

    fn real_link(src: usize, dst: usize) -> Link {
        Link { src, dst, real: Transfer::new(vec![(1, 0)]), ..Default::default() }
    }

    /// A → B → C → A (a loop like plant → sensor → controller → plant), periods given.
    fn ring(periods: [u64; 3], stop_tick: u64, tick_ns: u64) -> (Scheduler, Vec<Mock>, CallLog) {
        let log: CallLog = Rc::new(RefCell::new(Vec::new()));
        let units = vec![Mock::new("A", 0.0, &log), Mock::new("B", 1.0, &log), Mock::new("C", 1.0, &log)];
        let s = Schedule {
            tick_ns,
            start_s: 0.0,
            stop_tick,
            periods: periods.to_vec(),
            order: vec![0, 1, 2],
            links: vec![real_link(0, 1), real_link(1, 2), real_link(2, 0)],
        };
        (Scheduler::new(s).unwrap(), units, log)
    }

    fn steps_of(log: &CallLog, unit: &str) -> Vec<(f64, f64, f64)> {
        log.borrow().iter().filter(|c| c.0 == unit && c.1 == "step").map(|c| (c.2, c.3, c.4)).collect()
    }

    const TICK_NS: u64 = 100_000_000; // 0.1 s

    /// Truth: the schedule of periods 1:2:5 over 10 ticks written out by hand: A steps at every
    /// tick, B at 2, 4, …, C at 5 and 10; within a tick the order is A, B, C.
    #[test]
    fn rates_1_2_5_order_and_steps() {
        let (mut s, mut units, log) = ring([1, 2, 5], 10, TICK_NS);
        s.run(&mut units, &mut NoObserver).unwrap();
        let a: Vec<f64> = steps_of(&log, "A").iter().map(|x| x.0).collect();
        let b: Vec<(f64, f64)> = steps_of(&log, "B").iter().map(|x| (x.0, x.1)).collect();
        let c: Vec<(f64, f64)> = steps_of(&log, "C").iter().map(|x| (x.0, x.1)).collect();
        let t = |m: u64| s.schedule().time_s(m);
        assert_eq!(a, (0..10).map(t).collect::<Vec<_>>());
        assert_eq!(b, (0..5).map(|i| (t(2 * i), 0.2)).collect::<Vec<_>>());
        assert_eq!(c, vec![(0.0, 0.5), (0.5, 0.5)]);
        // order at tick 10 (the last three steps): A, B, C
        let names: Vec<String> =
            log.borrow().iter().filter(|c| c.1 == "step").rev().take(3).map(|c| c.0.clone()).collect();
        assert_eq!(names, vec!["C", "B", "A"]);
        // initialisation: all enter, then exit in order
        let init: Vec<(String, &str)> = log.borrow().iter().take(6).map(|c| (c.0.clone(), c.1)).collect();
        let want: Vec<(String, &str)> =
            [("A", "enter"), ("B", "enter"), ("C", "enter"), ("A", "exit"), ("B", "exit"), ("C", "exit")]
                .iter()
                .map(|(a, b)| (a.to_string(), *b))
                .collect();
        assert_eq!(init, want);
        assert!(s.finished());
        assert_eq!(s.time_s(), 1.0);
    }

    /// Truth: the delays of the module documentation. A's output after a step is its end
    /// time (gain 0); B and C add their end time to their input.
    /// - B stepping to t(m) sees A's output at t(m) (A is earlier and has stepped): no delay;
    /// - C (period 5) sees B's latest output: B at t = 0.4 when C steps to 0.5 (sample and hold);
    /// - A sees C's output from C's last end: one C step behind.
    #[test]
    fn delays_of_the_order() {
        let (mut s, mut units, log) = ring([1, 2, 5], 10, TICK_NS);
        s.run(&mut units, &mut NoObserver).unwrap();
        let b = steps_of(&log, "B");
        for (t0, h, input) in &b {
            assert!((input - (t0 + h)).abs() < 1e-12, "B over [{t0}, {}] saw A = {input}", t0 + h);
        }
        let c = steps_of(&log, "C");
        // B's output at 0.4 = A(0.4) + 0.4 = 0.8; at 1.0 (B and C both step at tick 10): 2.0
        assert!((c[0].2 - 0.8).abs() < 1e-12, "{c:?}");
        assert!((c[1].2 - 2.0).abs() < 1e-12, "{c:?}");
        let a = steps_of(&log, "A");
        // A over [0, 0.5) uses C's initial output: C exits after B, B after A: all 0.
        for x in &a[..5] {
            assert_eq!(x.2, 0.0, "{a:?}");
        }
        // A over [0.5, 1.0) uses C's output at 0.5: C(0.5) = B(0.4) + 0.5 = 1.3
        for x in &a[5..] {
            assert!((x.2 - 1.3).abs() < 1e-12, "{a:?}");
        }
    }

    /// Truth: with equal steps (the default loop), the plant's step [t, t+h] is driven by the
    /// command the controller computed at the end of its step [t−h, t]: one step in the schedule.
    #[test]
    fn equal_rates_feedback_is_one_step() {
        let (mut s, mut units, log) = ring([1, 1, 1], 5, TICK_NS);
        s.run(&mut units, &mut NoObserver).unwrap();
        let a = steps_of(&log, "A");
        let c = steps_of(&log, "C");
        // C's output after its step ending at t_end is B(t_end) + t_end = A(t_end) + 2 t_end
        // = 3 t_end; A's step starting at t sees C's output from its step ending at t.
        for (k, x) in a.iter().enumerate() {
            let want = if k == 0 { 0.0 } else { 3.0 * c[k - 1].0 + 3.0 * c[k - 1].1 };
            assert!((x.2 - want).abs() < 1e-12, "A step {k}: {x:?}, want {want}");
            assert!((x.2 - 3.0 * x.0).abs() < 1e-12);
        }
        // and B, C see their source at their own end time
        for x in steps_of(&log, "B") {
            assert!((x.2 - (x.0 + x.1)).abs() < 1e-12);
        }
    }

    /// Truth: the initialisation passes each unit's outputs on before the next exits: B's
    /// output after exit is its input (gain 1) = A's exit output; A receives C's at the end.
    #[test]
    fn initialisation_propagates_in_order() {
        let log: CallLog = Rc::new(RefCell::new(Vec::new()));
        let mut units = vec![Mock::new("A", 1.0, &log), Mock::new("B", 2.0, &log), Mock::new("C", 3.0, &log)];
        units[0].real.insert(0, 1.5); // A's input start value
        let sch = Schedule {
            tick_ns: TICK_NS,
            start_s: 0.0,
            stop_tick: 1,
            periods: vec![1, 1, 1],
            order: vec![0, 1, 2],
            links: vec![real_link(0, 1), real_link(1, 2), real_link(2, 0)],
        };
        let mut s = Scheduler::new(sch).unwrap();
        s.initialize(&mut units).unwrap();
        assert_eq!(units[0].real[&1], 1.5); // A: 1 · 1.5
        assert_eq!(units[1].real[&1], 3.0); // B: 2 · 1.5
        assert_eq!(units[2].real[&1], 9.0); // C: 3 · 3
        assert_eq!(units[0].real[&0], 9.0); // C's output set on A after C exits
    }

    /// Truth: a period that does not divide the stop tick ends with a shorter step at the
    /// stop time; integer and boolean values are passed too.
    #[test]
    fn short_last_step_and_other_types() {
        let log: CallLog = Rc::new(RefCell::new(Vec::new()));
        let mut units = vec![Mock::new("A", 0.0, &log), Mock::new("B", 1.0, &log)];
        let link = Link {
            src: 0,
            dst: 1,
            real: Transfer::new(vec![(1, 0)]),
            integer: Transfer::new(vec![(2, 2)]),
            boolean: Transfer::new(vec![(3, 3)]),
        };
        let sch = Schedule {
            tick_ns: TICK_NS,
            start_s: 0.0,
            stop_tick: 7,
            periods: vec![1, 3],
            order: vec![0, 1],
            links: vec![link],
        };
        let mut s = Scheduler::new(sch).unwrap();
        s.run(&mut units, &mut NoObserver).unwrap();
        let b: Vec<(f64, f64)> = steps_of(&log, "B").iter().map(|x| (x.0, x.1)).collect();
        assert_eq!(b.len(), 3);
        assert!((b[2].0 - 0.6).abs() < 1e-15 && (b[2].1 - 0.1).abs() < 1e-15, "{b:?}");
        // B's step counter was overwritten by A's (7) before B's last step, then incremented
        assert_eq!(units[1].int[&2], 8);
        assert!(units[1].boolean[&3]);
    }

    /// Truth: a failing unit stops the run at its communication point; later units of that
    /// tick do not step; the error names the unit and the time.
    #[test]
    fn failure_stops_the_run() {
        let (mut s, mut units, log) = ring([1, 1, 1], 10, TICK_NS);
        units[1].fail_at_step = Some(4);
        let e = s.run(&mut units, &mut NoObserver).unwrap_err();
        assert_eq!(e.unit_name, "B");
        assert_eq!(e.tick, 3);
        assert!((e.time_s - 0.3).abs() < 1e-15);
        assert_eq!(e.error.status, Status::Error);
        assert_eq!(steps_of(&log, "A").len(), 4);
        assert_eq!(steps_of(&log, "C").len(), 3);
        assert!(e.to_string().contains("unit `B` at t = 0.3 s"), "{e}");
    }

    /// Truth: a slow source is not read again until it has stepped (FMU inputs keep their
    /// values): over 10 ticks, A (period 1) receives C's (period 5) values twice.
    #[test]
    fn unchanged_sources_are_not_passed_again() {
        let (mut s, mut units, _log) = ring([1, 1, 5], 10, TICK_NS);
        s.run(&mut units, &mut NoObserver).unwrap();
        // after C's initialisation, then at tick 6 (at tick 10 A steps before C)
        assert_eq!(units[0].sets, 2);
        assert_eq!(units[1].sets, 1 + 10);
    }

    /// Truth: integer ticks give the exact decimal instants: t(170300) at 0.1 s is 17030
    /// exactly, where summing 0.1 170300 times drifts.
    #[test]
    fn integer_time_does_not_drift() {
        let sch = Schedule {
            tick_ns: TICK_NS,
            start_s: 0.0,
            stop_tick: 170_300,
            periods: vec![1],
            order: vec![0],
            links: vec![],
        };
        assert_eq!(sch.time_s(170_300), 17030.0);
        assert_eq!(sch.time_s(3), 0.3);
        let mut sum = 0.0;
        for _ in 0..170_300 {
            sum += 0.1;
        }
        assert_ne!(sum, 17030.0);
    }

    #[test]
    fn bad_schedules_are_refused() {
        let mk = |order: Vec<usize>, periods: Vec<u64>| Schedule {
            tick_ns: 1,
            start_s: 0.0,
            stop_tick: 1,
            periods,
            order,
            links: vec![],
        };
        assert!(Scheduler::new(mk(vec![0, 0], vec![1, 1])).is_err());
        assert!(Scheduler::new(mk(vec![0], vec![1, 1])).is_err());
        assert!(Scheduler::new(mk(vec![0, 1], vec![1, 0])).is_err());
    }
}
