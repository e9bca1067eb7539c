# coray — the two set-up commands are `make demo` and `make test`; both bootstrap
# (install what is missing), build, and then render or test.
.PHONY: all bootstrap bootstrap-bench bootstrap-library build demo test test-native sanitize tsan fuzz-build fuzz \
  test-clang bench python install wheel abi-baseline rust-bundled-check clean

JOBS ?= $(shell nproc)
PREFIX ?= $(CURDIR)/build/install

all: build

# `make demo` and `make test` install what the build and tests need; `make bench` adds
# the peers it measures against (Embree, POV-Ray, Blender: tools/bootstrap.sh).
bootstrap:
	@bash tools/bootstrap.sh --no-bench

bootstrap-bench:
	@bash tools/bootstrap.sh

bootstrap-library:
	@bash tools/bootstrap.sh --library

build: bootstrap
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS)

demo: build
	@mkdir -p build/demo
	./build/release/coray render scenes/demo.json -o build/demo/demo.exr --png build/demo/demo.png

# Everything: native CMocka suites (C API, internals, install tree, symbols).
test: build
	@ctest --preset release

test-native: build
	@ctest --preset release -L native

# ASan + UBSan build of the native test suites.
sanitize: bootstrap
	@cmake --preset sanitize >/dev/null
	@cmake --build --preset sanitize -j $(JOBS)
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --preset sanitize

# ThreadSanitizer build (gcc) of the concurrency suites: API calls from many threads
# (commits, queries, renders, error messages, texture wrap changes). Devices default to
# threads=1 in this build: oneTBB's own synchronisation is not instrumented.
TSAN_SUITES := capi_scene_test capi_device_test capi_render_test capi_texture_test
tsan: bootstrap
	@cmake --preset tsan >/dev/null
	@cmake --build --preset tsan -j $(JOBS) --target $(TSAN_SUITES)
	@TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 ctest --preset tsan

# clang build with ASan + UBSan (unity build of the library) and the libFuzzer targets
# of tests/fuzz; `make test-clang` runs the native suites in it, `make fuzz` each fuzz
# target for FUZZ_SECONDS (tests/fuzz/run_fuzz.sh; fails on any finding).
FUZZ_SECONDS ?= 60
fuzz-build: bootstrap
	@cmake --preset fuzz >/dev/null
	@cmake --build --preset fuzz -j $(JOBS)

fuzz: fuzz-build
	@bash tests/fuzz/run_fuzz.sh build/fuzz $(FUZZ_SECONDS)

test-clang: fuzz-build
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --preset fuzz

# The Python binding installed into python3 as a user installs it (the wheel compiles
# libcoray into the package; ccache makes it quick after a build).
python: bootstrap
	@python3 -m pip install --no-deps --force-reinstall -q --disable-pip-version-check ./bindings/python

# A wheel and an sdist under build/python-dist, each installed into a fresh venv and
# checked from another folder; then the wheel repaired to manylinux (auditwheel; needs
# patchelf >= 0.14.5, from pip).
wheel: bootstrap
	@patchelf --version 2>/dev/null | awk '{split($$2, v, "."); exit !(v[1] > 0 || v[2] > 14 || (v[2] == 14 && v[3] >= 5))}' || \
	  python3 -m pip install -q --disable-pip-version-check 'patchelf>=0.14.5'
	@bash bindings/python/check_wheel.sh --repair --sdist build/python-dist

# The Rust crates' `bundled` path end to end (bindings/rust/bundled_check.sh): both crates
# packaged and built from the packages, and a new project's binary run with no variables.
# Builds libcoray from source twice: minutes (bindings/rust/README.md).
rust-bundled-check: bootstrap
	@bash bindings/rust/bundled_check.sh

bench: bootstrap-bench build python
	@bash bench/run_all.sh build/release build/bench

# The library and the `coray` program (no tests or benches), installed into PREFIX: the header
# under include/coray/, libcoray.so, the CMake and pkg-config packages, docs, licences
# and the C examples (share/doc/coray).
install: bootstrap-library
	@cmake -S . -B build/install-lib -G Ninja -DCMAKE_BUILD_TYPE=Release -DCORAY_BUILD_TESTS=OFF \
	  -DCORAY_BUILD_BENCH=OFF >/dev/null
	@cmake --build build/install-lib -j $(JOBS)
	@cmake --install build/install-lib --prefix $(PREFIX)

# Refresh the stored ABI baseline (abi/) from build/release, after checking that
# tests/install/check_abi.sh reports only compatible changes.
abi-baseline: build
	@abidw --headers-dir include/coray --suppressions abi/coray.suppr --no-corpus-path --no-comp-dir-path --no-show-locs \
	  --out-file abi/libcoray.so.0.abi build/release/libcoray.so
	@echo "abi/libcoray.so.0.abi written: commit it with the change that needed it"

clean:
	rm -rf build
