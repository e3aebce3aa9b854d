//! What the layer's integration tests share: the capture of the messages the FMUs log.
//!
//! fmi-sys' C logger shim hands each message to the `log` crate; [`capture_log`] installs a
//! logger that keeps them per thread (each test runs on its own thread), [`take_lines`] reads
//! them back.

use std::cell::RefCell;

thread_local! {
    static LINES: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, r: &log::Record) {
        LINES.with(|v| v.borrow_mut().push(r.args().to_string()));
    }
    fn flush(&self) {}
}

static CAPTURE: Capture = Capture;

/// Installs the capturing logger (once per process; later calls do nothing) at every level.
pub fn capture_log() {
    let _ = log::set_logger(&CAPTURE);
    log::set_max_level(log::LevelFilter::Trace);
}

/// The lines logged on this thread since the last call.
pub fn take_lines() -> Vec<String> {
    LINES.with(|v| std::mem::take(&mut *v.borrow_mut()))
}
