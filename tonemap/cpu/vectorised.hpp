// The loops of the fast path are compiled twice: for x86-64-v3 (AVX2, the CPUs of the last ten
// years) and for the baseline, and the loader picks one by the CPU it runs on (an ifunc). The
// AVX2 clone fuses a * b + c into FMAs, so the two may differ in a float's last bits; the
// tests' bounds (tests/cpu/) hold for either.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define TONEMAP_CPU_VECTORISED __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define TONEMAP_CPU_VECTORISED
#endif
