// y = W x + b for a fixed weight matrix W [out x in] applied to a few token columns at a time: W is stored once
// in panels of kRows output rows, k-major (each panel, in x kRows floats, is read contiguously and stays in L1
// while every block of 6 tokens passes over it). For BERT's shapes (N = a sentence's ~50 tokens, in/out 384 to
// 1536) this avoids re-packing the weights on every product, which Eigen's general GEMM does: 5.3 ms instead of
// 9.6 ms for the six MiniLM layers' products of 42 tokens with AVX-512 (docs/embeddings.md).
//
//   PackedLinear fc(weight, bias);                 // weight [out x in], bias [out]
//   fc.Apply(x.data(), n, y.data());               // x [in x PaddedTokens(n)], y [out x n], column-major
//
// x must hold PaddedTokens(n) columns (a multiple of the token block; the extra ones are read, their results
// dropped). The vector width is chosen at run time: AVX-512F (16 floats), AVX2+FMA (8), else SSE2 (4).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace gesture::bert {

class PackedLinear {
 public:
  PackedLinear() = default;
  // lanes: 0 = Lanes(); 4, or 8 / 16 where Lanes() allows it (tests run every kernel the CPU has).
  PackedLinear(const Eigen::MatrixXf& weight, const Eigen::VectorXf& bias, int lanes = 0);

  int out() const { return out_; }
  int in() const { return in_; }
  // y[:, t] = W x[:, t] + b for t < n.
  void Apply(const float* x, int n, float* y) const;

  static int PaddedTokens(int n);
  // 16, 8 or 4: the float lanes of the kernel this CPU runs (panels hold 2 x lanes rows).
  static int Lanes();

 private:
  int out_ = 0, in_ = 0, lanes_ = 4;
  std::vector<float> panels_;  // ceil(out / R) x in x R with R = 2 lanes, rows past `out` zero
  std::vector<float> bias_;    // padded to the panels' rows
};

}  // namespace gesture::bert
