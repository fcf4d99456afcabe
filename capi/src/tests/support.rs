//! Helpers for the tests that call the C ABI from Rust.

use crate::{gr_last_error_message, GR_OK};
use std::ffi::{c_char, CStr};
use std::ptr::null_mut;

/// The calling thread's last error message, through the ABI's size-query convention.
pub(crate) fn message() -> String {
    let mut n = 0usize;
    assert_eq!(
        unsafe { gr_last_error_message(null_mut(), 0, &mut n) },
        GR_OK
    );
    let mut buf = vec![0 as c_char; n];
    assert_eq!(
        unsafe { gr_last_error_message(buf.as_mut_ptr(), n, &mut n) },
        GR_OK
    );
    unsafe { CStr::from_ptr(buf.as_ptr()) }
        .to_string_lossy()
        .into_owned()
}

/// Asserts a call succeeded, showing the library's message otherwise.
pub(crate) fn ok(st: i32) {
    assert_eq!(st, GR_OK, "status {st}: {}", message());
}
