//! A shared library opened with dlopen and closed with dlclose on drop.

use crate::error::{Error, Result};
use std::ffi::{c_void, CStr, CString};
use std::os::unix::ffi::OsStrExt;
use std::path::Path;
use std::ptr::NonNull;

pub struct Library {
    handle: NonNull<c_void>,
}

impl Library {
    /// Loads the library at `path` with all symbols bound now and kept local.
    pub fn open(path: &Path) -> Result<Self> {
        let c_path = CString::new(path.as_os_str().as_bytes())
            .map_err(|_| Error::new(format!("{} contains a NUL byte", path.display())))?;
        // SAFETY: `c_path` is a valid NUL-terminated string for the duration of the call.
        let handle = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        NonNull::new(handle)
            .map(|handle| Self { handle })
            .ok_or_else(|| Error::new(format!("dlopen {}: {}", path.display(), last_error())))
    }

    /// The address of `name`, as the function pointer type `F`.
    ///
    /// # Safety
    /// `F` must be an `extern "C"` function pointer type matching the symbol's real signature,
    /// and the result must not be called after this library is dropped.
    pub unsafe fn symbol<F: Copy>(&self, name: &CStr) -> Result<F> {
        assert_eq!(size_of::<F>(), size_of::<*mut c_void>(), "not a function pointer");
        // SAFETY: `handle` is a live dlopen handle and `name` is NUL-terminated. dlerror is called
        // first to clear any stale error, so a later one belongs to this lookup.
        let address = unsafe {
            libc::dlerror();
            libc::dlsym(self.handle.as_ptr(), name.as_ptr())
        };
        if address.is_null() {
            let name = name.to_string_lossy();
            return Err(Error::new(format!("dlsym {name}: {}", last_error())));
        }
        // SAFETY: `F` is pointer-sized (checked above) and, per the caller, the symbol's type.
        Ok(unsafe { std::mem::transmute_copy::<*mut c_void, F>(&address) })
    }
}

impl Drop for Library {
    fn drop(&mut self) {
        // SAFETY: `handle` came from dlopen and is closed exactly once; callers must not use
        // symbols past this point (the contract of `symbol`).
        unsafe { libc::dlclose(self.handle.as_ptr()) };
    }
}

/// The message of the last dl* failure on this thread.
fn last_error() -> String {
    // SAFETY: dlerror returns NULL or a NUL-terminated string valid until the next dl* call,
    // which is copied out immediately.
    unsafe {
        let message = libc::dlerror();
        if message.is_null() {
            "unknown error".into()
        } else {
            CStr::from_ptr(message).to_string_lossy().into_owned()
        }
    }
}
