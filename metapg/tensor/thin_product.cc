#include "metapg/tensor/thin_product.h"

#include <immintrin.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace metapg {
namespace {

// Four kernels, by which dimension is thin. Each holds the thin dimension in vector
// registers and streams the long ones through it:
// - KThinRows (k thin): C's rows are vectors over n; a block of rows keeps its k broadcasts
//   of op(A) while it sweeps n, writing each vector of C once.
// - RowTile (m thin): a tile of C's m rows by 16·J columns in registers; each step p
//   broadcasts one element of op(A) per row against op(B)'s row p.
// - ColumnTile (n thin, A transposed, so op(A)'s columns are contiguous): C's columns are
//   vectors over m; each step broadcasts one element of op(B) per column.
// - DotTile (n thin, A not transposed: op(A)'s rows are contiguous): dot products along k
//   against op(B)ᵀ's rows, summed across the lanes at the end.
// Every tile's accumulators, operand vectors and a broadcast fit the 32 zmm registers.

// Rows (DotTile) or vectors (ColumnTile) per tile for a thin dimension of `narrow`: the
// accumulators (narrow per row) plus one operand vector per row plus a broadcast within 30.
constexpr int TileFor(int narrow) { return 29 / (narrow + 1) < 8 ? 29 / (narrow + 1) : 8; }

// A thread's buffer for an operand repacked, 64-byte aligned; grown, never shrunk.
float* Scratch(size_t count) {
  thread_local std::vector<float> buffer;
  if (buffer.size() < count + 16) buffer.resize(count + 16);
  const uintptr_t at = reinterpret_cast<uintptr_t>(buffer.data());
  return reinterpret_cast<float*>((at + 63) & ~uintptr_t{63});
}

bool Aligned64(const float* p) { return reinterpret_cast<uintptr_t>(p) % 64 == 0; }

thread_local bool thin_products_off = false;

bool HasAvx512() {
  static const bool has = __builtin_cpu_supports("avx512f");
  return has;
}

#define METAPG_AVX512 __attribute__((target("avx512f")))

// GCC 12 warns that the shuffle intrinsics' own undefined-vector placeholders are used
// uninitialized (a false positive inside the intrinsics); the pragma changes no code.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

// Lanes [0, count) of a vector, count clamped to [0, 16].
inline __mmask16 FirstLanes(int count) {
  if (count >= 16) return static_cast<__mmask16>(0xffff);
  if (count <= 0) return 0;
  return static_cast<__mmask16>((1u << count) - 1u);
}

// C[0..R, 0..16J) (the lanes in masks) = alpha * Σ_p op(A)[r, p] · B[p, ·] (+ C), where
// op(A)[r, p] = a[r * a_row + p * a_col] and B's rows are ldb apart.
template <int R, int J>
METAPG_AVX512 void RowTile(int k, const float* a, ptrdiff_t a_row, ptrdiff_t a_col, const float* b,
                           ptrdiff_t ldb, const __mmask16* masks, float alpha, bool accumulate,
                           float* c, ptrdiff_t ldc) {
  __m512 acc[R][J];
#pragma GCC unroll 8
  for (int r = 0; r < R; ++r) {
#pragma GCC unroll 4
    for (int v = 0; v < J; ++v) acc[r][v] = _mm512_setzero_ps();
  }
  for (int p = 0; p < k; ++p) {
    const float* bp = b + p * ldb;
    __m512 bv[J];
#pragma GCC unroll 4
    for (int v = 0; v < J; ++v) bv[v] = _mm512_maskz_loadu_ps(masks[v], bp + 16 * v);
    const float* ap = a + p * a_col;
#pragma GCC unroll 8
    for (int r = 0; r < R; ++r) {
      const __m512 av = _mm512_set1_ps(ap[r * a_row]);
#pragma GCC unroll 4
      for (int v = 0; v < J; ++v) acc[r][v] = _mm512_fmadd_ps(av, bv[v], acc[r][v]);
    }
  }
  const __m512 scale = _mm512_set1_ps(alpha);
#pragma GCC unroll 8
  for (int r = 0; r < R; ++r) {
    float* cr = c + r * ldc;
#pragma GCC unroll 4
    for (int v = 0; v < J; ++v) {
      if (masks[v] == 0) continue;
      __m512 x = alpha == 1.0f ? acc[r][v] : _mm512_mul_ps(acc[r][v], scale);
      if (masks[v] == 0xffff) {
        if (accumulate) x = _mm512_add_ps(_mm512_loadu_ps(cr + 16 * v), x);
        _mm512_storeu_ps(cr + 16 * v, x);
      } else {
        if (accumulate) x = _mm512_add_ps(_mm512_maskz_loadu_ps(masks[v], cr + 16 * v), x);
        _mm512_mask_storeu_ps(cr + 16 * v, masks[v], x);
      }
    }
  }
}

// R rows of C, all n columns, in tiles of 16·J.
template <int R>
METAPG_AVX512 void RowStripe(int n, int k, const float* a, ptrdiff_t a_row, ptrdiff_t a_col,
                             const float* b, ptrdiff_t ldb, float alpha, bool accumulate, float* c,
                             ptrdiff_t ldc) {
  constexpr int J = R <= 6 ? 4 : 3;
  for (int j0 = 0; j0 < n; j0 += 16 * J) {
    __mmask16 masks[J];
    for (int v = 0; v < J; ++v) masks[v] = FirstLanes(n - j0 - 16 * v);
    RowTile<R, J>(k, a, a_row, a_col, b + j0, ldb, masks, alpha, accumulate, c + j0, ldc);
  }
}

METAPG_AVX512 void RowStripeOf(int rows, int n, int k, const float* a, ptrdiff_t a_row,
                               ptrdiff_t a_col, const float* b, ptrdiff_t ldb, float alpha,
                               bool accumulate, float* c, ptrdiff_t ldc) {
  switch (rows) {
#define METAPG_ROWS(R)                                                      \
  case R:                                                                   \
    RowStripe<R>(n, k, a, a_row, a_col, b, ldb, alpha, accumulate, c, ldc); \
    break;
    METAPG_ROWS(1)
    METAPG_ROWS(2)
    METAPG_ROWS(3)
    METAPG_ROWS(4)
    METAPG_ROWS(5)
    METAPG_ROWS(6)
    METAPG_ROWS(7)
#undef METAPG_ROWS
  }
}

// m thin: C = alpha * op(A) B (+ C) with B [k, n] dense along n, op(A)[i, p] =
// a[i * a_row + p * a_col], all m rows in one stripe.
METAPG_AVX512 void RowKernel(int m, int n, int k, const float* a, ptrdiff_t a_row, ptrdiff_t a_col,
                             const float* b, ptrdiff_t ldb, float alpha, bool accumulate, float* c,
                             ptrdiff_t ldc) {
  RowStripeOf(m, n, k, a, a_row, a_col, b, ldb, alpha, accumulate, c, ldc);
}

// k thin: C = alpha * op(A) B (+ C) with B [K, n] dense along n. Blocks of R rows hold their
// R·K broadcasts of op(A) while they sweep n, one vector of C at a time, each written once
// (the stores, not the K FMAs, bound these products).
template <int K, int R, bool kAccumulate, bool kScale>
METAPG_AVX512 void KThinRows(int n, const float* a, ptrdiff_t a_row, ptrdiff_t a_col,
                             const float* b, ptrdiff_t ldb, float alpha, float* c, ptrdiff_t ldc) {
  __m512 av[R][K];
#pragma GCC unroll 8
  for (int r = 0; r < R; ++r) {
#pragma GCC unroll 8
    for (int p = 0; p < K; ++p) av[r][p] = _mm512_set1_ps(a[r * a_row + p * a_col]);
  }
  const __m512 scale = _mm512_set1_ps(alpha);
  int j = 0;
  const int body = n - n % 16;
  for (; j < body; j += 16) {
    __m512 bv[K];
#pragma GCC unroll 8
    for (int p = 0; p < K; ++p) bv[p] = _mm512_loadu_ps(b + p * ldb + j);
#pragma GCC unroll 8
    for (int r = 0; r < R; ++r) {
      __m512 x = _mm512_mul_ps(av[r][0], bv[0]);
#pragma GCC unroll 8
      for (int p = 1; p < K; ++p) x = _mm512_fmadd_ps(av[r][p], bv[p], x);
      float* cr = c + r * ldc + j;
      if (kScale) x = _mm512_mul_ps(x, scale);
      if (kAccumulate) x = _mm512_add_ps(_mm512_loadu_ps(cr), x);
      _mm512_storeu_ps(cr, x);
    }
  }
  if (j < n) {
    const __mmask16 mask = FirstLanes(n - j);
    __m512 bv[K];
#pragma GCC unroll 8
    for (int p = 0; p < K; ++p) bv[p] = _mm512_maskz_loadu_ps(mask, b + p * ldb + j);
#pragma GCC unroll 8
    for (int r = 0; r < R; ++r) {
      __m512 x = _mm512_mul_ps(av[r][0], bv[0]);
#pragma GCC unroll 8
      for (int p = 1; p < K; ++p) x = _mm512_fmadd_ps(av[r][p], bv[p], x);
      float* cr = c + r * ldc + j;
      if (kScale) x = _mm512_mul_ps(x, scale);
      if (kAccumulate) x = _mm512_add_ps(_mm512_maskz_loadu_ps(mask, cr), x);
      _mm512_mask_storeu_ps(cr, mask, x);
    }
  }
}

template <int K, bool kAccumulate, bool kScale>
METAPG_AVX512 void KThinKernelK(int m, int n, const float* a, ptrdiff_t a_row, ptrdiff_t a_col,
                                const float* b, ptrdiff_t ldb, float alpha, float* c,
                                ptrdiff_t ldc) {
  constexpr int R = K <= 3 ? 4 : 2;
  int i = 0;
  for (; i + R <= m; i += R) {
    KThinRows<K, R, kAccumulate, kScale>(n, a + i * a_row, a_row, a_col, b, ldb, alpha, c + i * ldc,
                                         ldc);
  }
  for (; i < m; ++i) {
    KThinRows<K, 1, kAccumulate, kScale>(n, a + i * a_row, a_row, a_col, b, ldb, alpha, c + i * ldc,
                                         ldc);
  }
}

template <bool kAccumulate, bool kScale>
METAPG_AVX512 void KThinKernelOf(int m, int n, int k, const float* a, ptrdiff_t a_row,
                                 ptrdiff_t a_col, const float* b, ptrdiff_t ldb, float alpha,
                                 float* c, ptrdiff_t ldc) {
  switch (k) {
#define METAPG_DEPTH(K)                                                                 \
  case K:                                                                               \
    KThinKernelK<K, kAccumulate, kScale>(m, n, a, a_row, a_col, b, ldb, alpha, c, ldc); \
    break;
    METAPG_DEPTH(1)
    METAPG_DEPTH(2)
    METAPG_DEPTH(3)
    METAPG_DEPTH(4)
    METAPG_DEPTH(5)
    METAPG_DEPTH(6)
    METAPG_DEPTH(7)
#undef METAPG_DEPTH
  }
}

METAPG_AVX512 void KThinKernel(int m, int n, int k, const float* a, ptrdiff_t a_row,
                               ptrdiff_t a_col, const float* b, ptrdiff_t ldb, float alpha,
                               bool accumulate, float* c, ptrdiff_t ldc) {
  const bool scale = alpha != 1.0f;
  if (accumulate) {
    if (scale) {
      KThinKernelOf<true, true>(m, n, k, a, a_row, a_col, b, ldb, alpha, c, ldc);
    } else {
      KThinKernelOf<true, false>(m, n, k, a, a_row, a_col, b, ldb, alpha, c, ldc);
    }
  } else if (scale) {
    KThinKernelOf<false, true>(m, n, k, a, a_row, a_col, b, ldb, alpha, c, ldc);
  } else {
    KThinKernelOf<false, false>(m, n, k, a, a_row, a_col, b, ldb, alpha, c, ldc);
  }
}

// C[0..rows, 0..N) = alpha * Σ_p A[p, ·]ᵀ · op(B)[p, j] (+ C) for the `rows` (<= 16·V) rows of
// A's stored rows (lda apart, contiguous along m) in masks; op(B)[p, j] = b[p * b_row + j * b_col].
template <int N, int V>
METAPG_AVX512 void ColumnTile(int k, const float* a, ptrdiff_t lda, const float* b, ptrdiff_t b_row,
                              ptrdiff_t b_col, const __mmask16* masks, int rows, float alpha,
                              bool accumulate, float* c, ptrdiff_t ldc) {
  __m512 acc[V][N];
#pragma GCC unroll 8
  for (int v = 0; v < V; ++v) {
#pragma GCC unroll 8
    for (int j = 0; j < N; ++j) acc[v][j] = _mm512_setzero_ps();
  }
  for (int p = 0; p < k; ++p) {
    const float* ap = a + p * lda;
    __m512 av[V];
#pragma GCC unroll 8
    for (int v = 0; v < V; ++v) av[v] = _mm512_maskz_loadu_ps(masks[v], ap + 16 * v);
    const float* bp = b + p * b_row;
#pragma GCC unroll 8
    for (int j = 0; j < N; ++j) {
      const __m512 bj = _mm512_set1_ps(bp[j * b_col]);
#pragma GCC unroll 8
      for (int v = 0; v < V; ++v) acc[v][j] = _mm512_fmadd_ps(av[v], bj, acc[v][j]);
    }
  }
  const __m512 scale = _mm512_set1_ps(alpha);
  if (N == 1 && ldc == 1) {  // C's column is contiguous
#pragma GCC unroll 8
    for (int v = 0; v < V; ++v) {
      if (masks[v] == 0) continue;
      __m512 x = alpha == 1.0f ? acc[v][0] : _mm512_mul_ps(acc[v][0], scale);
      if (accumulate) x = _mm512_add_ps(_mm512_maskz_loadu_ps(masks[v], c + 16 * v), x);
      _mm512_mask_storeu_ps(c + 16 * v, masks[v], x);
    }
    return;
  }
  alignas(64) float out[N][16 * V];
#pragma GCC unroll 8
  for (int v = 0; v < V; ++v) {
#pragma GCC unroll 8
    for (int j = 0; j < N; ++j) {
      _mm512_store_ps(out[j] + 16 * v, alpha == 1.0f ? acc[v][j] : _mm512_mul_ps(acc[v][j], scale));
    }
  }
  for (int i = 0; i < rows; ++i) {
    float* ci = c + i * ldc;
#pragma GCC unroll 8
    for (int j = 0; j < N; ++j) ci[j] = accumulate ? ci[j] + out[j][i] : out[j][i];
  }
}

template <int N>
METAPG_AVX512 void ColumnKernelN(int m, int k, const float* a, ptrdiff_t lda, const float* b,
                                 ptrdiff_t b_row, ptrdiff_t b_col, float alpha, bool accumulate,
                                 float* c, ptrdiff_t ldc) {
  constexpr int V = TileFor(N);
  for (int i0 = 0; i0 < m; i0 += 16 * V) {
    __mmask16 masks[V];
    for (int v = 0; v < V; ++v) masks[v] = FirstLanes(m - i0 - 16 * v);
    const int rows = m - i0 < 16 * V ? m - i0 : 16 * V;
    ColumnTile<N, V>(k, a + i0, lda, b, b_row, b_col, masks, rows, alpha, accumulate, c + i0 * ldc,
                     ldc);
  }
}

// C = alpha * Aᵀ op(B) (+ C) for A stored [k, m], n thin.
METAPG_AVX512 void ColumnKernel(int m, int n, int k, const float* a, ptrdiff_t lda, const float* b,
                                ptrdiff_t b_row, ptrdiff_t b_col, float alpha, bool accumulate,
                                float* c, ptrdiff_t ldc) {
  switch (n) {
#define METAPG_COLUMNS(N)                                                       \
  case N:                                                                       \
    ColumnKernelN<N>(m, k, a, lda, b, b_row, b_col, alpha, accumulate, c, ldc); \
    break;
    METAPG_COLUMNS(1)
    METAPG_COLUMNS(2)
    METAPG_COLUMNS(3)
    METAPG_COLUMNS(4)
    METAPG_COLUMNS(5)
    METAPG_COLUMNS(6)
    METAPG_COLUMNS(7)
#undef METAPG_COLUMNS
  }
}

// The sum of x's 16 lanes (every lane ends up holding it).
METAPG_AVX512 inline float SumOfLanes(__m512 x) {
  x = _mm512_add_ps(x, _mm512_shuffle_f32x4(x, x, _MM_SHUFFLE(1, 0, 3, 2)));
  x = _mm512_add_ps(x, _mm512_shuffle_f32x4(x, x, _MM_SHUFFLE(2, 3, 0, 1)));
  x = _mm512_add_ps(x, _mm512_permute_ps(x, _MM_SHUFFLE(1, 0, 3, 2)));
  x = _mm512_add_ps(x, _mm512_permute_ps(x, _MM_SHUFFLE(2, 3, 0, 1)));
  return _mm512_cvtss_f32(x);
}

// One step of DotTile: lanes `mask` of k at p.
template <int N, int R>
METAPG_AVX512 inline void DotStep(const float* const* ar, const float* bt, ptrdiff_t ldbt, int p,
                                  __mmask16 mask, __m512 (&acc)[R][N]) {
  __m512 av[R];
#pragma GCC unroll 8
  for (int r = 0; r < R; ++r) av[r] = _mm512_maskz_loadu_ps(mask, ar[r] + p);
#pragma GCC unroll 8
  for (int j = 0; j < N; ++j) {
    const __m512 bj = _mm512_maskz_loadu_ps(mask, bt + j * ldbt);
#pragma GCC unroll 8
    for (int r = 0; r < R; ++r) acc[r][j] = _mm512_fmadd_ps(av[r], bj, acc[r][j]);
  }
}

// C[0..rows, 0..N) = alpha * Σ_p A[r, p] · Bt[j, p] (+ C): R rows of A (lda apart; rows past
// `rows` read row 0 again and are not written), N rows of Bt (ldbt apart), both along k.
template <int N, int R>
METAPG_AVX512 void DotTile(int k, const float* a, ptrdiff_t lda, int rows, const float* bt,
                           ptrdiff_t ldbt, float alpha, bool accumulate, float* c, ptrdiff_t ldc) {
  const float* ar[R];
#pragma GCC unroll 8
  for (int r = 0; r < R; ++r) ar[r] = a + (r < rows ? r : 0) * lda;
  __m512 acc[R][N];
#pragma GCC unroll 8
  for (int r = 0; r < R; ++r) {
#pragma GCC unroll 8
    for (int j = 0; j < N; ++j) acc[r][j] = _mm512_setzero_ps();
  }
  int p = 0;
  for (; p + 16 <= k; p += 16) DotStep<N, R>(ar, bt + p, ldbt, p, 0xffff, acc);
  if (p < k) DotStep<N, R>(ar, bt + p, ldbt, p, FirstLanes(k - p), acc);
#pragma GCC unroll 8
  for (int r = 0; r < R; ++r) {
    if (r >= rows) break;
    float* cr = c + r * ldc;
#pragma GCC unroll 8
    for (int j = 0; j < N; ++j) {
      const float x = alpha * SumOfLanes(acc[r][j]);
      cr[j] = accumulate ? cr[j] + x : x;
    }
  }
}

template <int N>
METAPG_AVX512 void DotKernelN(int m, int k, const float* a, ptrdiff_t lda, const float* bt,
                              ptrdiff_t ldbt, float alpha, bool accumulate, float* c,
                              ptrdiff_t ldc) {
  constexpr int R = TileFor(N);
  for (int i0 = 0; i0 < m; i0 += R) {
    DotTile<N, R>(k, a + i0 * lda, lda, m - i0 < R ? m - i0 : R, bt, ldbt, alpha, accumulate,
                  c + i0 * ldc, ldc);
  }
}

// C = alpha * A Btᵀ (+ C) for A stored [m, k] and Bt [n, k], n thin.
METAPG_AVX512 void DotKernel(int m, int n, int k, const float* a, ptrdiff_t lda, const float* bt,
                             ptrdiff_t ldbt, float alpha, bool accumulate, float* c,
                             ptrdiff_t ldc) {
  switch (n) {
#define METAPG_DOTS(N)                                                \
  case N:                                                             \
    DotKernelN<N>(m, k, a, lda, bt, ldbt, alpha, accumulate, c, ldc); \
    break;
    METAPG_DOTS(1)
    METAPG_DOTS(2)
    METAPG_DOTS(3)
    METAPG_DOTS(4)
    METAPG_DOTS(5)
    METAPG_DOTS(6)
    METAPG_DOTS(7)
#undef METAPG_DOTS
  }
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#undef METAPG_AVX512

// dst[j * dst_ld + i] = src[i * ld + j]: a rows×cols block transposed.
void Transpose(const float* src, int rows, int cols, ptrdiff_t ld, float* dst, ptrdiff_t dst_ld) {
  for (int i = 0; i < rows; ++i) {
    const float* row = src + i * ld;
    for (int j = 0; j < cols; ++j) dst[j * dst_ld + i] = row[j];
  }
}

// dst[i * dst_ld + j] = src[i * ld + j].
void Copy(const float* src, int rows, int cols, ptrdiff_t ld, float* dst, ptrdiff_t dst_ld) {
  for (int i = 0; i < rows; ++i) {
    std::memcpy(dst + i * dst_ld, src + i * ld, static_cast<size_t>(cols) * sizeof(float));
  }
}

}  // namespace

bool ThinProductCovers(bool transpose_a, bool transpose_b, int m, int n, int k, float beta) {
  (void)transpose_a;
  if (!HasAvx512() || m <= 0 || n <= 0 || k <= 0) return false;
  if (beta != 0.0f && beta != 1.0f) return false;
  if (k < kThinMaxDim || n < kThinMaxDim) return true;
  // m thin, n and k not: RowKernel, which needs op(B)'s rows dense (repacking a transposed B
  // would cost as much as the product).
  return m < kThinMaxDim && !transpose_b;
}

bool ThinProduct(bool transpose_a, bool transpose_b, int m, int n, int k, float alpha,
                 const float* a, int lda, const float* b, int ldb, float beta, float* c, int ldc) {
  if (thin_products_off || !ThinProductCovers(transpose_a, transpose_b, m, n, k, beta)) {
    return false;
  }
  const bool accumulate = beta == 1.0f;
  // op(A)[i, p] = a[i * a_row + p * a_col].
  const ptrdiff_t a_row = transpose_a ? 1 : lda, a_col = transpose_a ? lda : 1;
  if (k < kThinMaxDim) {
    // vectors along n, reading op(B)'s k rows once per row block: B is copied to [k, n] rows
    // on 64-byte boundaries (k·n floats) unless already so, since loads that straddle cache
    // lines made the kernel ~1.6x slower (a transposed B, stored [n, k], is repacked anyway).
    const float* rows_b = b;
    ptrdiff_t ld_rows_b = ldb;
    const bool dense_b = transpose_b ? k == 1 && ldb == 1 : true;
    if (!dense_b || !Aligned64(b) || (k > 1 && ld_rows_b % 16 != 0)) {
      const ptrdiff_t ld = (n + 15) / 16 * 16;
      float* packed = Scratch(static_cast<size_t>(k) * ld);
      if (transpose_b && !dense_b) {
        Transpose(b, n, k, ldb, packed, ld);
      } else {
        Copy(b, k, n, ldb, packed, ld);
      }
      rows_b = packed;
      ld_rows_b = ld;
    }
    KThinKernel(m, n, k, a, a_row, a_col, rows_b, ld_rows_b, alpha, accumulate, c, ldc);
  } else if (n < kThinMaxDim) {
    if (transpose_a) {
      // op(B)[p, j] = b[p * b_row + j * b_col].
      ColumnKernel(m, n, k, a, lda, b, transpose_b ? 1 : ldb, transpose_b ? ldb : 1, alpha,
                   accumulate, c, ldc);
    } else {
      // dot products along k against op(B)ᵀ's rows: B itself when transposed, else B
      // repacked to [n, k], n·k floats.
      const float* bt = b;
      ptrdiff_t ldbt = ldb;
      if (!transpose_b && !(n == 1 && ldb == 1)) {
        float* packed = Scratch(static_cast<size_t>(n) * k);
        Transpose(b, k, n, ldb, packed, k);
        bt = packed;
        ldbt = k;
      }
      DotKernel(m, n, k, a, lda, bt, ldbt, alpha, accumulate, c, ldc);
    }
  } else {
    RowKernel(m, n, k, a, a_row, a_col, b, ldb, alpha, accumulate, c, ldc);
  }
  return true;
}

ScopedThinProductsOff::ScopedThinProductsOff() : saved_(thin_products_off) {
  thin_products_off = true;
}

ScopedThinProductsOff::~ScopedThinProductsOff() { thin_products_off = saved_; }

}  // namespace metapg
