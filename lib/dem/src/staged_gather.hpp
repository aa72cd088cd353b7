// The particle data of a list of pairs, copied into contiguous arrays (one per component) before
// the pair pass's vector loops read them. Read there through its indices, each three-vector cost
// three AVX-512 gathers of eight doubles, and a gather costs about as much as eight loads: here
// eight contacts' vectors are read with one three-double load each and transposed in registers,
// 2.2x faster than the three gathers (measured alone, data in L1). The loops that follow read
// whole vectors: 1.12x the Table 3 slice's throughput on one thread, 1.08x on two (bench_slice,
// alternated). The copy is exact; the law gets the same numbers as through gathers.
#pragma once

#include <immintrin.h>

namespace scaleup::dem {

// to_x[q], to_y[q], to_z[q] = a[3 at[q]], a[3 at[q] + 1], a[3 at[q] + 2] for q in [0, count).
[[gnu::always_inline]] inline void gather_three(const double* a, const int* at, int count, double* to_x,
                                                double* to_y, double* to_z) {
  int q = 0;
#if defined(__AVX512F__) && defined(__AVX512VL__)
  // Rows of (x, y, z, 0) for contacts c and c + 1 share one register; two unpacks within lanes and
  // a two-source permute sort them into x, y and z of all eight. The masked load reads the three
  // doubles only, so the last particle's vector ends the read.
  const __m512i pick_x = _mm512_setr_epi64(0, 4, 1, 5, 8, 12, 9, 13);
  const __m512i pick_z = _mm512_setr_epi64(2, 6, 3, 7, 10, 14, 11, 15);
  const auto two = [a](int i, int j) {
    return _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_maskz_loadu_pd(0x7, a + 3 * i)),
                              _mm256_maskz_loadu_pd(0x7, a + 3 * j), 1);
  };
  for (; q + 8 <= count; q += 8) {
    const int* c = at + q;
    const __m512d r01 = two(c[0], c[1]), r23 = two(c[2], c[3]);
    const __m512d r45 = two(c[4], c[5]), r67 = two(c[6], c[7]);
    const __m512d xz_lo = _mm512_unpacklo_pd(r01, r23), y_lo = _mm512_unpackhi_pd(r01, r23);
    const __m512d xz_hi = _mm512_unpacklo_pd(r45, r67), y_hi = _mm512_unpackhi_pd(r45, r67);
    _mm512_storeu_pd(to_x + q, _mm512_permutex2var_pd(xz_lo, pick_x, xz_hi));
    _mm512_storeu_pd(to_y + q, _mm512_permutex2var_pd(y_lo, pick_x, y_hi));
    _mm512_storeu_pd(to_z + q, _mm512_permutex2var_pd(xz_lo, pick_z, xz_hi));
  }
#endif
  for (; q < count; ++q) {
    const double* v = a + 3 * at[q];
    to_x[q] = v[0], to_y[q] = v[1], to_z[q] = v[2];
  }
}

}  // namespace scaleup::dem
