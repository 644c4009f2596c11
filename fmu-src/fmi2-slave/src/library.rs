//! Data a model builds at run time once per loaded library (a variable table generated from rows,
//! its documentation): kept for the library's life, then freed when the library is unloaded, so
//! that a host that loads and unloads an FMU again and again (one simulation after another) loses
//! nothing. `export_fmi2!` calls [`release`] from the library's finaliser (ELF `.fini_array`, run
//! by `dlclose` and at process exit).
//!
//! Freed only when the library served instances through `fmi2Instantiate` and none is alive: a
//! program that links the models as a Rust library (the packer, the tests) never frees what it
//! reads, and a host that unloads with instances alive keeps their tables valid.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, PoisonError};

type Kept = Box<dyn Send + Sync>;

static KEPT: Mutex<Vec<Kept>> = Mutex::new(Vec::new());
/// Instances created through `fmi2Instantiate` and not yet freed.
static LIVE: AtomicUsize = AtomicUsize::new(0);
/// Whether `fmi2Instantiate` ever created an instance.
static SERVED: AtomicBool = AtomicBool::new(false);
static RELEASED: AtomicBool = AtomicBool::new(false);

/// `value`, kept until the library is unloaded.
pub fn keep<T: Send + Sync + 'static>(value: T) -> &'static T {
    let kept = Box::new(value);
    let at: *const T = &*kept;
    KEPT.lock()
        .unwrap_or_else(PoisonError::into_inner)
        .push(kept);
    // SAFETY: the box's contents do not move when the box does, and it is dropped only by
    // `release`, after which no code of this library runs (module docs).
    unsafe { &*at }
}

/// A string kept until the library is unloaded.
pub fn keep_str(s: String) -> &'static str {
    keep(s).as_str()
}

/// A slice kept until the library is unloaded.
pub fn keep_slice<T: Send + Sync + 'static>(v: Vec<T>) -> &'static [T] {
    keep(v).as_slice()
}

pub(crate) fn instance_created() {
    SERVED.store(true, Ordering::SeqCst);
    LIVE.fetch_add(1, Ordering::SeqCst);
}

pub(crate) fn instance_freed() {
    LIVE.fetch_sub(1, Ordering::SeqCst);
}

/// Whether [`release`] freed the kept data (no instance may be created after it).
pub(crate) fn released() -> bool {
    RELEASED.load(Ordering::SeqCst)
}

/// Frees what [`keep`] kept, if the library served instances and none is alive (module docs).
pub fn release() {
    if !SERVED.load(Ordering::SeqCst) || LIVE.load(Ordering::SeqCst) != 0 {
        return;
    }
    RELEASED.store(true, Ordering::SeqCst);
    let kept = std::mem::take(&mut *KEPT.lock().unwrap_or_else(PoisonError::into_inner));
    drop(kept);
}
