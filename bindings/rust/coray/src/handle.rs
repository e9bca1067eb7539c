//! Shared plumbing of the handle types: `Clone` = `coray_retain`, `Drop` =
//! `coray_release`, `as_raw`, `Debug`.

use std::ffi::CString;
use std::path::Path;
use std::sync::{Mutex, MutexGuard};

use crate::error::{Error, Result, Status};

/// Locks a mutex, ignoring poisoning (the guarded data stays consistent: it is only
/// replaced after a successful C call).
pub(crate) fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// A path as the NUL-terminated bytes the C library opens.
pub(crate) fn path_cstring(path: &Path) -> Result<CString> {
    #[cfg(unix)]
    let bytes = {
        use std::os::unix::ffi::OsStrExt;
        path.as_os_str().as_bytes().to_vec()
    };
    #[cfg(not(unix))]
    let bytes = path
        .to_str()
        .ok_or_else(|| Error::new(Status::InvalidArgument, format!("path {} is not UTF-8", path.display())))?
        .as_bytes()
        .to_vec();
    CString::new(bytes)
        .map_err(|_| Error::new(Status::InvalidArgument, format!("path {} contains a NUL byte", path.display())))
}

/// An optional name (of in-memory file data, for parse messages) as NUL-terminated
/// bytes; `None` stays `None` (passed as NULL).
pub(crate) fn optional_name_cstring(name: Option<&str>) -> Result<Option<CString>> {
    name.map(|n| {
        CString::new(n).map_err(|_| Error::new(Status::InvalidArgument, format!("name {n:?} contains a NUL byte")))
    })
    .transpose()
}

/// Implements `Clone`, `Drop`, `Debug` and `as_raw` for a handle struct with the
/// fields `raw: NonNull<Impl>`, `state: Arc<_>` and `device: Arc<DeviceShared>`.
macro_rules! handle_impls {
    ($ty:ident, $raw:ty, $what:literal) => {
        impl $ty {
            #[doc = concat!("The raw `", stringify!($raw), "` handle, borrowed (for calls through `coray-sys`).")]
            pub fn as_raw(&self) -> $raw {
                self.raw.as_ptr()
            }
        }

        impl Clone for $ty {
            /// Adds a reference to the same object (`coray_retain`). Clones share the
            /// object: a change through one is seen by all.
            fn clone(&self) -> Self {
                // SAFETY: live handle.
                let status = unsafe { coray_sys::coray_retain(self.raw.as_ptr().cast()) };
                assert_eq!(status, coray_sys::CORAY_OK, concat!("coray_retain of a live ", $what, " failed"));
                $ty { raw: self.raw, state: self.state.clone(), device: self.device.clone() }
            }
        }

        impl Drop for $ty {
            fn drop(&mut self) {
                // SAFETY: we own one reference of a live handle.
                let status = unsafe { coray_sys::coray_release(self.raw.as_ptr().cast()) };
                debug_assert_eq!(status, coray_sys::CORAY_OK, concat!("coray_release of a ", $what, " failed"));
            }
        }

        impl std::fmt::Debug for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.debug_struct(stringify!($ty)).field("raw", &self.raw).finish()
            }
        }
    };
}
pub(crate) use handle_impls;
