#include "predictor/row_math.h"

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <numbers>
#include <unsupported/Eigen/SpecialFunctions>

#if defined(__AVX512F__)
#include <immintrin.h>
// GCC 12's AVX-512 intrinsics (_mm512_undefined_ps: `__m512 __Y = __Y;`) trip -Wuninitialized wherever a shuffle,
// permute or masked max is inlined into plain code (GCC bug 105593, fixed in 13; CMakeLists.txt silences the
// -Wmaybe- form for the same reason).
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ < 13
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#endif

namespace gesture::predictor::rows {
namespace {

using ArrayMap = Eigen::Map<Eigen::ArrayXf>;
using ConstArrayMap = Eigen::Map<const Eigen::ArrayXf>;

#if defined(__AVX512F__)

// lanes [q, n) of a 16-lane step, all 16 when n - q >= 16
inline __mmask16 Tail(int n, int q) { return n - q >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << (n - q)) - 1); }

// All 16 lanes combined by `op` (add, max) through lane shuffles, in a fixed order.
template <typename Op>
inline float AcrossLanes(__m512 v, Op op) {
  v = op(v, _mm512_shuffle_f32x4(v, v, _MM_SHUFFLE(1, 0, 3, 2)));
  v = op(v, _mm512_shuffle_f32x4(v, v, _MM_SHUFFLE(2, 3, 0, 1)));
  v = op(v, _mm512_permute_ps(v, _MM_SHUFFLE(1, 0, 3, 2)));
  v = op(v, _mm512_permute_ps(v, _MM_SHUFFLE(2, 3, 0, 1)));
  return _mm512_cvtss_f32(v);
}
inline float LaneSum(__m512 v) {
  return AcrossLanes(v, [](__m512 a, __m512 b) { return _mm512_add_ps(a, b); });
}
inline float LaneMax(__m512 v) {
  return AcrossLanes(v, [](__m512 a, __m512 b) { return _mm512_max_ps(a, b); });
}

// GELU(x) = x / 2 + |x| h(|x|), h(a) = erf(a / sqrt 2) / 2: on [0, 4 sqrt 2) a degree-4 polynomial per interval of
// 16, looked up by lane (vpermps); relu(x) exactly beyond (erf rounds to +-1 there). Coefficients fitted in
// 40-digit arithmetic by src/predictor/fit_gelu_table.py (row k: the coefficient of t^k, t = |x| - i width).
// Measured: max abs error 3.6e-7 on [-12, 12] (a rational erf approximation: 1.1e-6), 17.0 instead of 21.8 us
// per 128 x 1024: the lookups run beside the FMAs instead of a division and 10 more of them.
alignas(64) constexpr float kGeluTable[5][16] = {
    {0.000000000e+00f, 1.381632388e-01f, 2.602499127e-01f, 3.555777669e-01f, 4.213503301e-01f, 4.614500403e-01f,
     4.830525815e-01f, 4.933358431e-01f, 4.976611435e-01f, 4.992686510e-01f, 4.997965395e-01f, 4.999496937e-01f,
     4.999889433e-01f, 4.999978542e-01f, 4.999996424e-01f, 4.999999404e-01f},
    {3.989318311e-01f, 3.747648895e-01f, 3.106997013e-01f, 2.273193151e-01f, 1.467710733e-01f, 8.362724632e-02f,
     4.204870015e-02f, 1.865730621e-02f, 7.305184845e-03f, 2.524025971e-03f, 7.695404347e-04f, 2.070328483e-04f,
     4.914876990e-05f, 1.029550367e-05f, 1.903006705e-06f, 3.103756399e-07f},
    {2.854171908e-04f, -6.609293818e-02f, -1.099132374e-01f, -1.207481101e-01f, -1.039688885e-01f, -7.401522994e-02f,
     -4.461193830e-02f, -2.305638976e-02f, -1.029489841e-02f, -3.990798257e-03f, -1.347568352e-03f, -3.973093990e-04f,
     -1.024611338e-04f, -2.314329504e-05f, -4.583344435e-06f, -7.965155078e-07f},
    {-6.893695891e-02f, -5.598458648e-02f, -2.544694580e-02f, 6.282703951e-03f, 2.600212768e-02f, 3.046410531e-02f,
     2.465815283e-02f, 1.568803377e-02f, 8.216991089e-03f, 3.623352153e-03f, 1.362328418e-03f, 4.402511404e-04f,
     1.229456102e-04f, 2.978439625e-05f, 6.277165994e-06f, 1.153403787e-06f},
    {8.340278640e-03f, 2.067672648e-02f, 2.193671092e-02f, 1.401909813e-02f, 3.541859100e-03f, -3.747878131e-03f,
     -6.172658410e-03f, -5.270382389e-03f, -3.300365992e-03f, -1.650743186e-03f, -6.833673106e-04f, -2.385672851e-04f,
     -7.102782547e-05f, -1.816786789e-05f, -4.012958016e-06f, -7.683067338e-07f},
};
constexpr float kGeluWidth = 0.3535533845424652f;                            // 4 sqrt 2 / 16
constexpr float kGeluClamp = static_cast<float>(4.0 * std::numbers::sqrt2);  // h = 1/2 to float precision beyond

inline __m512 Gelu(__m512 x) {
  const __m512 ax = _mm512_abs_ps(x);
  const __m512i interval =
      _mm512_cvttps_epi32(_mm512_min_ps(_mm512_mul_ps(ax, _mm512_set1_ps(1.0f / kGeluWidth)), _mm512_set1_ps(15.0f)));
  const __m512 t = _mm512_fnmadd_ps(_mm512_cvtepi32_ps(interval), _mm512_set1_ps(kGeluWidth), ax);
  __m512 h = _mm512_permutexvar_ps(interval, _mm512_load_ps(kGeluTable[4]));
  h = _mm512_fmadd_ps(h, t, _mm512_permutexvar_ps(interval, _mm512_load_ps(kGeluTable[3])));
  h = _mm512_fmadd_ps(h, t, _mm512_permutexvar_ps(interval, _mm512_load_ps(kGeluTable[2])));
  h = _mm512_fmadd_ps(h, t, _mm512_permutexvar_ps(interval, _mm512_load_ps(kGeluTable[1])));
  h = _mm512_fmadd_ps(h, t, _mm512_permutexvar_ps(interval, _mm512_load_ps(kGeluTable[0])));
  const __m512 gelu = _mm512_fmadd_ps(ax, h, _mm512_mul_ps(x, _mm512_set1_ps(0.5f)));
  const __mmask16 outside = _mm512_cmp_ps_mask(ax, _mm512_set1_ps(kGeluClamp), _CMP_GE_OQ);
  return _mm512_mask_max_ps(gelu, outside, x, _mm512_setzero_ps());
}

// e^x for x <= 0: x = n ln 2 + r with |r| <= ln 2 / 2 (ln 2 in two parts, so r is exact), e^r by the Cephes
// polynomial, 2^n applied by vscalefps; x below -87.3 (e^x < 1.2e-38) is clamped there. Measured: within 1 ulp of
// the correctly rounded e^x at every 64th float of [-87.3, 0].
inline __m512 ExpNonPositive(__m512 x) {
  x = _mm512_max_ps(x, _mm512_set1_ps(-87.3f));
  const __m512 n = _mm512_roundscale_ps(_mm512_mul_ps(x, _mm512_set1_ps(1.44269504088896341f)),
                                        _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m512 r = _mm512_fnmadd_ps(n, _mm512_set1_ps(0.693359375f), x);
  r = _mm512_fnmadd_ps(n, _mm512_set1_ps(-2.12194440e-4f), r);
  __m512 p = _mm512_set1_ps(1.9875691500e-4f);
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.3981999507e-3f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(8.3334519073e-3f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(4.1665795894e-2f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.6666665459e-1f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(5.0000001201e-1f));
  const __m512 y = _mm512_add_ps(_mm512_fmadd_ps(p, _mm512_mul_ps(r, r), r), _mm512_set1_ps(1.0f));
  return _mm512_scalef_ps(y, n);
}

#endif

}  // namespace

#if defined(__AVX512F__)

namespace {

// Runs step(q, mask) over x[0..n) in 16-lane steps: full steps with all lanes set (the compiler drops the masks of
// the inlined loads and stores: with masks on every step GELU took 32.8 instead of 26.4 us per 128 x 1024 on
// this Zen 5 VM), then one masked tail.
template <typename Step>
inline void ForEachStep(int n, Step&& step) {
  int q = 0;
  for (; q + 16 <= n; q += 16) step(q, __mmask16(0xFFFF));
  if (q < n) step(q, Tail(n, q));
}

inline __m512 Load(const float* p, __mmask16 m) {
  return m == 0xFFFF ? _mm512_loadu_ps(p) : _mm512_maskz_loadu_ps(m, p);
}
inline void Store(float* p, __mmask16 m, __m512 v) {
  if (m == 0xFFFF) _mm512_storeu_ps(p, v);
  else _mm512_mask_storeu_ps(p, m, v);
}

}  // namespace

void GeluInPlace(float* x, int n) {
  ForEachStep(n, [&](int q, __mmask16 m) { Store(x + q, m, Gelu(Load(x + q, m))); });
}

void ShiftScaleGeluInPlace(float* x, const float* shift, float scale, const float* bias, int n) {
  const __m512 s = _mm512_set1_ps(scale);
  ForEachStep(n, [&](int q, __mmask16 m) {
    const __m512 v = _mm512_add_ps(Load(x + q, m), Load(shift + q, m));
    Store(x + q, m, Gelu(_mm512_fmadd_ps(v, s, Load(bias + q, m))));
  });
}

float Max(const float* x, int n) {
  __m512 vmax = _mm512_set1_ps(-std::numeric_limits<float>::infinity());
  ForEachStep(n, [&](int q, __mmask16 m) { vmax = _mm512_mask_max_ps(vmax, m, vmax, Load(x + q, m)); });
  return LaneMax(vmax);
}

float ExpShiftedInPlace(float* x, int n, float shift) {
  const __m512 s = _mm512_set1_ps(shift);
  __m512 sum = _mm512_setzero_ps();
  ForEachStep(n, [&](int q, __mmask16 m) {
    const __m512 e = ExpNonPositive(_mm512_sub_ps(Load(x + q, m), s));
    Store(x + q, m, e);
    sum = _mm512_mask_add_ps(sum, m, sum, e);
  });
  return LaneSum(sum);
}

// Sums in four accumulators (steps 4j..4j+3 at a time), so they are not one chain of dependent adds.
template <typename Term>
inline float SumOfSteps(int n, Term&& term) {
  __m512 a = _mm512_setzero_ps(), b = a, c = a, d = a;
  int q = 0;
  for (; q + 64 <= n; q += 64) {
    a = _mm512_add_ps(a, term(q, __mmask16(0xFFFF)));
    b = _mm512_add_ps(b, term(q + 16, __mmask16(0xFFFF)));
    c = _mm512_add_ps(c, term(q + 32, __mmask16(0xFFFF)));
    d = _mm512_add_ps(d, term(q + 48, __mmask16(0xFFFF)));
  }
  for (; q + 16 <= n; q += 16) a = _mm512_add_ps(a, term(q, __mmask16(0xFFFF)));
  if (q < n) b = _mm512_add_ps(b, term(q, Tail(n, q)));
  return LaneSum(_mm512_add_ps(_mm512_add_ps(a, b), _mm512_add_ps(c, d)));
}

float MeanInvStd(const float* x, int n, float eps, float& mean) {
  const float inv_n = 1.0f / static_cast<float>(n);
  mean = SumOfSteps(n, [&](int q, __mmask16 m) { return Load(x + q, m); }) * inv_n;
  const __m512 vmean = _mm512_set1_ps(mean);
  const float squares = SumOfSteps(n, [&](int q, __mmask16 m) {
    const __m512 d = _mm512_maskz_sub_ps(m, Load(x + q, m), vmean);
    return _mm512_mul_ps(d, d);
  });
  return 1.0f / std::sqrt(squares * inv_n + eps);
}

void LayerNorm(const float* x, int n, const float* gamma, const float* beta, float eps, float* out) {
  float mean = 0.0f;
  const float inv_std = MeanInvStd(x, n, eps, mean);
  const __m512 scale = _mm512_set1_ps(inv_std), vmean = _mm512_set1_ps(mean);
  ForEachStep(n, [&](int q, __mmask16 m) {
    // (x - mean) first: x * inv_std - mean * inv_std loses the row's small deviations when inv_std is large
    const __m512 normalized = _mm512_mul_ps(_mm512_sub_ps(Load(x + q, m), vmean), scale);
    Store(out + q, m, _mm512_fmadd_ps(normalized, Load(gamma + q, m), Load(beta + q, m)));
  });
}

void Scale(float* x, int n, float s) {
  const __m512 v = _mm512_set1_ps(s);
  ForEachStep(n, [&](int q, __mmask16 m) { Store(x + q, m, _mm512_mul_ps(Load(x + q, m), v)); });
}

#else  // the same math through Eigen

void GeluInPlace(float* x, int n) {
  ArrayMap a(x, n);
  a = 0.5f * a * (1.0f + (a * static_cast<float>(1.0 / std::numbers::sqrt2)).erf());
}

void ShiftScaleGeluInPlace(float* x, const float* shift, float scale, const float* bias, int n) {
  ArrayMap a(x, n);
  a = (a + ConstArrayMap(shift, n)) * scale + ConstArrayMap(bias, n);
  GeluInPlace(x, n);
}

float Max(const float* x, int n) { return ConstArrayMap(x, n).maxCoeff(); }

float ExpShiftedInPlace(float* x, int n, float shift) {
  ArrayMap a(x, n);
  a = (a - shift).exp();
  return a.sum();
}

float MeanInvStd(const float* x, int n, float eps, float& mean) {
  const ConstArrayMap a(x, n);
  const float inv_n = 1.0f / static_cast<float>(n);
  mean = a.sum() * inv_n;
  return 1.0f / std::sqrt((a - mean).square().sum() * inv_n + eps);
}

void LayerNorm(const float* x, int n, const float* gamma, const float* beta, float eps, float* out) {
  float mean = 0.0f;
  const float inv_std = MeanInvStd(x, n, eps, mean);
  ArrayMap(out, n) = (ConstArrayMap(x, n) - mean) * inv_std * ConstArrayMap(gamma, n) + ConstArrayMap(beta, n);
}

void Scale(float* x, int n, float s) { ArrayMap(x, n) *= s; }

#endif

}  // namespace gesture::predictor::rows
