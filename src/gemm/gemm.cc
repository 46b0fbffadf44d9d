#include "gemm/gemm.h"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>

#include "core/error.h"

#if defined(__AVX512F__)
#include <immintrin.h>
#else
#include <Eigen/Core>
#endif

namespace gesture::gemm {
namespace {

// Blocking. A pass covers kc of the k range and a block of output features whose packed weights (kc x block
// floats) fit kBlockFloats (512 KiB, half of Zen 5's 1 MiB L2: fc2's [1024 x 256] then takes two k passes of 512
// instead of four of 256, ~1-2% of Forward against 256 KiB); the copied activation rows (12 x kc, at most 24 KiB)
// stay in L1 while they sweep the block's panels. kc is kBlockFloats / width within [kMinDepth, kMaxDepth]
// (deeper passes load and store the output tile less often), then the k range is split evenly.
constexpr int kBlockFloats = 131072;
constexpr int kMinDepth = 256;
constexpr int kMaxDepth = 512;

struct Blocking {
  int depth;  // kc
  int cols;   // output features per block, a multiple of kCols
};
Blocking ChooseBlocking(int n, int k) {
  const int width = (n + kCols - 1) / kCols * kCols;
  int kc = std::clamp(kBlockFloats / width, kMinDepth, kMaxDepth);
  const int passes = (k + kc - 1) / kc;
  kc = (k + passes - 1) / passes;
  const int cols = std::clamp(kBlockFloats / kc / kCols * kCols, kCols, width);
  return {kc, cols};
}

float* AllocAligned(size_t count) {
  const size_t bytes = std::max<size_t>(64, (count * sizeof(float) + 63) / 64 * 64);
  void* p = std::aligned_alloc(64, bytes);
  if (!p) throw std::bad_alloc();
  return static_cast<float*>(p);
}

[[noreturn]] void ShapeError(const std::string& message) { throw Error("gemm.shape", message); }

#if defined(__AVX512F__)

__mmask16 Mask(int count) {
  return count >= 16 ? __mmask16(0xFFFF) : count <= 0 ? __mmask16(0) : __mmask16((1u << count) - 1);
}

// dst[0, padded) = src[0, count), then zeros; padded a multiple of 16 (inline: the copies are short, 32-512 floats).
inline void CopyFloats(float* dst, const float* src, int count, int padded) {
  for (int i = 0; i < padded; i += 16) {
    const __mmask16 m = Mask(count - i);
    _mm512_storeu_ps(dst + i, m == 0xFFFF ? _mm512_loadu_ps(src + i) : _mm512_maskz_loadu_ps(m, src + i));
  }
}

// r[i][j] -> r[j][i] for a 16 x 16 block: pairs of rows interleaved, then groups of four rows gathered per column
// (r[4g + c] then holds rows 4g..4g+3 of columns c, c + 4, c + 8, c + 12 in its four 128-bit lanes), then lanes
// regrouped across the four groups.
inline void Transpose16(__m512 r[16]) {
  __m512 a[16], b[16];
  for (int i = 0; i < 16; i += 2) {
    a[i] = _mm512_unpacklo_ps(r[i], r[i + 1]);
    a[i + 1] = _mm512_unpackhi_ps(r[i], r[i + 1]);
  }
  for (int g = 0; g < 16; g += 4) {
    b[g] = _mm512_shuffle_ps(a[g], a[g + 2], 0x44);
    b[g + 1] = _mm512_shuffle_ps(a[g], a[g + 2], 0xEE);
    b[g + 2] = _mm512_shuffle_ps(a[g + 1], a[g + 3], 0x44);
    b[g + 3] = _mm512_shuffle_ps(a[g + 1], a[g + 3], 0xEE);
  }
  for (int c = 0; c < 4; ++c) {
    const __m512 lo01 = _mm512_shuffle_f32x4(b[c], b[4 + c], 0x44), hi01 = _mm512_shuffle_f32x4(b[c], b[4 + c], 0xEE);
    const __m512 lo23 = _mm512_shuffle_f32x4(b[8 + c], b[12 + c], 0x44),
                 hi23 = _mm512_shuffle_f32x4(b[8 + c], b[12 + c], 0xEE);
    r[c] = _mm512_shuffle_f32x4(lo01, lo23, 0x88);
    r[c + 4] = _mm512_shuffle_f32x4(lo01, lo23, 0xDD);
    r[c + 8] = _mm512_shuffle_f32x4(hi01, hi23, 0x88);
    r[c + 12] = _mm512_shuffle_f32x4(hi01, hi23, 0xDD);
  }
}

// Row stride of the copied activation rows: not a multiple of 4 KiB / MR lines, so the MR rows of one k do not all
// fall into one L1 set.
constexpr int kCopyStride = kMaxDepth + 16;

// acc[MR x 32] = (load_c ? C : 0) + (bias ? bias : 0) + sum_k a[i][k] b[k][:]; a: MR rows at stride lda,
// b: [kc x 32].
// m0/m1: which of the 32 columns exist (the last panel of a width not a multiple of 32).
template <int MR>
void MicroKernel(const float* __restrict a, ptrdiff_t lda, const float* __restrict b, int kc, float* __restrict c,
                 int ldc, const float* bias, bool load_c, __mmask16 m0, __mmask16 m1) {
  __m512 acc0[MR], acc1[MR];
  const bool full = m0 == 0xFFFF && m1 == 0xFFFF;
  __m512 b0 = _mm512_setzero_ps(), b1 = _mm512_setzero_ps();
  if (bias) {
    b0 = _mm512_maskz_loadu_ps(m0, bias);
    b1 = _mm512_maskz_loadu_ps(m1, bias + 16);
  }
#pragma GCC unroll 16
  for (int i = 0; i < MR; ++i) {
    if (load_c) {
      const float* ci = c + static_cast<ptrdiff_t>(i) * ldc;
      acc0[i] = _mm512_add_ps(b0, full ? _mm512_loadu_ps(ci) : _mm512_maskz_loadu_ps(m0, ci));
      acc1[i] = _mm512_add_ps(b1, full ? _mm512_loadu_ps(ci + 16) : _mm512_maskz_loadu_ps(m1, ci + 16));
    } else {
      acc0[i] = b0;
      acc1[i] = b1;
    }
  }
  for (int k = 0; k < kc; ++k) {
    const __m512 w0 = _mm512_loadu_ps(b + 32 * k), w1 = _mm512_loadu_ps(b + 32 * k + 16);
#pragma GCC unroll 16
    for (int i = 0; i < MR; ++i) {
      const __m512 x = _mm512_set1_ps(a[i * lda + k]);
      acc0[i] = _mm512_fmadd_ps(x, w0, acc0[i]);
      acc1[i] = _mm512_fmadd_ps(x, w1, acc1[i]);
    }
  }
#pragma GCC unroll 16
  for (int i = 0; i < MR; ++i) {
    float* ci = c + static_cast<ptrdiff_t>(i) * ldc;
    if (full) {
      _mm512_storeu_ps(ci, acc0[i]);
      _mm512_storeu_ps(ci + 16, acc1[i]);
    } else {
      _mm512_mask_storeu_ps(ci, m0, acc0[i]);
      _mm512_mask_storeu_ps(ci + 16, m1, acc1[i]);
    }
  }
}

using Kernel = void (*)(const float*, ptrdiff_t, const float*, int, float*, int, const float*, bool, __mmask16,
                        __mmask16);
template <int... R>
constexpr auto MakeKernels(std::integer_sequence<int, R...>) {
  return std::array<Kernel, sizeof...(R)>{&MicroKernel<R + 1>...};
}
constexpr auto kKernels = MakeKernels(std::make_integer_sequence<int, kRows>{});

// Rows of the register tile that starts `remaining` rows before the end: kRows, except that a tail of 13-19 rows
// goes as two near-halves (7-10 rows) instead of 12 and a thin 1-7, whose few accumulators cannot hide the FMA
// latency (a 64-row product, half a word's latents: 4 x 12 + 2 x 8 instead of 5 x 12 + 4).
int StripRows(int remaining) {
  if (remaining <= kRows) return remaining;
  if (remaining < kRows + 8) return remaining - remaining / 2;
  return kRows;
}

// x [mr rows, row stride lda] columns [0, kc) -> copy [mr rows, stride kCopyStride]: a plain row copy (the kernel
// broadcasts along rows), so the activations' own stride (4 KiB for 1024 floats) cannot alias in L1.
void CopyRows(const float* x, int lda, int mr, int kc, float* copy) {
  const int padded = (kc + 15) / 16 * 16;
  for (int i = 0; i < mr; ++i)
    CopyFloats(copy + static_cast<ptrdiff_t>(i) * kCopyStride, x + static_cast<ptrdiff_t>(i) * lda, kc, padded);
}

#endif

}  // namespace

void PackedWeights::Free::operator()(float* p) const { std::free(p); }

size_t PackedSize(int out, int in) {
#if defined(__AVX512F__)
  return static_cast<size_t>((out + kCols - 1) / kCols) * static_cast<size_t>(in) * kCols;
#else
  return static_cast<size_t>(out) * static_cast<size_t>(in);
#endif
}

PackedView Pack(const float* w, int out, int in, int ld, bool transposed, float* buffer) {
  if (!(out >= 1 && in >= 1 && ld >= (transposed ? out : in) && w != nullptr && buffer != nullptr))
    ShapeError("packing needs out >= 1, in >= 1 and a row stride >= the source width; got out " + std::to_string(out) +
               ", in " + std::to_string(in) + ", ld " + std::to_string(ld) + (transposed ? " (transposed)" : ""));
#if defined(__AVX512F__)
  const int panels = (out + kCols - 1) / kCols;
  for (int panel = 0; panel < panels; ++panel) {
    float* dst = buffer + static_cast<size_t>(panel) * in * kCols;
    const int o0 = panel * kCols, width = std::min(kCols, out - o0);
    if (transposed) {  // source rows are k: copy 32 features per row
      for (int k = 0; k < in; ++k)
        CopyFloats(dst + static_cast<size_t>(k) * kCols, w + static_cast<size_t>(k) * ld + o0, width, kCols);
    } else {  // source rows are features: transpose, 16 features x 16 k at a time (features past `out`: zeros)
      for (int k0 = 0; k0 < in; k0 += 16) {
        const int depth = std::min(16, in - k0);
        for (int j0 = 0; j0 < kCols; j0 += 16) {
          __m512 r[16];
          for (int i = 0; i < 16; ++i)
            r[i] = j0 + i < width ? _mm512_maskz_loadu_ps(Mask(depth), w + static_cast<size_t>(o0 + j0 + i) * ld + k0)
                                  : _mm512_setzero_ps();
          Transpose16(r);
          for (int q = 0; q < depth; ++q) _mm512_storeu_ps(dst + static_cast<size_t>(k0 + q) * kCols + j0, r[q]);
        }
      }
    }
  }
#else
  for (int o = 0; o < out; ++o)
    for (int k = 0; k < in; ++k)
      buffer[static_cast<size_t>(o) * in + k] = transposed ? w[static_cast<size_t>(k) * ld + o]
                                                           : w[static_cast<size_t>(o) * ld + k];
#endif
  return {buffer, out, in};
}

PackedWeights::PackedWeights(const float* weight, int out, int in, int ld) : out_(out), in_(in) {
  if (!(out >= 1 && in >= 1 && ld >= in && weight != nullptr))
    ShapeError("packed weights need out >= 1, in >= 1, ld >= in; got out " + std::to_string(out) + ", in " +
               std::to_string(in) + ", ld " + std::to_string(ld));
  size_ = PackedSize(out, in);
  data_.reset(AllocAligned(size_));
  Pack(weight, out, in, ld, false, data_.get());
}

PackedWeights::PackedWeights(const PackedWeights& other) : out_(other.out_), in_(other.in_), size_(other.size_) {
  if (other.data_) {
    data_.reset(AllocAligned(size_));
    std::memcpy(data_.get(), other.data_.get(), sizeof(float) * size_);
  }
}

PackedWeights& PackedWeights::operator=(const PackedWeights& other) {
  if (this != &other) *this = PackedWeights(other);
  return *this;
}

void LinearForward(ConstRows x, const PackedWeights& w, const float* bias, OutRows out, bool accumulate) {
  LinearForward(x, w.view(), bias, out, accumulate);
}

void LinearForward(ConstRows x, PackedView w, const float* bias, OutRows out, bool accumulate) {
  const int m = x.rows, n = w.out, k = w.in;
  if (!(w.data != nullptr && n >= 1 && k >= 1)) ShapeError("linear forward with empty packed weights");
  if (!(m >= 0 && x.ld >= k && out.ld >= n))
    ShapeError("linear forward needs rows >= 0, input stride >= " + std::to_string(k) +
               ", output stride >= " + std::to_string(n) + "; got rows " + std::to_string(m) + ", strides " +
               std::to_string(x.ld) + ", " + std::to_string(out.ld));
  if (m == 0) return;
#if defined(__AVX512F__)
  alignas(64) float packed[kCopyStride * kRows];
  const float* panels = w.data;
  const Blocking blocking = ChooseBlocking(n, k);
  // Rows whose stride is a multiple of 4 KiB put one k of all MR rows into one L1 set: those are copied first.
  const bool copy = x.ld % 1024 == 0;
  for (int n0 = 0; n0 < n; n0 += blocking.cols) {
    const int n1 = std::min(n, n0 + blocking.cols);
    for (int k0 = 0; k0 < k; k0 += blocking.depth) {
      const int kc = std::min(blocking.depth, k - k0);
      const bool load_c = accumulate || k0 > 0;
      const float* block_bias = k0 == 0 ? bias : nullptr;
      for (int r0 = 0, mr = 0; r0 < m; r0 += mr) {
        mr = StripRows(m - r0);
        const float* rows = x.data + static_cast<ptrdiff_t>(r0) * x.ld + k0;
        if (copy) {
          CopyRows(rows, x.ld, mr, kc, packed);
          // large sources (the bench's 2048^3): the next rows towards L2 while this sweep computes. Not for the
          // engine's in-place rows, which are L2-resident (one word per tile), where it cost ~1%.
          for (int i = 0; i < std::min(kRows, m - r0 - mr); ++i) {
            const float* next = x.data + static_cast<ptrdiff_t>(r0 + mr + i) * x.ld + k0;
            for (int q = 0; q < kc; q += 16) _mm_prefetch(reinterpret_cast<const char*>(next + q), _MM_HINT_T1);
          }
        }
        const Kernel kernel = kKernels[static_cast<size_t>(mr - 1)];
        for (int j0 = n0; j0 < n1; j0 += kCols) {
          const float* b = panels + static_cast<size_t>(j0 / kCols) * k * kCols + static_cast<size_t>(k0) * kCols;
          kernel(copy ? packed : rows, copy ? kCopyStride : x.ld, b, kc,
                 out.data + static_cast<ptrdiff_t>(r0) * out.ld + j0, out.ld, block_bias ? block_bias + j0 : nullptr,
                 load_c, Mask(n1 - j0), Mask(n1 - j0 - 16));
        }
      }
    }
  }
#else
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using Stride = Eigen::OuterStride<>;
  const Eigen::Map<const RowMajor, 0, Stride> xm(x.data, m, k, Stride(x.ld));
  const Eigen::Map<const RowMajor> wm(w.data, n, k);
  Eigen::Map<RowMajor, 0, Stride> om(out.data, m, n, Stride(out.ld));
  if (!accumulate) {
    if (bias) om.rowwise() = Eigen::Map<const Eigen::RowVectorXf>(bias, n);
    else om.setZero();
  } else if (bias) {
    om.rowwise() += Eigen::Map<const Eigen::RowVectorXf>(bias, n);
  }
  om.noalias() += xm * wm.transpose();
#endif
}

}  // namespace gesture::gemm
