//! `Device`: the root object (`coray_device_create`), its properties and its error
//! callback.

use std::cell::Cell;
use std::collections::HashMap;
use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr::{self, NonNull};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

use coray_sys as sys;

use crate::error::{check, Error, Result, Status};

/// The kernels' instruction set (`CorayIsa`); its value is the native SIMD width.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Isa {
    /// No SIMD: the reference and the baseline (1 lane).
    Scalar,
    /// SSE4.2, 4 lanes.
    Sse4,
    /// AVX2 + FMA, 8 lanes.
    Avx2,
    /// AVX-512 F/DQ/BW/VL, 16 lanes.
    Avx512,
    /// A value this binding does not know.
    Unknown(i64),
}

impl Isa {
    fn from_raw(raw: i64) -> Isa {
        match raw {
            x if x == sys::CORAY_ISA_SCALAR as i64 => Isa::Scalar,
            x if x == sys::CORAY_ISA_SSE4 as i64 => Isa::Sse4,
            x if x == sys::CORAY_ISA_AVX2 as i64 => Isa::Avx2,
            x if x == sys::CORAY_ISA_AVX512 as i64 => Isa::Avx512,
            other => Isa::Unknown(other),
        }
    }

    /// The name used in device config strings (`"avx2"`).
    pub fn name(self) -> &'static str {
        match self {
            Isa::Scalar => "scalar",
            Isa::Sse4 => "sse4",
            Isa::Avx2 => "avx2",
            Isa::Avx512 => "avx512",
            Isa::Unknown(_) => "unknown",
        }
    }
}

type Callback = Box<dyn FnMut(Status, &str) + Send + 'static>;
type Slot = Arc<Mutex<Option<Callback>>>;

/// Error callbacks of live devices, by key. The C device gets the key (not a
/// pointer) as its user_data, so a late call can never reach freed memory.
fn registry() -> &'static Mutex<HashMap<usize, Slot>> {
    static REGISTRY: OnceLock<Mutex<HashMap<usize, Slot>>> = OnceLock::new();
    REGISTRY.get_or_init(|| Mutex::new(HashMap::new()))
}

thread_local! {
    static IN_CALLBACK: Cell<bool> = const { Cell::new(false) };
}

extern "C" fn error_trampoline(user_data: *mut c_void, status: sys::CorayStatus, message: *const c_char) {
    if IN_CALLBACK.with(|c| c.get()) {
        return; // a coray call failing inside the callback: do not re-enter
    }
    IN_CALLBACK.with(|c| c.set(true));
    // Never unwind into C: a panicking callback is stopped here.
    let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let key = user_data as usize;
        let slot = registry().lock().unwrap_or_else(|e| e.into_inner()).get(&key).cloned();
        if let Some(slot) = slot {
            let text = if message.is_null() {
                String::new()
            } else {
                // SAFETY: the message is a NUL-terminated string valid during the callback.
                unsafe { CStr::from_ptr(message) }.to_string_lossy().into_owned()
            };
            let mut guard = slot.lock().unwrap_or_else(|e| e.into_inner());
            if let Some(f) = guard.as_mut() {
                f(Status::from_raw(status), &text);
            }
        }
    }));
    IN_CALLBACK.with(|c| c.set(false));
}

/// Shared by a device's handles and every object made from it: the error callback
/// slot. Dropping the last one removes the callback from the registry.
pub(crate) struct DeviceShared {
    key: usize,
    slot: Slot,
}

impl Drop for DeviceShared {
    fn drop(&mut self) {
        registry().lock().unwrap_or_else(|e| e.into_inner()).remove(&self.key);
    }
}

/// A coray device (`CorayDevice`): it chooses the kernels' ISA and worker threads,
/// and owns everything made from it.
///
/// `Clone` adds a reference (`coray_retain`); `Drop` gives one back (`coray_release`).
/// Objects made from a device keep it alive, so it may be dropped before them.
///
/// ```
/// let device = coray::Device::new("threads=1")?;
/// assert_eq!(device.threads()?, 1);
/// assert!([1, 4, 8, 16].contains(&device.native_width()?));
/// # Ok::<(), coray::Error>(())
/// ```
pub struct Device {
    raw: NonNull<sys::CorayDeviceImpl>,
    pub(crate) shared: Arc<DeviceShared>,
}

// SAFETY: coray.h: objects may be used from any thread (nothing is thread-affine);
// creating objects from a device and reading its properties are documented
// "Thread-safe". The only device call that is not, coray_device_set_error_callback,
// is made once in Device::new before the handle is shared; `set_error_callback`
// only swaps the Rust closure behind a Mutex.
unsafe impl Send for Device {}
// SAFETY: see Send: every `&self` method calls only functions documented thread-safe.
unsafe impl Sync for Device {}

/// Checks the header against the library: same major version, and the library's
/// minor version at least the header's (`coray_version_number()` against
/// `CORAY_VERSION_NUMBER`). [`Device::new`] calls it.
pub fn check_version() -> Result<()> {
    let header = sys::CORAY_VERSION_NUMBER;
    let library = version_number();
    let (hmaj, hmin) = (header / 10000, header / 100 % 100);
    let (lmaj, lmin) = (library / 10000, library / 100 % 100);
    if hmaj != lmaj || lmin < hmin {
        return Err(Error::new(
            Status::Unsupported,
            format!(
                "libcoray {} (version number {library}) does not match the header coray-sys was \
                 built with (version number {header}): need major {hmaj}, minor >= {hmin}",
                version()
            ),
        ));
    }
    Ok(())
}

/// The library's version string (`coray_version()`), e.g. `"0.1.0"`.
pub fn version() -> &'static str {
    // SAFETY: returns a static NUL-terminated string, never NULL.
    unsafe { CStr::from_ptr(sys::coray_version()) }.to_str().unwrap_or("")
}

/// The library's version number (`coray_version_number()`).
pub fn version_number() -> u32 {
    // SAFETY: no preconditions.
    unsafe { sys::coray_version_number() }
}

impl Device {
    /// Creates a device (`coray_device_create`) after checking the library version.
    ///
    /// `config` is `""` for defaults, else comma-separated `key=value` pairs:
    /// `isa=auto|scalar|sse4|avx2|avx512`, `threads=N`, `verbose=0|1|2`.
    ///
    /// ```
    /// let err = coray::Device::new("colour=blue").err().unwrap();
    /// assert_eq!(err.status(), coray::Status::InvalidArgument);
    /// assert!(!err.message().is_empty());
    /// ```
    pub fn new(config: &str) -> Result<Device> {
        check_version()?;
        let config = CString::new(config)
            .map_err(|_| Error::new(Status::InvalidArgument, "config contains a NUL byte"))?;
        let mut raw: sys::CorayDevice = ptr::null_mut();
        // SAFETY: config is NUL-terminated, raw is a valid out pointer.
        check(unsafe { sys::coray_device_create(config.as_ptr(), &mut raw) })?;
        let raw = NonNull::new(raw)
            .ok_or_else(|| Error::new(Status::Internal, "coray_device_create gave NULL"))?;
        static NEXT_KEY: AtomicUsize = AtomicUsize::new(1);
        let key = NEXT_KEY.fetch_add(1, Ordering::Relaxed);
        let slot: Slot = Arc::new(Mutex::new(None));
        registry().lock().unwrap_or_else(|e| e.into_inner()).insert(key, slot.clone());
        let device = Device { raw, shared: Arc::new(DeviceShared { key, slot }) };
        // SAFETY: live handle, not yet shared with any other thread; user_data is a key.
        check(unsafe {
            sys::coray_device_set_error_callback(raw.as_ptr(), Some(error_trampoline), key as *mut c_void)
        })?;
        Ok(device)
    }

    /// Creates a device with the default configuration (`Device::new("")`).
    pub fn with_defaults() -> Result<Device> {
        Device::new("")
    }

    /// The raw handle, borrowed (for calls through `coray-sys`).
    pub fn as_raw(&self) -> sys::CorayDevice {
        self.raw.as_ptr()
    }

    fn property(&self, property: sys::CorayDeviceProperty) -> Result<i64> {
        let mut value = 0i64;
        // SAFETY: live handle, valid out pointer.
        check(unsafe { sys::coray_device_get_property(self.raw.as_ptr(), property, &mut value) })?;
        Ok(value)
    }

    /// The ISA the device chose.
    pub fn isa(&self) -> Result<Isa> {
        self.property(sys::CORAY_DEVICE_PROPERTY_ISA).map(Isa::from_raw)
    }

    /// Lanes of its native packets: 1, 4, 8 or 16.
    pub fn native_width(&self) -> Result<u32> {
        self.property(sys::CORAY_DEVICE_PROPERTY_NATIVE_WIDTH).map(|v| v as u32)
    }

    /// Worker threads it uses.
    pub fn threads(&self) -> Result<u32> {
        self.property(sys::CORAY_DEVICE_PROPERTY_THREADS).map(|v| v as u32)
    }

    /// The ISAs this CPU supports, narrowest first.
    pub fn cpu_isas(&self) -> Result<Vec<Isa>> {
        let bits = self.property(sys::CORAY_DEVICE_PROPERTY_CPU_ISAS)?;
        Ok([(1, Isa::Scalar), (2, Isa::Sse4), (4, Isa::Avx2), (8, Isa::Avx512)]
            .into_iter()
            .filter(|(bit, _)| bits & bit != 0)
            .map(|(_, isa)| isa)
            .collect())
    }

    /// Sets the callback that receives the status and message of every failing call
    /// on this device's objects, on the thread that made the call. Replaces the
    /// previous one. The callback must not make coray calls that fail (they are not
    /// reported to it again) nor change this device's objects.
    ///
    /// The callback is shared by the device's clones. As in C, it stops receiving
    /// errors when the last `Device` handle (clone) is dropped, even though the
    /// objects made from the device keep working; the closure itself is dropped
    /// with the last of those objects, or by [`Device::clear_error_callback`].
    ///
    /// ```
    /// use std::sync::{Arc, Mutex};
    /// let device = coray::Device::with_defaults()?;
    /// let seen = Arc::new(Mutex::new(Vec::new()));
    /// let sink = seen.clone();
    /// device.set_error_callback(move |status, message| {
    ///     sink.lock().unwrap().push((status, message.to_string()));
    /// });
    /// let mut scene = coray::Scene::new(&device)?;
    /// assert!(scene.detach(7).is_err());
    /// assert_eq!(seen.lock().unwrap()[0].0, coray::Status::InvalidArgument);
    /// # Ok::<(), coray::Error>(())
    /// ```
    pub fn set_error_callback<F>(&self, callback: F)
    where
        F: FnMut(Status, &str) + Send + 'static,
    {
        *self.shared.slot.lock().unwrap_or_else(|e| e.into_inner()) = Some(Box::new(callback));
    }

    /// Removes the error callback (dropping the closure).
    pub fn clear_error_callback(&self) {
        let old = self.shared.slot.lock().unwrap_or_else(|e| e.into_inner()).take();
        drop(old);
    }
}

impl Clone for Device {
    fn clone(&self) -> Device {
        // SAFETY: live handle.
        let status = unsafe { sys::coray_retain(self.raw.as_ptr().cast()) };
        assert_eq!(status, sys::CORAY_OK, "coray_retain of a live device failed");
        Device { raw: self.raw, shared: self.shared.clone() }
    }
}

impl Drop for Device {
    fn drop(&mut self) {
        // SAFETY: we own one reference of a live handle.
        let status = unsafe { sys::coray_release(self.raw.as_ptr().cast()) };
        debug_assert_eq!(status, sys::CORAY_OK, "coray_release of a device failed");
    }
}

impl std::fmt::Debug for Device {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Device").field("raw", &self.raw).finish()
    }
}
