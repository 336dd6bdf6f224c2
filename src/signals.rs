//! SIGINT and SIGTERM: the first asks the run to stop at the end of the batch in flight (it then
//! writes a checkpoint and run.json and exits with 130 or 143); a second exits at once, keeping
//! what was written before (every file a run replaces is replaced atomically).
//!
//! Fault injection for the tests of interruption: `REMOUS_FAULT=SIGNAL@POINT:N` raises SIGNAL
//! (INT, TERM or KILL; INT2 for two SIGINTs at once) the N-th time the run passes POINT: `step` (the end of a batch, at or
//! after step N), or the start of a file name (`checkpoint.bin`, `particles_`, `run.json`, ...)
//! while that file is being written, after its bytes and before it replaces the old one.

use std::sync::atomic::{AtomicI32, AtomicU64, Ordering};

static SIGNAL: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(sig: libc::c_int) {
    // a second signal: leave at once, saying so (only async-signal-safe calls here)
    if SIGNAL.swap(sig, Ordering::SeqCst) != 0 {
        const MSG: &[u8] = b"\nsecond signal: stopped at once, without a checkpoint; the last checkpoint written stands (remous run --resume goes on from it, and records this stop)\n";
        unsafe {
            libc::write(2, MSG.as_ptr() as *const libc::c_void, MSG.len());
            libc::_exit(128 + sig)
        };
    }
}

/// Route SIGINT and SIGTERM to the flag read by [`requested`]; ignore SIGXFSZ, so that a write
/// past a file-size limit fails with an error (reported, naming the file) instead of killing
/// the process.
pub fn install() {
    unsafe {
        let mut sa: libc::sigaction = std::mem::zeroed();
        sa.sa_sigaction = on_signal as *const () as libc::sighandler_t;
        libc::sigemptyset(&mut sa.sa_mask);
        sa.sa_flags = libc::SA_RESTART;
        libc::sigaction(libc::SIGINT, &sa, std::ptr::null_mut());
        libc::sigaction(libc::SIGTERM, &sa, std::ptr::null_mut());
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
}

/// The signal received, if any (libc::SIGINT or libc::SIGTERM).
pub fn requested() -> Option<i32> {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

/// Forget a received signal (a library caller that handled it).
pub fn clear() {
    SIGNAL.store(0, Ordering::SeqCst);
}

pub fn name(sig: i32) -> &'static str {
    match sig {
        libc::SIGINT => "SIGINT",
        libc::SIGTERM => "SIGTERM",
        _ => "signal",
    }
}

static PASSED: AtomicU64 = AtomicU64::new(0);

fn fault() -> Option<(i32, String, u64)> {
    let spec = std::env::var("REMOUS_FAULT").ok()?;
    let (sig, rest) = spec.split_once('@')?;
    let (point, n) = rest.rsplit_once(':')?;
    let sig = match sig {
        // two SIGINTs back to back: the second must end the run at once
        "INT2" => -libc::SIGINT,
        "INT" => libc::SIGINT,
        "TERM" => libc::SIGTERM,
        "KILL" => libc::SIGKILL,
        _ => return None,
    };
    Some((sig, point.to_string(), n.parse().ok()?))
}

fn raise(sig: i32) {
    let (sig, times) = if sig < 0 { (-sig, 2) } else { (sig, 1) };
    for _ in 0..times {
        unsafe {
            libc::kill(libc::getpid(), sig);
        }
    }
}

/// A point where `REMOUS_FAULT` may raise its signal: `what` is "write" (with the file being
/// written) or "step" (with the step reached, as its path).
pub fn fault_point(what: &str, path: &std::path::Path) {
    let Some((sig, point, n)) = fault() else { return };
    if what == "write" {
        let name = path.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        if point != "step" && name.starts_with(&point) && PASSED.fetch_add(1, Ordering::SeqCst) + 1 == n {
            raise(sig);
        }
    }
}

/// The `step` fault point: raises the signal once, at the first batch end at or after step N.
pub fn fault_step(step: u64) {
    let Some((sig, point, n)) = fault() else { return };
    if point == "step" && step >= n && PASSED.fetch_add(1, Ordering::SeqCst) == 0 {
        raise(sig);
    }
}
