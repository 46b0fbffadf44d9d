// Module gemm: linear-layer products on pre-packed weights (AVX-512 kernel; Eigen's product in portable builds).
// Linear-layer products with pre-packed weights: y = x W^T + b for nn.Linear weights W [out x in], single-threaded,
// for callers that already split their rows across threads (the Perceiver engine's tiles, the bench's sgemm).
//
// Usage:
//   gesture::gemm::PackedWeights w(weight.data(), out, in, /*ld=*/in);      // once, e.g. at model construction
//   // or per call into caller storage: auto v = gemm::Pack(src, out, in, ld, transposed, buffer);
//   // rows of x [rows x in] (row stride ldx) -> out [rows x out] (row stride ldo)
//   gesture::gemm::LinearForward({x, rows, ldx}, w, bias, {y, ldo}, /*accumulate=*/false);  // y = x W^T + b
//   gesture::gemm::LinearForward({x, rows, ldx}, w, nullptr, {y, ldo}, true);               // y += x W^T
//
// Why: the engine's time is almost all Linear products, and Eigen's general product (both operands repacked on
// every call) reaches about 70% of a Zen 5 core's FMA peak in them. Weights never change, so they are packed once into
// panels of 32 output features, k-major ([in x 32] per panel, padded with zeros past `out`); a call reads 12 activation
// rows at a time in place, or, when their stride is a multiple of 4 KiB (one k of all 12 rows in one L1 set: 1024-float
// rows), copies them first into an L1-resident buffer of a stride that cannot alias (callers that own their activations
// pad the stride instead, as the Perceiver engine's FFN hidden rows do: 1040 floats); a 12 x 32 register tile (24 zmm
// accumulators, one broadcast and two FMAs per row and k) sweeps the weight panels of one block of half the L2 (512
// KiB), k in passes of 256-512. Rows past a multiple of 12 take a smaller register tile, output features past a
// multiple of 32 masked loads and stores, so any shape is exact. Measured on the reference Zen 5 (1 thread, busy
// machine): ~210 GFLOP/s in the engine's shapes ([512 x 256] x [256 x 1024] and back), ~97% of the FMA peak (~218),
// against Eigen's ~150. Results differ from Eigen's only by summation order (k ascending within a pass).
//
// The AVX-512 kernel is compiled where the compiler targets AVX-512F (the default -march=native build on such a
// CPU; kHaveKernel tells). Elsewhere (-DGESTURE_PORTABLE=ON, AVX2 machines) PackedWeights keeps the plain
// [out x in] copy and LinearForward is Eigen's product, with the same contract. Neither path allocates per call.
#pragma once

#include <cstddef>
#include <memory>

namespace gesture::gemm {

#if defined(__AVX512F__)
inline constexpr bool kHaveKernel = true;
#else
inline constexpr bool kHaveKernel = false;
#endif

// Register tile: kRows activation rows x kCols output features.
inline constexpr int kRows = 12;
inline constexpr int kCols = 32;

// Packed [out x in] weights anywhere (PackedWeights::view(), or Pack into caller storage).
struct PackedView {
  const float* data = nullptr;
  int out = 0, in = 0;
};

// Floats that Pack writes for [out x in].
size_t PackedSize(int out, int in);
// Packs W [out x in] into `buffer` (PackedSize(out, in) floats; 64-byte alignment is fastest) and returns the view:
// W(o, k) = w[o * ld + k], or with `transposed` w[k * ld + o] (the source is W^T [in x out]). For operands that
// change per call, e.g. attention: scores = Q K^T packs K ([keys x head_dim]) as is, P V packs V transposed.
// No allocation. Throws Error "gemm.shape" like the constructor below (ld checked against the source width).
PackedView Pack(const float* w, int out, int in, int ld, bool transposed, float* buffer);

class PackedWeights {
 public:
  PackedWeights() = default;
  // `weight`: [out x in] row-major with row stride `ld` >= in (nn.Linear's layout). Copies; the source may go.
  // Throws Error "gemm.shape" when out < 1, in < 1 or ld < in.
  PackedWeights(const float* weight, int out, int in, int ld);
  PackedWeights(const PackedWeights& other);
  PackedWeights& operator=(const PackedWeights& other);
  PackedWeights(PackedWeights&&) noexcept = default;
  PackedWeights& operator=(PackedWeights&&) noexcept = default;

  int out() const { return out_; }
  int in() const { return in_; }
  bool empty() const { return out_ == 0; }
  // Packed floats: kernel build, ceil(out / 32) panels of [in x 32]; portable build, out x in.
  size_t size() const { return size_; }
  const float* data() const { return data_.get(); }
  PackedView view() const { return {data_.get(), out_, in_}; }

 private:
  struct Free {
    void operator()(float* p) const;
  };
  int out_ = 0, in_ = 0;
  size_t size_ = 0;
  std::unique_ptr<float[], Free> data_;  // 64-byte aligned
};

// Activations: `rows` rows of in() floats, row r at data + r * ld.
struct ConstRows {
  const float* data = nullptr;
  int rows = 0;
  int ld = 0;
};
// Output: row r at data + r * ld, out() floats each.
struct OutRows {
  float* data = nullptr;
  int ld = 0;
};

// out = (accumulate ? out : 0) + x W^T + (bias ? bias : 0), bias [out()] or nullptr. Single-threaded; x and out
// must not overlap. Throws Error "gemm.shape" when x.ld < in(), out.ld < out() or x.rows < 0.
void LinearForward(ConstRows x, const PackedWeights& w, const float* bias, OutRows out, bool accumulate);
void LinearForward(ConstRows x, PackedView w, const float* bias, OutRows out, bool accumulate);

}  // namespace gesture::gemm
