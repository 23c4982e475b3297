//! Catching a panic quietly: third-party code (VHACD, a glTF validator, a strict URDF
//! parser, or a whole asset's check in a batch) that panics on input it cannot handle
//! becomes a value the caller reports, not a message on stderr.
//!
//! Panic hooks are process-wide, so the hook is installed once and asks a thread-local
//! flag: only the thread inside [`quietly`] is silenced; a panic on any other thread
//! goes to the hook that was installed before (the default one prints it). Calls nest:
//! each restores the flag it found.

use std::cell::{Cell, RefCell};
use std::sync::Once;

thread_local! {
    static QUIET: Cell<bool> = const { Cell::new(false) };
    static WHERE: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// A panic caught by [`quietly`].
#[derive(Clone, Debug)]
pub struct Caught {
    pub message: String,
    /// `file:line` of the panic, when the hook saw it.
    pub location: Option<String>,
}

impl std::fmt::Display for Caught {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.location {
            Some(at) => write!(f, "panic: {} at {at}", self.message),
            None => write!(f, "panic: {}", self.message),
        }
    }
}

fn install_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if QUIET.with(Cell::get) {
                let at = info
                    .location()
                    .map(|l| format!("{}:{}", l.file(), l.line()));
                WHERE.with(|w| *w.borrow_mut() = at);
            } else {
                previous(info);
            }
        }));
    });
}

/// Runs `f`, turning a panic into [`Caught`] without printing it. Whatever `f` left
/// half-done when it panicked is the caller's to throw away (hence no `UnwindSafe`
/// bound: callers only keep what `f` returned).
pub fn quietly<R>(f: impl FnOnce() -> R) -> Result<R, Caught> {
    install_hook();
    let was = QUIET.with(|q| q.replace(true));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    QUIET.with(|q| q.set(was));
    result.map_err(|payload| Caught {
        message: payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(no message)".to_string()),
        location: WHERE.with(|w| w.borrow_mut().take()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_caught_panic_names_its_message_and_place_and_nests() {
        let outer = quietly(|| {
            let inner = quietly(|| -> u8 { panic!("inner {}", 1) });
            let e = inner.unwrap_err();
            assert_eq!(e.message, "inner 1");
            assert!(
                e.location
                    .as_deref()
                    .is_some_and(|l| l.contains("panic.rs"))
            );
            // Still quiet after the inner call returned.
            assert!(QUIET.with(Cell::get));
            panic!("outer")
        });
        assert_eq!(outer.unwrap_err().message, "outer");
        assert!(!QUIET.with(Cell::get));
        assert_eq!(quietly(|| 7).unwrap(), 7);
    }
}
