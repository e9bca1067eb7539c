//! Adds an rpath to libcoray's directory (found by coray-sys, passed as
//! DEP_CORAY_LIB_DIR when it links libcoray.so) to this crate's tests, examples and
//! doctests, so they run without LD_LIBRARY_PATH. `cargo:rustc-link-arg` only reaches
//! the package that emits it, hence this script. A static libcoray (feature `bundled`,
//! or CORAY_STATIC=1) needs nothing at run time, and coray-sys then passes no directory.
fn main() {
    println!("cargo:rerun-if-env-changed=DEP_CORAY_LIB_DIR");
    if let Ok(dir) = std::env::var("DEP_CORAY_LIB_DIR") {
        println!("cargo:rustc-link-arg=-Wl,-rpath,{dir}");
    }
}
