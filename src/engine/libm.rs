//! The C math library's functions where Rust's own differ from it, so that sablier rounds as `lmp` does.
//!
//! Rust's `f64::cbrt` does not reach the system libm: the standard library's `cbrt` symbol is resolved inside
//! the binary to compiler-builtins' port of musl's cube root, which differs from glibc's by an ulp for about
//! half of all inputs. LAMMPS calls glibc's `cbrt` for JKR's contact radius at every contact and step, so the
//! difference showed as a 1-ulp force after a few steps and then chaos (tests/contact_models_lmp.rs, the JKR rows).
//! `sqrt` is an instruction, and `pow`, `exp`, `sin`, ... already link to glibc, so only `cbrt` is here.

use std::sync::OnceLock;

type Unary = unsafe extern "C" fn(f64) -> f64;

static CBRT: OnceLock<Unary> = OnceLock::new();

/// C's `cbrt` from the system libm (glibc's on Linux), or Rust's where no libm can be opened.
#[inline]
pub fn cbrt(x: f64) -> f64 {
    let f = CBRT.get_or_init(|| system("cbrt").unwrap_or(rust_cbrt));
    // SAFETY: `f` is libm's `double cbrt(double)` (or Rust's), which reads no memory.
    unsafe { f(x) }
}

unsafe extern "C" fn rust_cbrt(x: f64) -> f64 {
    x.cbrt()
}

/// The function `name` of the C library's libm, looked up once.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn system(name: &str) -> Option<Unary> {
    let symbol = std::ffi::CString::new(name).ok()?;
    // SAFETY: dlopen and dlsym are given NUL-terminated strings; libm.so.6 is the soname glibc has had since
    // 1997, already loaded by the binary's own links (pow, exp ...), so this only takes a reference to it.
    unsafe {
        let handle = libc::dlopen(c"libm.so.6".as_ptr(), libc::RTLD_NOW);
        if handle.is_null() {
            return None;
        }
        let f = libc::dlsym(handle, symbol.as_ptr());
        // SAFETY: the symbol of that name in libm is `double name(double)`.
        (!f.is_null()).then(|| std::mem::transmute::<*mut libc::c_void, Unary>(f))
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn system(_name: &str) -> Option<Unary> {
    None
}

#[cfg(test)]
mod tests {
    /// Values where compiler-builtins' cube root and glibc's differ by one ulp (found by a sweep); glibc's is the
    /// second. Checked against a C program compiled with g++ -O2 (`cbrt` of <cmath>).
    #[test]
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    fn cbrt_is_glibcs() {
        assert_eq!(super::cbrt(2.110056307632518), 1.2826200215490202);
        assert_ne!(2.110056307632518f64.cbrt(), 1.2826200215490202, "Rust's cbrt now agrees with glibc's: this module can go");
    }
}
