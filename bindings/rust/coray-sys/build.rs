//! Build script of `coray-sys`: the bindings, then the library.
//!
//! Bindings (`OUT_DIR/bindings.rs`): the checked-in `src/bindings_pregenerated.rs`
//! (made by `regenerate_bindings.sh`); with the feature `buildtime_bindgen`, bindgen
//! generates them from `coray.h` (`CORAY_INCLUDE_DIR`, else the packaged
//! `libcoray/include`).
//!
//! Library:
//! - feature `bundled`: CMake builds `libcoray.a` from the sources packaged in
//!   `libcoray/` into `OUT_DIR`; it is linked statically, and the libraries it needs
//!   (`STATIC_DEPENDENCIES`, libstdc++) dynamically from the system's default paths, so
//!   a binary runs with no variables set.
//! - otherwise (`system`): `CORAY_LIB_DIR`, else pkg-config `coray`, else `-lcoray`
//!   from the linker's default paths (with a warning). `CORAY_STATIC=1` links the
//!   `libcoray.a` found there statically (plus `STATIC_DEPENDENCIES`) instead of
//!   `libcoray.so`. A shared library's directory gets an rpath in this crate's own
//!   tests, and is passed to dependents' build scripts as `DEP_CORAY_LIB_DIR` (cargo
//!   gives link arguments to no other package's binaries: see the README).
//!
//! Metadata for dependents' build scripts: `DEP_CORAY_INCLUDE` (the header directory),
//! `DEP_CORAY_LIB_DIR` (only when `libcoray.so` is linked), `DEP_CORAY_STATIC` (1 when
//! `libcoray.a` is linked).

use std::env;
use std::path::{Path, PathBuf};

/// What `libcoray.a` needs at link time after it: the pkg-config module of each
/// dependency of the CMake target `coray` (TBB::tbb, OpenEXR::OpenEXR,
/// tinyobjloader::tinyobjloader; nlohmann_json and tinygltf are header-only), and the
/// libraries to name where that module has no `.pc` file. `tests/static_dependencies.rs`
/// checks this list against the NEEDED entries of a built `libcoray.so`.
const STATIC_DEPENDENCIES: &[(&str, &[&str])] = &[
    ("tbb", &["tbb"]),
    ("OpenEXR", &["OpenEXR", "OpenEXRUtil", "OpenEXRCore", "Iex", "IlmThread", "Imath"]),
    ("tinyobjloader", &["tinyobjloader"]),
];
/// Linked after those: the C++ runtime (Rust's std already links libm, libpthread, libc).
const STATIC_RUNTIME: &[&str] = &["stdc++"];

fn main() {
    let manifest_dir = PathBuf::from(env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    let out_dir = PathBuf::from(env::var("OUT_DIR").expect("OUT_DIR"));
    let packaged = manifest_dir.join("libcoray");

    let include_dir = env_path("CORAY_INCLUDE_DIR").unwrap_or_else(|| packaged.join("include"));
    println!("cargo:include={}", include_dir.display());
    write_bindings(&manifest_dir, &include_dir, &out_dir.join("bindings.rs"));

    // The tests read these to check and report how the library was linked.
    println!(
        "cargo:rustc-env=CORAY_SYS_STATIC_DEPENDENCIES={}",
        STATIC_DEPENDENCIES.iter().map(|(module, _)| *module).collect::<Vec<_>>().join(" ")
    );
    if cfg!(feature = "bundled") {
        if cfg!(feature = "system") {
            println!("cargo:warning=coray-sys: features `bundled` and `system` are both on; `bundled` wins (coray's default is `bundled`: depend on it with default-features = false for `system`)");
        }
        if env::var_os("CORAY_LIB_DIR").is_some() {
            println!("cargo:warning=coray-sys: CORAY_LIB_DIR is ignored with the feature `bundled`");
        }
        let lib_dir = build_bundled(&packaged, &out_dir);
        link_static(&lib_dir);
    } else {
        link_system();
    }
}

fn env_path(name: &str) -> Option<PathBuf> {
    println!("cargo:rerun-if-env-changed={name}");
    env::var_os(name).filter(|v| !v.is_empty()).map(PathBuf::from)
}

fn env_flag(name: &str) -> bool {
    println!("cargo:rerun-if-env-changed={name}");
    matches!(env::var(name).as_deref(), Ok("1" | "ON" | "on" | "true" | "yes"))
}

// ---------------------------------------------------------------------------
// Bindings

#[cfg(not(feature = "buildtime_bindgen"))]
fn write_bindings(manifest_dir: &Path, _include_dir: &Path, out: &Path) {
    let pregenerated = manifest_dir.join("src/bindings_pregenerated.rs");
    println!("cargo:rerun-if-changed={}", pregenerated.display());
    std::fs::copy(&pregenerated, out).expect("cannot copy src/bindings_pregenerated.rs");
}

/// bindgen's options; `regenerate_bindings.sh` writes the same output (plus one header
/// line) to `src/bindings_pregenerated.rs`, and `regenerate_bindings.sh --check` fails
/// when that file differs from what this makes.
#[cfg(feature = "buildtime_bindgen")]
fn write_bindings(_manifest_dir: &Path, include_dir: &Path, out: &Path) {
    let header = include_dir.join("coray/coray.h");
    println!("cargo:rerun-if-changed={}", header.display());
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
        .generate()
        .expect("bindgen failed on coray.h");
    bindings.write_to_file(out).expect("cannot write bindings.rs");
}

// ---------------------------------------------------------------------------
// Library: bundled

/// Builds `libcoray.a` (CMake target `coray_static`) from `source` into
/// `out_dir/build`; returns that directory. `cargo build -vv` shows CMake's and the
/// build tool's output live.
#[cfg(feature = "bundled")]
fn build_bundled(source: &Path, _out_dir: &Path) -> PathBuf {
    if !source.join("CMakeLists.txt").exists() {
        panic!("coray-sys: feature `bundled`: no CMakeLists.txt in {}", source.display());
    }
    println!("cargo:rerun-if-changed={}", source.display());
    println!("cargo:rerun-if-env-changed=CMAKE_GENERATOR");
    println!(
        "coray-sys: building libcoray.a from {} (about 100 C++ files: minutes; output follows)",
        source.display()
    );
    let mut config = cmake::Config::new(source);
    config
        .profile("Release")
        // The project's own flags (-O3, PIC, visibility); not cc's defaults (-g etc.).
        .no_default_flags(true)
        .define("CORAY_BUILD_STATIC", "ON")
        .define("CORAY_BUILD_TESTS", "OFF")
        .define("CORAY_BUILD_BENCH", "OFF")
        .define("CORAY_BUILD_CLI", "OFF")
        .build_target("coray_static");
    if env::var_os("CMAKE_GENERATOR").is_none() && program_exists("ninja") {
        // One line per file ("[12/104] Building CXX object ...") under -vv.
        config.generator("Ninja");
    }
    let started = std::time::Instant::now();
    let dst = config.build();
    let lib_dir = dst.join("build");
    if !lib_dir.join("libcoray.a").exists() {
        panic!("coray-sys: the CMake build in {} made no libcoray.a", lib_dir.display());
    }
    println!("coray-sys: built {} in {:.0} s", lib_dir.join("libcoray.a").display(), started.elapsed().as_secs_f64());
    lib_dir
}

#[cfg(not(feature = "bundled"))]
fn build_bundled(_source: &Path, _out_dir: &Path) -> PathBuf {
    unreachable!("only called with the feature `bundled`")
}

#[cfg(feature = "bundled")]
fn program_exists(name: &str) -> bool {
    env::var_os("PATH").is_some_and(|paths| env::split_paths(&paths).any(|dir| dir.join(name).is_file()))
}

// ---------------------------------------------------------------------------
// Library: system

fn link_system() {
    let want_static = env_flag("CORAY_STATIC");
    let file = if want_static { "libcoray.a" } else { "libcoray.so" };
    if let Some(dir) = env_path("CORAY_LIB_DIR") {
        if !dir.join(file).exists() {
            println!("cargo:warning=coray-sys: CORAY_LIB_DIR={} has no {file}", dir.display());
        }
        return link_found(&canonical(&dir), want_static);
    }
    // pkg-config reads PKG_CONFIG_PATH and friends and prints their rerun lines.
    match pkg_config::Config::new()
        .atleast_version("0.1")
        .cargo_metadata(false)
        .env_metadata(true)
        .statik(want_static)
        .probe("coray")
    {
        Ok(lib) => match lib.link_paths.iter().find(|dir| dir.join(file).exists()) {
            Some(dir) => link_found(&canonical(dir), want_static),
            None => {
                println!("cargo:warning=coray-sys: pkg-config coray names no directory with {file}; linking -lcoray from the linker's default paths");
                link_default(want_static);
            }
        },
        Err(err) => {
            println!("cargo:warning=coray-sys: no libcoray found (CORAY_LIB_DIR is not set; pkg-config coray: {}); linking -lcoray from the linker's default paths. Enable the feature `bundled` to build it from source.", first_line(&err));
            link_default(want_static);
        }
    }
}

fn link_found(dir: &Path, want_static: bool) {
    if want_static {
        link_static(dir);
        return;
    }
    println!("cargo:rustc-link-search=native={}", dir.display());
    println!("cargo:rustc-link-lib=dylib=coray");
    // Reaches only this package's tests; `coray` adds the same to its own from the
    // metadata below. Other packages' binaries: see the README.
    println!("cargo:rustc-link-arg=-Wl,-rpath,{}", dir.display());
    println!("cargo:lib_dir={}", dir.display());
}

fn link_default(want_static: bool) {
    if want_static {
        println!("cargo:rustc-link-lib=static=coray");
        link_static_dependencies();
    } else {
        println!("cargo:rustc-link-lib=dylib=coray");
    }
}

/// `libcoray.a` from `dir`, then what it needs, dynamically.
fn link_static(dir: &Path) {
    println!("cargo:rustc-link-search=native={}", dir.display());
    println!("cargo:rustc-link-lib=static=coray");
    println!("cargo:static=1");
    link_static_dependencies();
}

fn link_static_dependencies() {
    for (module, fallback) in STATIC_DEPENDENCIES {
        // Emits -L and -l for the module and what it requires (OpenEXR: Imath).
        if let Err(err) = pkg_config::Config::new().cargo_metadata(true).probe(module) {
            println!("cargo:warning=coray-sys: pkg-config {module}: {}; linking {} from the default paths", first_line(&err), fallback.join(", "));
            for lib in *fallback {
                println!("cargo:rustc-link-lib=dylib={lib}");
            }
        }
    }
    for lib in STATIC_RUNTIME {
        println!("cargo:rustc-link-lib=dylib={lib}");
    }
}

/// The first non-empty line of pkg-config's error (the rest repeats its advice).
fn first_line(err: &pkg_config::Error) -> String {
    err.to_string().lines().map(str::trim).find(|line| !line.is_empty()).unwrap_or("failed").to_owned()
}

fn canonical(dir: &Path) -> PathBuf {
    dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf())
}
