#include "simd/cpu_isa.h"

#include <cpuid.h>
#include <cstring>

namespace coray {

namespace {

struct CpuidRegs {
  uint32_t eax = 0, ebx = 0, ecx = 0, edx = 0;
};

CpuidRegs cpuid(uint32_t leaf, uint32_t subleaf = 0) {
  CpuidRegs r;
  if (!__get_cpuid_count(leaf, subleaf, &r.eax, &r.ebx, &r.ecx, &r.edx)) return CpuidRegs{};
  return r;
}

// XCR0: which register states the OS saves (call only when OSXSAVE is set).
uint64_t xgetbv0() {
  uint32_t lo, hi;
  __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
  return (uint64_t(hi) << 32) | lo;
}

bool bit(uint32_t reg, int n) { return (reg >> n) & 1u; }

uint32_t detect_isa_bits() {
  const CpuidRegs l1 = cpuid(1);
  const CpuidRegs l7 = cpuid(0).eax >= 7 ? cpuid(7, 0) : CpuidRegs{};
  const CpuidRegs ext = cpuid(0x80000000u).eax >= 0x80000001u ? cpuid(0x80000001u) : CpuidRegs{};
  uint32_t bits = 1;
  const bool sse4 = bit(l1.ecx, 20) && bit(l1.ecx, 23);  // SSE4.2, POPCNT
  if (!sse4) return bits;
  bits |= 2;
  const bool osxsave = bit(l1.ecx, 27);
  const uint64_t xcr0 = osxsave ? xgetbv0() : 0;
  const bool ymm_state = (xcr0 & 0x6) == 0x6;     // SSE and AVX state
  const bool zmm_state = (xcr0 & 0xE6) == 0xE6;   // + opmask, ZMM0-15 high halves, ZMM16-31
  const bool avx2 = ymm_state && bit(l1.ecx, 28) /* AVX */ && bit(l1.ecx, 12) /* FMA */ &&
                    bit(l1.ecx, 29) /* F16C */ && bit(l7.ebx, 5) /* AVX2 */ && bit(l7.ebx, 3) /* BMI1 */ &&
                    bit(l7.ebx, 8) /* BMI2 */ && bit(ext.ecx, 5) /* LZCNT */;
  if (!avx2) return bits;
  bits |= 4;
  const bool avx512 = zmm_state && bit(l7.ebx, 16) /* F */ && bit(l7.ebx, 17) /* DQ */ &&
                      bit(l7.ebx, 28) /* CD */ && bit(l7.ebx, 30) /* BW */ && bit(l7.ebx, 31) /* VL */;
  if (avx512) bits |= 8;
  return bits;
}

uint32_t isa_bit(CorayIsa isa) {
  switch (isa) {
    case CORAY_ISA_SCALAR: return 1;
    case CORAY_ISA_SSE4: return 2;
    case CORAY_ISA_AVX2: return 4;
    case CORAY_ISA_AVX512: return 8;
    default: return 0;
  }
}

}  // namespace

uint32_t cpu_isa_bits() {
  static const uint32_t bits = detect_isa_bits();
  return bits;
}

bool cpu_runs(CorayIsa isa) { return (cpu_isa_bits() & isa_bit(isa)) != 0; }

CorayIsa cpu_best_isa() {
  for (int i = 3; i > 0; --i)
    if (cpu_runs(kAllIsas[i])) return kAllIsas[i];
  return CORAY_ISA_SCALAR;
}

const char* isa_name(CorayIsa isa) {
  switch (isa) {
    case CORAY_ISA_SCALAR: return "scalar";
    case CORAY_ISA_SSE4: return "sse4";
    case CORAY_ISA_AVX2: return "avx2";
    case CORAY_ISA_AVX512: return "avx512";
    default: return "unknown";
  }
}

bool isa_from_name(const char* name, CorayIsa* isa) {
  if (!name) return false;
  for (CorayIsa i : kAllIsas)
    if (std::strcmp(name, isa_name(i)) == 0) {
      *isa = i;
      return true;
    }
  if (std::strcmp(name, "sse4.2") == 0) {
    *isa = CORAY_ISA_SSE4;
    return true;
  }
  return false;
}

int isa_native_width(CorayIsa isa) {
  switch (isa) {
    case CORAY_ISA_SCALAR: return 1;
    case CORAY_ISA_SSE4: return 4;
    case CORAY_ISA_AVX2: return 8;
    case CORAY_ISA_AVX512: return 16;
    default: return 0;
  }
}

}  // namespace coray
