//! Build script of `coray-sys`.
//!
//! 1. Bindings: with the default feature `buildtime_bindgen`, bindgen generates
//!    `OUT_DIR/bindings.rs` from `coray.h`; without it, the checked-in
//!    `src/bindings_pregenerated.rs` (made by `regenerate_bindings.sh`) is copied there.
//! 2. Linking: the library directory comes from, in this order,
//!    `CORAY_LIB_DIR`; pkg-config `coray`; the repository's `build/release` if
//!    `libcoray.so` exists there; else the library is built from the repository root
//!    with the `cmake` crate. The directory is linked with an rpath and exported to
//!    dependent build scripts as `DEP_CORAY_LIB_DIR` (the `coray` crate adds the rpath
//!    to its own tests and examples from it).
//!
//! Header directory: `CORAY_INCLUDE_DIR`, else `<repo>/include/c_api`.

use std::env;
use std::path::{Path, PathBuf};

const LIB_FILE: &str = "libcoray.so";

fn env_path(name: &str) -> Option<PathBuf> {
    println!("cargo:rerun-if-env-changed={name}");
    env::var_os(name).filter(|v| !v.is_empty()).map(PathBuf::from)
}

fn repo_root() -> PathBuf {
    // bindings/rust/coray-sys -> repository root
    let manifest = PathBuf::from(env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    manifest.join("../../..")
}

fn main() {
    let root = repo_root();
    let include_dir = env_path("CORAY_INCLUDE_DIR").unwrap_or_else(|| root.join("include/c_api"));
    let header = include_dir.join("coray.h");
    println!("cargo:rerun-if-changed={}", header.display());
    println!("cargo:rerun-if-changed=src/bindings_pregenerated.rs");
    println!("cargo:include={}", include_dir.display());

    let out_dir = PathBuf::from(env::var("OUT_DIR").expect("OUT_DIR"));
    write_bindings(&header, &include_dir, &out_dir.join("bindings.rs"));

    let lib_dir = find_library(&root, &out_dir);
    println!("cargo:rustc-link-search=native={}", lib_dir.display());
    println!("cargo:rustc-link-lib=dylib=coray");
    println!("cargo:rustc-link-arg=-Wl,-rpath,{}", lib_dir.display());
    // Read by dependents' build scripts as DEP_CORAY_LIB_DIR.
    println!("cargo:lib_dir={}", lib_dir.display());
}

/// The directory holding libcoray.so, following the order in the module docs.
fn find_library(root: &Path, out_dir: &Path) -> PathBuf {
    if let Some(dir) = env_path("CORAY_LIB_DIR") {
        if !dir.join(LIB_FILE).exists() {
            println!("cargo:warning=CORAY_LIB_DIR={} has no {LIB_FILE}", dir.display());
        }
        return canonical(&dir);
    }
    // pkg-config reads PKG_CONFIG_PATH and friends and emits its own rerun lines.
    if let Ok(lib) = pkg_config::Config::new()
        .atleast_version("0.1")
        .cargo_metadata(false)
        .env_metadata(true)
        .probe("coray")
    {
        if let Some(dir) = lib.link_paths.iter().find(|d| d.join(LIB_FILE).exists()) {
            return canonical(dir);
        }
    }
    let release = root.join("build/release");
    println!("cargo:rerun-if-changed={}", release.join(LIB_FILE).display());
    if release.join(LIB_FILE).exists() {
        return canonical(&release);
    }
    build_with_cmake(root, out_dir)
}

fn build_with_cmake(root: &Path, _out_dir: &Path) -> PathBuf {
    let dst = cmake::Config::new(root)
        .profile("Release")
        .define("CORAY_BUILD_TESTS", "OFF")
        .define("CORAY_BUILD_BENCH", "OFF")
        .build();
    for sub in ["lib", "lib64", "lib/x86_64-linux-gnu"] {
        let dir = dst.join(sub);
        if dir.join(LIB_FILE).exists() {
            return dir;
        }
    }
    panic!("coray-sys: the CMake build in {} installed no {LIB_FILE}", dst.display());
}

fn canonical(dir: &Path) -> PathBuf {
    dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf())
}

#[cfg(feature = "buildtime_bindgen")]
fn write_bindings(header: &Path, include_dir: &Path, out: &Path) {
    let bindings = bindgen::Builder::default()
        .header(header.to_string_lossy())
        .clang_arg(format!("-I{}", include_dir.display()))
        .allowlist_function("coray_.*")
        .allowlist_type("Coray.*")
        .allowlist_var("CORAY_.*")
        // Enums become integer type aliases plus constants: a value this crate does
        // not know (a newer library) is then never undefined behaviour.
        .default_enum_style(bindgen::EnumVariation::Consts)
        .prepend_enum_name(false)
        .derive_default(true)
        .derive_copy(true)
        .derive_debug(true)
        .derive_partialeq(true)
        .layout_tests(true)
        .generate_comments(true)
        .size_t_is_usize(true)
        .use_core()
        .parse_callbacks(Box::new(bindgen::CargoCallbacks::new()))
        .generate()
        .expect("bindgen failed on coray.h");
    bindings.write_to_file(out).expect("cannot write bindings.rs");
    warn_if_pregenerated_is_stale(out);
}

/// Warns when src/bindings_pregenerated.rs differs from what bindgen made now.
#[cfg(feature = "buildtime_bindgen")]
fn warn_if_pregenerated_is_stale(generated: &Path) {
    let manifest = PathBuf::from(env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    let pregenerated = std::fs::read_to_string(manifest.join("src/bindings_pregenerated.rs")).unwrap_or_default();
    let body = pregenerated.split_once('\n').map_or("", |(_, rest)| rest);
    if std::fs::read_to_string(generated).unwrap_or_default() != body {
        println!("cargo:warning=coray-sys: src/bindings_pregenerated.rs is stale; run coray-sys/regenerate_bindings.sh");
    }
}

#[cfg(not(feature = "buildtime_bindgen"))]
fn write_bindings(_header: &Path, _include_dir: &Path, out: &Path) {
    let manifest = PathBuf::from(env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    std::fs::copy(manifest.join("src/bindings_pregenerated.rs"), out)
        .expect("cannot copy src/bindings_pregenerated.rs");
}
