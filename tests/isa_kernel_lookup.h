// The device kernel tables (render/isa_kernels.h) and the suites' batch kernel tables
// (kernels/batch_kernels.h) as the suites and benches name their ISAs ("scalar",
// "sse4", "avx2", "avx512"): lookups by name, null where the CPU does not run the ISA.
// The library itself takes its table once, at device creation.
#pragma once
#include "kernels/batch_kernels.h"
#include "render/isa_kernels.h"
#include "render/renderer.h"
#include "simd/cpu_isa.h"

// The ISA called `name`, or for null the widest ISA the CPU runs (a device's default);
// false for an unknown name.
inline bool isa_named(const char* name, CorayIsa* isa) {
  if (name) return coray::isa_from_name(name, isa);
  *isa = coray::cpu_best_isa();
  return true;
}

inline const coray::IsaKernels* isa_kernels_named(const char* name) {
  CorayIsa isa;
  return isa_named(name, &isa) ? coray::isa_kernels(isa) : nullptr;
}

inline const coray::BatchKernels* batch_kernels_named(const char* name) {
  CorayIsa isa;
  return isa_named(name, &isa) ? coray::batch_kernels(isa) : nullptr;
}

// One family's table of the ISA named `name`, or null: a device family
// (&coray::IsaKernels::render) or a batch family (&coray::BatchKernels::texture).
template <class Table>
const Table* family_kernels(const char* name, const Table* coray::IsaKernels::*family) {
  const coray::IsaKernels* k = isa_kernels_named(name);
  return k ? k->*family : nullptr;
}

template <class Table>
const Table* family_kernels(const char* name, const Table coray::BatchKernels::*family) {
  const coray::BatchKernels* k = batch_kernels_named(name);
  return k ? &(k->*family) : nullptr;
}

// The tables a device takes by default: the widest ISA the CPU runs.
inline const coray::IsaKernels& best_isa_kernels() { return *coray::isa_kernels(coray::cpu_best_isa()); }
inline const coray::BatchKernels& best_batch_kernels() { return *coray::batch_kernels(coray::cpu_best_isa()); }

// Render options with that default table (a device's defaults).
inline coray::RenderOptions best_render_options() {
  coray::RenderOptions options;
  options.kernels = &best_isa_kernels();
  return options;
}
