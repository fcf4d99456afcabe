//! Ctrl-C and SIGTERM: the first one only raises a flag, which the run loop and the
//! file writers poll, so the program stops at its next stopping point or write,
//! every unfinished file's temporary goes (its writer's drop), and it exits with
//! 128 + the signal's number (130 for SIGINT, 143 for SIGTERM) after saying so. A
//! second signal ends the program at once. A signal ignored when the program
//! starts (a background job's SIGINT) stays ignored.

use std::sync::atomic::{AtomicI32, Ordering};

/// The first signal received, 0 for none.
static RECEIVED: AtomicI32 = AtomicI32::new(0);

#[cfg(unix)]
extern "C" fn on_signal(sig: libc::c_int) {
    if RECEIVED.swap(sig, Ordering::SeqCst) != 0 {
        // The user insists: leave now (only async-signal-safe calls here).
        unsafe { libc::_exit(128 + sig) };
    }
}

/// Installs the handlers for SIGINT and SIGTERM.
pub fn install() {
    #[cfg(unix)]
    for sig in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: sigaction with a zeroed, then filled, struct; the handler only
        // touches an atomic and calls _exit.
        unsafe {
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
            action.sa_flags = libc::SA_RESTART;
            libc::sigemptyset(&mut action.sa_mask);
            let mut old: libc::sigaction = std::mem::zeroed();
            if libc::sigaction(sig, &action, &mut old) == 0 && old.sa_sigaction == libc::SIG_IGN {
                libc::sigaction(sig, &old, std::ptr::null_mut());
            }
        }
    }
}

/// The signal received, if any.
pub fn received() -> Option<i32> {
    match RECEIVED.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

/// The signal's name, for the message.
pub fn name(sig: i32) -> String {
    #[cfg(unix)]
    {
        if sig == libc::SIGINT {
            return "SIGINT".into();
        }
        if sig == libc::SIGTERM {
            return "SIGTERM".into();
        }
    }
    format!("signal {sig}")
}

/// What a poll returns once a signal has come: the work stops here.
pub fn check() -> Result<(), String> {
    match received() {
        None => Ok(()),
        Some(s) => Err(format!("interrupted by {}", name(s))),
    }
}

/// The same, as an I/O error (for the writers).
pub fn check_io() -> std::io::Result<()> {
    // Not ErrorKind::Interrupted: write_all would retry it forever.
    check().map_err(std::io::Error::other)
}
