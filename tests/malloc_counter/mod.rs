//! Counts the heap allocations of the calling thread, in the executable
//! and in every library it loads: the test executable that includes this
//! module defines `malloc`, `calloc`, `realloc`, `memalign`,
//! `aligned_alloc` and `posix_memalign` itself (the method is described in
//! tests/conformance_alloc.rs), and [`count`] arms the counter around a
//! closure. Used by tests/conformance_alloc.rs (every FMI host) and the
//! other allocation tests.

use std::cell::Cell;
use std::ffi::c_void;
use std::sync::atomic::{AtomicUsize, Ordering};

extern "C" {
    fn __libc_malloc(size: usize) -> *mut c_void;
    fn __libc_calloc(n: usize, size: usize) -> *mut c_void;
    fn __libc_realloc(p: *mut c_void, size: usize) -> *mut c_void;
    fn __libc_memalign(align: usize, size: usize) -> *mut c_void;
}

static COUNT: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Const-initialized, no destructor: reading it never allocates.
    static ARMED: Cell<bool> = const { Cell::new(false) };
}

fn note() {
    if ARMED.with(|a| a.get()) {
        COUNT.fetch_add(1, Ordering::Relaxed);
    }
}

/// # Safety
/// The C `malloc` contract.
#[no_mangle]
pub unsafe extern "C" fn malloc(size: usize) -> *mut c_void {
    note();
    // SAFETY: forwards the caller's arguments to glibc's malloc.
    unsafe { __libc_malloc(size) }
}

/// # Safety
/// The C `calloc` contract.
#[no_mangle]
pub unsafe extern "C" fn calloc(n: usize, size: usize) -> *mut c_void {
    note();
    // SAFETY: as for malloc.
    unsafe { __libc_calloc(n, size) }
}

/// # Safety
/// The C `realloc` contract.
#[no_mangle]
pub unsafe extern "C" fn realloc(p: *mut c_void, size: usize) -> *mut c_void {
    note();
    // SAFETY: `p` came from this glibc allocator (every allocation does).
    unsafe { __libc_realloc(p, size) }
}

/// # Safety
/// The C `memalign` contract.
#[no_mangle]
pub unsafe extern "C" fn memalign(align: usize, size: usize) -> *mut c_void {
    note();
    // SAFETY: as for malloc.
    unsafe { __libc_memalign(align, size) }
}

/// # Safety
/// The C `aligned_alloc` contract.
#[no_mangle]
pub unsafe extern "C" fn aligned_alloc(align: usize, size: usize) -> *mut c_void {
    note();
    // SAFETY: as for malloc.
    unsafe { __libc_memalign(align, size) }
}

/// # Safety
/// The POSIX `posix_memalign` contract.
#[no_mangle]
pub unsafe extern "C" fn posix_memalign(out: *mut *mut c_void, align: usize, size: usize) -> i32 {
    note();
    if align < std::mem::size_of::<usize>() || !align.is_power_of_two() {
        return libc::EINVAL;
    }
    // SAFETY: as for malloc; `out` is the caller's valid pointer.
    let p = unsafe { __libc_memalign(align, size) };
    if p.is_null() {
        return libc::ENOMEM;
    }
    // SAFETY: the caller passes a writable `void **`.
    unsafe { *out = p };
    0
}

/// Heap allocations made by this thread while `f` runs.
pub fn count<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = COUNT.load(Ordering::Relaxed);
    ARMED.with(|a| a.set(true));
    let r = f();
    ARMED.with(|a| a.set(false));
    (COUNT.load(Ordering::Relaxed) - before, r)
}
