#pragma once

// For the components' hot loops that are compiled twice on x86-64 with GCC or Clang — for the
// baseline instruction set and, through __attribute__((target("avx2"))), for AVX2 — and chosen
// at run time, so that one binary runs on any x86-64 and uses AVX2 where the CPU has it.

/// 1 where such loops can be built (x86-64, GCC or Clang), else 0.
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define RTEB_X86_DISPATCH 1
#else
#define RTEB_X86_DISPATCH 0
#endif

/// A loop body written once and inlined into both builds.
#if defined(__GNUC__) || defined(__clang__)
#define RTEB_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define RTEB_ALWAYS_INLINE inline
#endif

namespace rteb {

/// True when this CPU has AVX2 (checked once, thread-safe); always false where
/// RTEB_X86_DISPATCH is 0.
inline bool CpuHasAvx2() {
#if RTEB_X86_DISPATCH
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has;
#else
  return false;
#endif
}

}  // namespace rteb
