// Compiled with -ffp-contract=fast (src/bert/CMakeLists.txt) so that acc += w * x becomes one FMA where the
// target has it. The kernel is instantiated for 16, 8 and 4 float lanes, in functions compiled for AVX-512F,
// AVX2+FMA and the baseline (SSE2) respectively, and the widest one the CPU supports is picked at run time, so
// the portable default build still uses the machine's vector units.
#include "bert/packed_linear.h"

#include <algorithm>
#include <cstring>

namespace gesture::bert {
namespace {

constexpr int kTokens = 6;  // token columns per block: 2 x 6 accumulators (+ 2 weights) fit the register file

// y[:, t] = W x[:, t] + b, t < n, with W packed in panels of 2 L rows. L floats per vector (GCC/Clang vector
// extension: element-wise arithmetic, scalar broadcast; unaligned).
template <int L>
__attribute__((always_inline)) inline void Kernel(const float* panels, const float* bias, int out, int in,
                                                  const float* x, int n, float* y) {
  typedef float Vec __attribute__((vector_size(L * sizeof(float)), aligned(sizeof(float))));
  constexpr int kRows = 2 * L;
  const int panel_count = (out + kRows - 1) / kRows;
  for (int p = 0; p < panel_count; ++p) {
    const float* w = panels + static_cast<size_t>(p) * in * kRows;
    const int rows = std::min(kRows, out - p * kRows);
    for (int t0 = 0; t0 < n; t0 += kTokens) {
      Vec acc[kTokens][2] = {};
      const float* xs = x + static_cast<size_t>(t0) * in;
      for (int k = 0; k < in; ++k) {
        const Vec w0 = *reinterpret_cast<const Vec*>(w + k * kRows);
        const Vec w1 = *reinterpret_cast<const Vec*>(w + k * kRows + L);
#pragma GCC unroll 6
        for (int j = 0; j < kTokens; ++j) {
          const float xv = xs[j * in + k];
          acc[j][0] += w0 * xv;
          acc[j][1] += w1 * xv;
        }
      }
      for (int j = 0; j < kTokens && t0 + j < n; ++j) {
        float sum[kRows];
        std::memcpy(sum, &acc[j][0], sizeof(Vec));
        std::memcpy(sum + L, &acc[j][1], sizeof(Vec));
        float* o = y + static_cast<size_t>(t0 + j) * out + p * kRows;
        const float* b = bias + p * kRows;
        for (int i = 0; i < rows; ++i) o[i] = sum[i] + b[i];
      }
    }
  }
}

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
__attribute__((target("avx512f,fma"))) void Kernel16(const float* p, const float* b, int out, int in, const float* x,
                                                     int n, float* y) {
  Kernel<16>(p, b, out, in, x, n, y);
}
__attribute__((target("avx2,fma"))) void Kernel8(const float* p, const float* b, int out, int in, const float* x, int n,
                                                 float* y) {
  Kernel<8>(p, b, out, in, x, n, y);
}
int DetectLanes() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return 16;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return 8;
  return 4;
}
#else
int DetectLanes() { return 4; }
#endif

void Kernel4(const float* p, const float* b, int out, int in, const float* x, int n, float* y) {
  Kernel<4>(p, b, out, in, x, n, y);
}

}  // namespace

int PackedLinear::Lanes() {
  static const int lanes = DetectLanes();
  return lanes;
}

int PackedLinear::PaddedTokens(int n) { return (n + kTokens - 1) / kTokens * kTokens; }

PackedLinear::PackedLinear(const Eigen::MatrixXf& weight, const Eigen::VectorXf& bias, int lanes)
    : out_(static_cast<int>(weight.rows())),
      in_(static_cast<int>(weight.cols())),
      lanes_(lanes == 4 || ((lanes == 8 || lanes == 16) && lanes <= Lanes()) ? lanes : Lanes()) {
  const int rows = 2 * lanes_;
  const int panels = (out_ + rows - 1) / rows;
  panels_.assign(static_cast<size_t>(panels) * in_ * rows, 0.0f);
  bias_.assign(static_cast<size_t>(panels) * rows, 0.0f);
  for (int p = 0; p < panels; ++p)
    for (int k = 0; k < in_; ++k)
      for (int i = 0; i < rows && p * rows + i < out_; ++i)
        panels_[(static_cast<size_t>(p) * in_ + k) * rows + i] = weight(p * rows + i, k);
  std::copy(bias.data(), bias.data() + out_, bias_.begin());
}

void PackedLinear::Apply(const float* x, int n, float* y) const {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  if (lanes_ == 16) return Kernel16(panels_.data(), bias_.data(), out_, in_, x, n, y);
  if (lanes_ == 8) return Kernel8(panels_.data(), bias_.data(), out_, in_, x, n, y);
#endif
  Kernel4(panels_.data(), bias_.data(), out_, in_, x, n, y);
}

}  // namespace gesture::bert
