//! build.rs links `libcoray.a` (feature `bundled`, or `CORAY_STATIC=1`) followed by a
//! fixed list of pkg-config modules (`STATIC_DEPENDENCIES`). This test checks that list
//! against what a built `libcoray.so` really needs (its NEEDED entries, which CMake
//! derived from the library's link dependencies): a dependency the CMakeLists gains
//! and build.rs does not name fails here, not at a user's link step.
//!
//! Needs `CORAY_LIB_DIR` with a `libcoray.so` (run_tests.sh sets it), `readelf` and
//! `pkg-config`; without `CORAY_LIB_DIR` it fails and says so.

use std::collections::BTreeSet;
use std::path::PathBuf;
use std::process::Command;

/// Libraries that are not link dependencies of libcoray.a's own: the C and C++
/// runtimes (Rust's std links libc, libm, libgcc_s; build.rs adds libstdc++).
const RUNTIME: &[&str] = &["c", "m", "gcc_s", "stdc++", "pthread", "dl", "rt"];

fn run(program: &str, args: &[&str]) -> String {
    let output = Command::new(program)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {program}: {e}"));
    assert!(output.status.success(), "{program} {args:?} failed: {}", String::from_utf8_lossy(&output.stderr));
    String::from_utf8(output.stdout).expect("utf-8 output")
}

/// `libtbb.so.12` -> `tbb`, `libOpenEXR-3_1.so.30` -> `OpenEXR-3_1`.
fn link_name(soname: &str) -> Option<&str> {
    let stem = soname.strip_prefix("lib")?;
    Some(&stem[..stem.find(".so")?])
}

#[test]
fn static_dependencies_cover_the_shared_library_needs() {
    let dir = std::env::var_os("CORAY_LIB_DIR").map(PathBuf::from).expect(
        "CORAY_LIB_DIR must name a directory with libcoray.so (bindings/rust/run_tests.sh sets it)",
    );
    let library = dir.join("libcoray.so");
    let dynamic = run("readelf", &["-d", library.to_str().unwrap()]);
    let needed: BTreeSet<&str> = dynamic
        .lines()
        .filter(|line| line.contains("(NEEDED)"))
        .filter_map(|line| line.split('[').nth(1)?.split(']').next())
        .filter(|soname| !soname.starts_with("ld-linux"))
        .filter_map(link_name)
        .filter(|name| !RUNTIME.contains(name))
        .collect();
    assert!(!needed.is_empty(), "no NEEDED entries read from {}", library.display());

    let modules: Vec<&str> = env!("CORAY_SYS_STATIC_DEPENDENCIES").split_whitespace().collect();
    let mut args = vec!["--libs-only-l"];
    args.extend(&modules);
    let linked = run("pkg-config", &args);
    let linked: BTreeSet<&str> = linked.split_whitespace().filter_map(|flag| flag.strip_prefix("-l")).collect();
    let missing: Vec<&&str> = needed.iter().filter(|name| !linked.contains(**name)).collect();
    assert!(
        missing.is_empty(),
        "libcoray.so needs {missing:?}, which build.rs's STATIC_DEPENDENCIES ({modules:?} -> {linked:?}) do not link: add their pkg-config modules there"
    );
}
