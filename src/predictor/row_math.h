// The engine's elementwise math on contiguous rows of floats: GELU, the softmax's exp, LayerNorm and scaling.
//
// Usage (x: n floats, in place unless an output is named):
//   rows::GeluInPlace(x, n);                                   // x = GELU(x), exact-erf GELU to ~1e-6
//   rows::ShiftScaleGeluInPlace(x, shift, scale, bias, n);     // x = GELU((x + shift) * scale + bias)
//   const float sum = rows::ExpShiftedInPlace(x, n, rows::Max(x, n));   // x = exp(x - max), returns the sum
//   rows::LayerNorm(x, n, gamma, beta, eps, out);              // out = (x - mean) / sigma * gamma + beta
//   rows::Scale(x, n, s);                                      // x *= s
//
// Why not Eigen's array expressions: on this project's Zen 5 VM, Eigen's elementwise loops (one packet per
// iteration, the expression's pointers reloaded from memory after every store) ran at half speed in the VM's slow
// phases (GELU 24 -> 38 us per 128 x 1024 row block), while plain vector loops kept their speed (GELU
// 22 -> 25 us). Built with AVX-512F these are AVX-512 loops with masked tails; elsewhere (-DGESTURE_PORTABLE=ON,
// AVX2 machines) the same math through Eigen, with the same contracts. Accuracy: docs/predictor.md.
#pragma once

namespace gesture::predictor::rows {

// GELU(x) = 0.5 x (1 + erf(x / sqrt 2)). AVX-512: erf from a table of 16 degree-4 pieces fitted by
// fit_gelu_table.py, relu(x) exactly for |x| >= 4 sqrt 2; max abs error 3.6e-7 on [-12, 12] (row_math_test;
// the portable build's Eigen erf: 1.1e-6).
void GeluInPlace(float* x, int n);
// x[k] = GELU((x[k] + shift[k]) * scale + bias[k]) (the folded first FFN's epilogue, PerceiverModel).
void ShiftScaleGeluInPlace(float* x, const float* shift, float scale, const float* bias, int n);

// Largest of x[0..n), n >= 1.
float Max(const float* x, int n);
// x[k] = exp(x[k] - shift) for x[k] <= shift (softmax rows); returns the sum of the new x. AVX-512: e^r by a
// degree-7 polynomial after range reduction by ln 2, within 1 ulp of the correctly rounded value.
float ExpShiftedInPlace(float* x, int n, float shift);

// 1 / sqrt(variance + eps) of x[0..n) (population variance, two passes); `mean` receives the mean.
float MeanInvStd(const float* x, int n, float eps, float& mean);
// out = (x - mean) / sqrt(var + eps) * gamma + beta; out may be x.
void LayerNorm(const float* x, int n, const float* gamma, const float* beta, float eps, float* out);

// x *= s.
void Scale(float* x, int n, float s);

}  // namespace gesture::predictor::rows
