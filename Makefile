# coray — the two set-up commands are `make demo` and `make test`; both bootstrap
# (install what is missing), build, and then render or test.
.PHONY: all bootstrap bootstrap-bench build demo test test-native sanitize bench python install clean

JOBS ?= $(shell nproc)
PREFIX ?= $(CURDIR)/build/install

all: build

# `make demo` and `make test` install what the build and tests need; `make bench` adds
# the peers it measures against (Embree, POV-Ray, Blender: tools/bootstrap.sh).
bootstrap:
	@bash tools/bootstrap.sh --no-bench

bootstrap-bench:
	@bash tools/bootstrap.sh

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

# The Python binding, installed into python3 against build/release.
python: build
	@rm -rf bindings/python/build
	@CORAY_LIBRARY_DIR=$(CURDIR)/build/release CORAY_INCLUDE_DIR=$(CURDIR)/include/c_api \
	  python3 -m pip install --no-build-isolation --no-deps --force-reinstall -q \
	  --disable-pip-version-check bindings/python

bench: bootstrap-bench build python
	@bash bench/run_all.sh build/release build/bench

install: build
	@cmake --install build/release --prefix $(PREFIX)

clean:
	rm -rf build
