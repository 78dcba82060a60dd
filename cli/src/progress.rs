//! A sign of life for long single computations (a critical-load search or a scene run at a
//! large resolution): when stderr is a terminal and the work takes longer than
//! [`QUIET_SECONDS`], a spinner with the task and the elapsed time is drawn on stderr until the
//! work ends, then cleared. Nothing is drawn when stderr is not a terminal (scripts, CI), so
//! stdout and stderr stay byte-for-byte what they were.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::mpsc;
use std::time::Duration;

/// Work shorter than this shows nothing (s).
pub const QUIET_SECONDS: f64 = 2.0;

/// Runs `work`, showing `what` with a spinner and the elapsed time on a terminal once it has
/// taken [`QUIET_SECONDS`].
pub fn with_spinner<T>(what: &str, work: impl FnOnce() -> T) -> T {
    if !std::io::stderr().is_terminal() {
        return work();
    }
    let (done, wait) = mpsc::channel::<()>();
    let what = what.to_string();
    let ticker = std::thread::spawn(move || {
        if wait
            .recv_timeout(Duration::from_secs_f64(QUIET_SECONDS))
            .is_ok()
        {
            return;
        }
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
        if let Ok(st) = ProgressStyle::with_template("{spinner} {msg}: {elapsed} elapsed") {
            bar.set_style(st);
        }
        bar.set_message(what);
        loop {
            bar.tick();
            match wait.recv_timeout(Duration::from_millis(200)) {
                Err(mpsc::RecvTimeoutError::Timeout) => continue,
                _ => break,
            }
        }
        bar.finish_and_clear();
    });
    let out = work();
    // The ticker ends on the message or on the closed channel; a panicked ticker only loses
    // the spinner.
    let _ = done.send(());
    let _ = ticker.join();
    out
}
