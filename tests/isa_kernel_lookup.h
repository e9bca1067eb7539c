// The device kernel tables (render/isa_kernels.h) as the suites and benches name their
// ISAs ("scalar", "sse4", "avx2", "avx512"): lookups by name, null where the CPU does
// not run the ISA. The library itself takes its table once, at device creation.
#pragma once
#include "render/isa_kernels.h"
#include "render/renderer.h"
#include "simd/cpu_isa.h"

// null: the widest ISA the CPU runs (a device's default).
inline const coray::IsaKernels* isa_kernels_named(const char* name) {
  if (!name) return coray::isa_kernels(coray::cpu_best_isa());
  CorayIsa isa;
  return coray::isa_from_name(name, &isa) ? coray::isa_kernels(isa) : nullptr;
}

// One family's table of the ISA named `name`, or null.
template <class Table>
const Table* family_kernels(const char* name, const Table* coray::IsaKernels::*family) {
  const coray::IsaKernels* k = isa_kernels_named(name);
  return k ? k->*family : nullptr;
}

// The table a device takes by default: the widest ISA the CPU runs.
inline const coray::IsaKernels& best_isa_kernels() { return *coray::isa_kernels(coray::cpu_best_isa()); }

// Render options with that default table (a device's defaults).
inline coray::RenderOptions best_render_options() {
  coray::RenderOptions options;
  options.kernels = &best_isa_kernels();
  return options;
}
