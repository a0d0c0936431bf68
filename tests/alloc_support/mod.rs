//! A counting global allocator for the "allocates nothing" tests: `mod alloc_support;` in a
//! test file installs it for that test binary. Only the calling thread's allocations are
//! counted (the test harness allocates on its own threads).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static WATCHING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

fn note() {
    // `try_with`: the allocator also runs while thread-locals are torn down.
    if WATCHING.try_with(|w| w.get()).unwrap_or(false) {
        let _ = COUNT.try_with(|c| c.set(c.get() + 1));
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Runs `f` and returns its result with the number of allocations (and reallocations) it
/// made on this thread. Panics if the counter does not see an allocation made on purpose
/// after `f`, so that a zero is never a counter that counts nothing.
pub fn count_allocations<R>(f: impl FnOnce() -> R) -> (R, usize) {
    COUNT.with(|c| c.set(0));
    WATCHING.with(|w| w.set(true));
    let result = f();
    let counted = COUNT.with(|c| c.get());
    let probe = std::hint::black_box(Box::new(counted));
    let with_probe = COUNT.with(|c| c.get());
    WATCHING.with(|w| w.set(false));
    assert!(
        with_probe > counted && *probe == counted,
        "the counting allocator missed an allocation"
    );
    (result, counted)
}
