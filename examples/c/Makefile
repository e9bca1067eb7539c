# The C examples, built against an installed coray through pkg-config:
#   PKG_CONFIG_PATH=/path/to/prefix/lib/pkgconfig make -C examples/c
# (no PKG_CONFIG_PATH needed when coray is installed in a standard prefix).
CC ?= cc
CFLAGS ?= -O2
CORAY_CFLAGS := $(shell pkg-config --cflags coray)
CORAY_LIBS := $(shell pkg-config --libs coray)
# Run the programs without LD_LIBRARY_PATH wherever the library is installed.
CORAY_RPATH := -Wl,-rpath,$(shell pkg-config --variable=libdir coray)

all: first_program render_scene

%: %.c
	$(CC) -std=c99 -Wall -Wextra $(CFLAGS) $(CORAY_CFLAGS) $< -o $@ $(CORAY_LIBS) $(CORAY_RPATH) -lm

clean:
	rm -f first_program render_scene

.PHONY: all clean
