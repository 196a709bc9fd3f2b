/**
 * \file simd.h
 * \brief Internal: EDGEGRASP_ROW_KERNEL, the mark of a loop compiled for SSE2 and AVX2.
 */
#pragma once

/** Marks a row kernel: a loop on plain values whose pointers are __restrict. Kept out
 * of line (inlined into its caller, GCC drops the __restrict promises and leaves some
 * of these loops scalar) and, with GCC on x86-64 Linux, compiled twice, for SSE2 and
 * for AVX2 (never FMA: the floats stay those of separate multiplies and adds), the copy
 * picked once at load time from the CPU. Objects that share Eigen types with libpcl
 * are never built for AVX2: only these functions, which take none, are. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    defined(__linux__)
#define EDGEGRASP_ROW_KERNEL __attribute__((noinline, target_clones("avx2", "default")))
#else
#define EDGEGRASP_ROW_KERNEL __attribute__((noinline))
#endif
