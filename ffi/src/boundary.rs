//! The guard every exported function runs inside: a panic never unwinds into C (hosted builds
//! catch it and return `STRATO_STATUS_PANIC`; bare-metal builds are built with panic = abort and
//! trap), NULL pointers are refused before anything is read, and results are written through
//! out-pointers only once the call has succeeded.

/// The value an exported function returns when its body panicked.
#[cfg(feature = "std")]
pub(crate) trait OnPanic {
    fn on_panic() -> Self;
}

#[cfg(feature = "std")]
impl OnPanic for crate::status::strato_status {
    fn on_panic() -> Self {
        crate::status::strato_status::Panic
    }
}

#[cfg(feature = "std")]
impl OnPanic for () {
    fn on_panic() -> Self {}
}

#[cfg(feature = "std")]
impl OnPanic for usize {
    fn on_panic() -> Self {
        0
    }
}

#[cfg(feature = "std")]
impl OnPanic for *const core::ffi::c_char {
    fn on_panic() -> Self {
        c"internal error (panic)".as_ptr()
    }
}

/// Runs the body with unwinding caught. `return` inside the body returns from the guarded call.
#[cfg(feature = "std")]
macro_rules! boundary {
    ($($body:tt)*) => {
        match ::std::panic::catch_unwind(::std::panic::AssertUnwindSafe(|| { $($body)* })) {
            Ok(value) => value,
            Err(_) => $crate::boundary::OnPanic::on_panic(),
        }
    };
}

/// Without std there is nothing to unwind to: the build aborts on panic (the panic handler in
/// lib.rs traps), so the body runs as it is. The closure keeps `return` meaning the same.
#[cfg(not(feature = "std"))]
macro_rules! boundary {
    ($($body:tt)*) => {{
        #[allow(clippy::redundant_closure_call)]
        let value = (|| { $($body)* })();
        value
    }};
}

/// The value of an `Ok`, or return the status of an `Err` from the guarded function.
macro_rules! try_status {
    ($result:expr) => {
        match $result {
            Ok(value) => value,
            Err(status) => return status,
        }
    };
}

/// `&T` from a `*const T` (not a handle), or return `STRATO_STATUS_NULL_ARGUMENT`.
macro_rules! try_ref {
    ($ptr:expr) => {
        $crate::boundary::try_status!($crate::boundary::non_null(unsafe { $ptr.as_ref() }))
    };
}

/// An out-pointer checked for NULL (written later, on success only), or return
/// `STRATO_STATUS_NULL_ARGUMENT`.
macro_rules! try_out {
    ($ptr:expr) => {{
        let p = $ptr;
        if p.is_null() {
            return $crate::status::strato_status::NullArgument;
        }
        p
    }};
}

/// The value behind a handle pointer (see [`crate::handle`]), or return
/// `STRATO_STATUS_NULL_ARGUMENT`.
macro_rules! try_handle {
    ($ptr:expr) => {
        $crate::boundary::try_status!($crate::boundary::non_null(unsafe { $crate::handle::get($ptr) }))
    };
}

/// `&T` from a `*const T` to a config struct (see [`config_ref`]), or return
/// `STRATO_STATUS_NULL_ARGUMENT` / `STRATO_STATUS_VERSION_MISMATCH`.
macro_rules! try_config {
    ($ptr:expr) => {
        $crate::boundary::try_status!(unsafe { $crate::boundary::config_ref($ptr) })
    };
}

/// The value behind a handle pointer, mutably, or return `STRATO_STATUS_NULL_ARGUMENT`.
macro_rules! try_handle_mut {
    ($ptr:expr) => {
        $crate::boundary::try_status!($crate::boundary::non_null(unsafe { $crate::handle::get_mut($ptr) }))
    };
}

/// The six doubles behind a `const double *`, or return `STRATO_STATUS_NULL_ARGUMENT`.
macro_rules! try_vec6 {
    ($ptr:expr) => {
        $crate::boundary::try_status!($crate::boundary::non_null(unsafe { $crate::boundary::read_vec6($ptr) }))
    };
}

/// The three doubles behind a `const double *`, or return `STRATO_STATUS_NULL_ARGUMENT`.
macro_rules! try_vec3 {
    ($ptr:expr) => {
        $crate::boundary::try_status!($crate::boundary::non_null(unsafe { $crate::boundary::read_vec3($ptr) }))
    };
}

/// What a NULL pointer (a `None` from reading it) is refused with.
#[inline]
pub(crate) fn non_null<T>(value: Option<T>) -> Result<T, crate::status::strato_status> {
    value.ok_or(crate::status::strato_status::NullArgument)
}

pub(crate) use {boundary, try_config, try_handle, try_handle_mut, try_out, try_ref, try_status, try_vec3, try_vec6};

/// A config struct whose first field is `size: u32`, the `sizeof` of the struct its header
/// declares (the versioning rule of strato.h).
///
/// # Safety
/// Implementors are `#[repr(C)]` and begin with `size: u32`.
pub(crate) unsafe trait SizedConfig: Sized {
    /// This library's size of the struct, as the size field holds it.
    const SIZE: u32 = {
        assert!(core::mem::size_of::<Self>() <= u32::MAX as usize);
        core::mem::size_of::<Self>() as u32
    };
}

/// The config behind `p` once its size field equals this library's struct size. Only the
/// leading u32 is read before that: a struct of another version may be shorter than ours.
///
/// # Safety
/// `p` is NULL or points to a readable struct that begins with a u32 (every version of a
/// config struct does) and is as large as that u32 says.
pub(crate) unsafe fn config_ref<'a, T: SizedConfig>(p: *const T) -> Result<&'a T, crate::status::strato_status> {
    if p.is_null() {
        return Err(crate::status::strato_status::NullArgument);
    }
    // SAFETY: non-NULL; every version of a config struct begins with its u32 size.
    let size = unsafe { core::ptr::read(p as *const u32) };
    if size != T::SIZE {
        return Err(crate::status::strato_status::VersionMismatch);
    }
    // SAFETY: the caller's struct is this library's struct (same size, by the rule of strato.h).
    Ok(unsafe { &*p })
}

/// Writes `value` to a config out-pointer when the caller's `size` (its `sizeof` of the struct)
/// is this library's, so that a struct of another version is never overrun.
///
/// # Safety
/// `out` is NULL or points to `size` writable bytes.
pub(crate) unsafe fn write_config<T: SizedConfig>(out: *mut T, size: usize, value: T) -> crate::status::strato_status {
    if out.is_null() {
        return crate::status::strato_status::NullArgument;
    }
    if size != T::SIZE as usize {
        return crate::status::strato_status::VersionMismatch;
    }
    // SAFETY: non-NULL, and the caller's struct has this library's size.
    unsafe { out.write(value) };
    crate::status::strato_status::Ok
}

/// Reads six doubles. `None` for NULL.
///
/// # Safety
/// A non-NULL `p` points to six readable, aligned doubles.
#[inline]
pub(crate) unsafe fn read_vec6(p: *const f64) -> Option<strato_core::Vector6> {
    if p.is_null() {
        return None;
    }
    // SAFETY: the caller guarantees six readable doubles behind p.
    let a = unsafe { core::ptr::read(p as *const [f64; 6]) };
    Some(strato_core::Vector6::from(a))
}

/// Reads three doubles. `None` for NULL.
///
/// # Safety
/// A non-NULL `p` points to three readable, aligned doubles.
#[inline]
pub(crate) unsafe fn read_vec3(p: *const f64) -> Option<strato_core::Vector3> {
    if p.is_null() {
        return None;
    }
    // SAFETY: the caller guarantees three readable doubles behind p.
    let a = unsafe { core::ptr::read(p as *const [f64; 3]) };
    Some(strato_core::Vector3::from(a))
}

/// Writes six doubles.
///
/// # Safety
/// `p` is non-NULL and points to six writable, aligned doubles.
#[inline]
pub(crate) unsafe fn write_vec6(p: *mut f64, v: &strato_core::Vector6) {
    let a: [f64; 6] = (*v).into();
    // SAFETY: the caller checked p for NULL and guarantees room for six doubles.
    unsafe { core::ptr::write(p as *mut [f64; 6], a) };
}

/// A value an exported function writes through an out-pointer of type `*mut Target`.
pub(crate) trait Output {
    /// What the out-pointer points to.
    type Target;
    /// Writes the value.
    ///
    /// # Safety
    /// `p` is non-NULL and writable (six doubles for a vector).
    unsafe fn write_to(self, p: *mut Self::Target);
}

impl Output for strato_core::Vector6 {
    type Target = f64;
    unsafe fn write_to(self, p: *mut f64) {
        // SAFETY: as the caller guarantees.
        unsafe { write_vec6(p, &self) }
    }
}

impl Output for strato_core::Vector3 {
    type Target = f64;
    unsafe fn write_to(self, p: *mut f64) {
        let a: [f64; 3] = self.into();
        // SAFETY: as the caller guarantees (three writable doubles).
        unsafe { core::ptr::write(p as *mut [f64; 3], a) };
    }
}

/// Plain values, written as they are.
macro_rules! plain_output {
    ($($t:ty),*) => {$(
        impl Output for $t {
            type Target = Self;
            unsafe fn write_to(self, p: *mut Self) {
                // SAFETY: as the caller guarantees.
                unsafe { p.write(self) }
            }
        }
    )*};
}
plain_output!(f64, i32, crate::metrics::strato_metrics, crate::controller::strato_observer_gains);

/// Writes `value` to `out` if it is one; the status of the outcome.
///
/// # Safety
/// `out` is non-NULL and writable.
pub(crate) unsafe fn write_on_success<T: Output>(
    out: *mut T::Target,
    value: Result<T, crate::status::strato_status>,
) -> crate::status::strato_status {
    let value = try_status!(value);
    // SAFETY: as the caller guarantees.
    unsafe { value.write_to(out) };
    crate::status::strato_status::Ok
}

/// Writes a NUL-terminated copy of `text`, truncated to fit `len` bytes (nothing if `len` is 0).
///
/// # Safety
/// `buf` is non-NULL and points to `len` writable bytes.
pub(crate) unsafe fn write_c_text(buf: *mut core::ffi::c_char, len: usize, text: &str) {
    if len == 0 {
        return;
    }
    let n = text.len().min(len - 1);
    // SAFETY: n + 1 <= len bytes are writable behind buf; the source and buf cannot overlap.
    unsafe {
        core::ptr::copy_nonoverlapping(text.as_ptr(), buf.cast::<u8>(), n);
        *buf.add(n) = 0;
    }
}

/// A fixed-capacity text buffer that formats without allocating (messages are built in the step
/// path too). Output past the capacity is dropped.
pub(crate) struct FixedText<const N: usize> {
    bytes: [u8; N],
    len: usize,
}

impl<const N: usize> FixedText<N> {
    pub(crate) fn new() -> Self {
        Self { bytes: [0; N], len: 0 }
    }
    pub(crate) fn as_str(&self) -> &str {
        // Only whole UTF-8 characters are ever appended (see write_str).
        core::str::from_utf8(&self.bytes[..self.len]).unwrap_or("")
    }
}

impl<const N: usize> core::fmt::Write for FixedText<N> {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        for ch in s.chars() {
            let mut tmp = [0u8; 4];
            let enc = ch.encode_utf8(&mut tmp).as_bytes();
            if self.len + enc.len() > N {
                return Ok(());
            }
            self.bytes[self.len..self.len + enc.len()].copy_from_slice(enc);
            self.len += enc.len();
        }
        Ok(())
    }
}

/// The Display text of `value` (at most N bytes), written to a C buffer of `len` bytes.
///
/// # Safety
/// `buf` is non-NULL and points to `len` writable bytes.
pub(crate) unsafe fn write_display<const N: usize>(
    buf: *mut core::ffi::c_char,
    len: usize,
    value: Option<&dyn core::fmt::Display>,
) {
    use core::fmt::Write;
    let mut text = FixedText::<N>::new();
    if let Some(v) = value {
        let _ = write!(text, "{v}");
    }
    // SAFETY: as the caller guarantees.
    unsafe { write_c_text(buf, len, text.as_str()) };
}

/// Copies `text` into a fixed C char array, NUL-terminated and truncated to fit.
pub(crate) fn fill_c_array<const N: usize>(dst: &mut [core::ffi::c_char; N], text: &str) {
    *dst = [0; N];
    for (d, b) in dst.iter_mut().zip(text.bytes().take(N.saturating_sub(1))) {
        *d = b as core::ffi::c_char;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::status::strato_status;
    use core::fmt::Write;

    fn guarded_panic() -> strato_status {
        boundary! {
            let v: Vec<u8> = Vec::new();
            // An out-of-bounds index stands for any bug in the body.
            let _ = v[usize::MAX / 2];
            strato_status::Ok
        }
    }

    #[test]
    fn a_panic_becomes_the_panic_status() {
        // A panic must never unwind into C: the guard turns it into STRATO_STATUS_PANIC.
        assert_eq!(guarded_panic(), strato_status::Panic);
    }

    #[test]
    fn null_pointers_are_refused_before_use() {
        fn first_of(p: *const f64) -> strato_status {
            boundary! {
                let v = try_vec6!(p);
                if v[0] == 1.0 { strato_status::Ok } else { strato_status::InvalidStep }
            }
        }
        assert_eq!(first_of(core::ptr::null()), strato_status::NullArgument);
        let a = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        assert_eq!(first_of(a.as_ptr()), strato_status::Ok);
    }

    #[test]
    fn text_is_truncated_and_terminated() {
        // Truncation keeps the buffer NUL-terminated: C callers may print it directly.
        let mut buf = [1 as core::ffi::c_char; 5];
        unsafe { write_c_text(buf.as_mut_ptr(), buf.len(), "abcdefgh") };
        assert_eq!(buf.map(|c| c as u8), *b"abcd\0");
        let mut arr = [1 as core::ffi::c_char; 4];
        fill_c_array(&mut arr, "k2");
        assert_eq!(arr.map(|c| c as u8), *b"k2\0\0");
        let mut t = FixedText::<6>::new();
        write!(t, "{}-{}", 12, 3456).unwrap();
        assert_eq!(t.as_str(), "12-345");
    }
}
