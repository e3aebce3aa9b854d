//! Routing of the FMUs' log messages to the user, each prefixed with its instance name.
//!
//! An FMU calls the logger callback with a printf format and variadic arguments, which Rust
//! cannot receive; `fmi-sys` (feature `fmi2`) ships a small C shim,
//! `callback_logger_handler`, that formats the message and forwards it to the `log` crate with
//! the instance name as the record's target and the module path `"logger"`. This module
//! installs the `log` logger that takes those records and hands them to the [`LogSink`] of the
//! current thread: FMI calls are synchronous, so a message arrives on the thread that made the
//! call, and runs on different threads (a Monte Carlo campaign) keep their logs apart even
//! when their instances have the same names.

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Once;

/// One message of one unit.
#[derive(Clone, Debug, PartialEq)]
pub struct LogLine {
    /// The instance name the FMU reported.
    pub instance: String,
    /// From the FMI status of the message: Info (fmi2OK), Warn, Error (fmi2Error, fmi2Fatal),
    /// Trace (fmi2Discard).
    pub level: log::Level,
    pub text: String,
}

impl std::fmt::Display for LogLine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let lvl = match self.level {
            log::Level::Error => "error",
            log::Level::Warn => "warning",
            log::Level::Info => "info",
            log::Level::Debug => "debug",
            log::Level::Trace => "discard",
        };
        write!(f, "[{}] {lvl}: {}", self.instance, self.text)
    }
}

type Echo = Box<dyn Fn(&LogLine)>;

/// Collects the messages of the units of one run (on one thread), and optionally shows each
/// as it comes.
#[derive(Default)]
pub struct LogSink {
    lines: RefCell<Vec<LogLine>>,
    echo: RefCell<Option<Echo>>,
}

impl LogSink {
    pub fn new() -> Rc<LogSink> {
        Rc::new(LogSink::default())
    }

    /// Shows every further message through `f` (e.g. printed above a progress bar).
    pub fn set_echo(&self, f: impl Fn(&LogLine) + 'static) {
        *self.echo.borrow_mut() = Some(Box::new(f));
    }

    pub fn clear_echo(&self) {
        *self.echo.borrow_mut() = None;
    }

    pub fn push(&self, line: LogLine) {
        if let Some(e) = self.echo.borrow().as_ref() {
            e(&line);
        }
        self.lines.borrow_mut().push(line);
    }

    pub fn lines(&self) -> Vec<LogLine> {
        self.lines.borrow().clone()
    }

    /// The last `n` messages of one instance.
    pub fn tail_of(&self, instance: &str, n: usize) -> Vec<LogLine> {
        let lines = self.lines.borrow();
        let mine: Vec<&LogLine> = lines.iter().filter(|l| l.instance == instance).collect();
        mine[mine.len().saturating_sub(n)..].iter().map(|l| (*l).clone()).collect()
    }
}

thread_local! {
    static CURRENT: RefCell<Option<Rc<LogSink>>> = const { RefCell::new(None) };
}

/// Restores the previous sink of the thread when dropped.
pub struct SinkGuard {
    previous: Option<Rc<LogSink>>,
}

impl Drop for SinkGuard {
    fn drop(&mut self) {
        let prev = self.previous.take();
        CURRENT.with(|c| *c.borrow_mut() = prev);
    }
}

/// Sends this thread's FMU messages to `sink` until the guard is dropped.
pub fn capture(sink: &Rc<LogSink>) -> SinkGuard {
    install();
    let previous = CURRENT.with(|c| c.borrow_mut().replace(sink.clone()));
    SinkGuard { previous }
}

struct Router;

impl log::Log for Router {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }

    fn log(&self, record: &log::Record) {
        if record.module_path() != Some("logger") {
            // not from an FMU: our own crates do not log through `log`
            if record.level() <= log::Level::Warn {
                eprintln!("{}: {}", record.level(), record.args());
            }
            return;
        }
        let line =
            LogLine { instance: record.target().to_string(), level: record.level(), text: record.args().to_string() };
        let delivered = CURRENT.with(|c| match c.borrow().as_ref() {
            Some(sink) => {
                sink.push(line.clone());
                true
            }
            None => false,
        });
        if !delivered {
            eprintln!("{line}");
        }
    }

    fn flush(&self) {}
}

static ROUTER: Router = Router;
static INSTALL: Once = Once::new();

/// Installs the router as the `log` logger (once per process; a logger installed by someone
/// else first is kept, and then FMU messages go wherever it sends them).
pub fn install() {
    INSTALL.call_once(|| {
        if log::set_logger(&ROUTER).is_ok() {
            log::set_max_level(log::LevelFilter::Trace);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fmu_record(instance: &str, level: log::Level, msg: &str) {
        log::logger().log(
            &log::Record::builder()
                .args(format_args!("{msg}"))
                .level(level)
                .module_path(Some("logger"))
                .target(instance)
                .build(),
        );
    }

    /// Truth: messages go to the sink of the thread that received them, with their instance
    /// name; another thread's sink sees none of them.
    #[test]
    fn messages_reach_the_sink_of_their_thread() {
        install();
        let sink = LogSink::new();
        let _g = capture(&sink);
        fmu_record("body", log::Level::Warn, "hello");
        let other = std::thread::spawn(|| {
            let s = LogSink::new();
            let _g = capture(&s);
            fmu_record("body", log::Level::Error, "from the other thread");
            s.lines().len()
        });
        assert_eq!(other.join().unwrap(), 1);
        fmu_record("ctrl", log::Level::Info, "mode switch");
        let lines = sink.lines();
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0].to_string(), "[body] warning: hello");
        assert_eq!(sink.tail_of("ctrl", 5)[0].text, "mode switch");
    }
}
