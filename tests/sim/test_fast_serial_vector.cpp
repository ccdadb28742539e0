// The compiled N_Vector kernels must give bit-for-bit the results of SUNDIALS' own serial
// kernels (with fused operations enabled), for every special case of their dispatch.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <random>
#include <vector>

#include "sim/fast_serial_vector.h"

namespace {

constexpr int kLen = 37;  // odd, so vectorised loops also run their remainder

struct Context {
  SUNContext ctx = nullptr;
  Context() { SUNContext_Create(nullptr, &ctx); }
  ~Context() { SUNContext_Free(&ctx); }
};

// Two families of vectors with identical contents: `ref` with SUNDIALS' kernels, `ours` with ours.
struct Pair {
  std::vector<N_Vector> ref, ours;
  Pair(SUNContext ctx, int count, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    N_Vector r0 = N_VNew_Serial(kLen, ctx), o0 = N_VNew_Serial(kLen, ctx);
    N_VEnableFusedOps_Serial(r0, SUNTRUE);
    ermcsi::install_fast_serial_ops(o0);
    for (int k = 0; k < count; ++k) {
      N_Vector r = k == 0 ? r0 : N_VClone(r0), o = k == 0 ? o0 : N_VClone(o0);
      for (int i = 0; i < kLen; ++i) {
        // Some exact zeros and positive entries, for the mask, test and quotient kernels.
        const double v = i % 7 == 3 ? 0.0 : u(rng);
        NV_Ith_S(r, i) = NV_Ith_S(o, i) = (k % 3 == 2) ? std::abs(v) + 0.1 : v;
      }
      ref.push_back(r);
      ours.push_back(o);
    }
  }
  ~Pair() {
    for (N_Vector v : ref) N_VDestroy(v);
    for (N_Vector v : ours) N_VDestroy(v);
  }
  bool same() const {
    for (size_t k = 0; k < ref.size(); ++k)
      if (std::memcmp(N_VGetArrayPointer(ref[k]), N_VGetArrayPointer(ours[k]),
                      kLen * sizeof(double)) != 0)
        return false;
    return true;
  }
};

bool bits_equal(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("fast serial kernels: element-wise operations match SUNDIALS bit for bit",
          "[sim][nvector]") {
  Context c;
  std::mt19937 rng(7);
  const double g = 0.37;
  const std::vector<std::pair<double, double>> coefficients = {
      {1, 1}, {1, -1}, {-1, 1}, {1, g}, {g, 1}, {-1, g}, {g, -1}, {g, g}, {g, -g}, {g, -0.61}};
  for (const auto& ab : coefficients)
    for (int alias = 0; alias < 3; ++alias) {
      const double a = ab.first, b = ab.second;  // named copies: lambdas cannot capture bindings
      Pair p(c.ctx, 3, rng);
      const auto run = [&](std::vector<N_Vector>& v) {
        N_Vector z = alias == 0 ? v[2] : alias == 1 ? v[0] : v[1];
        N_VLinearSum(a, v[0], b, v[1], z);
      };
      run(p.ref);
      run(p.ours);
      INFO("a = " << a << ", b = " << b << ", alias " << alias);
      CHECK(p.same());
    }
  for (double s : {1.0, -1.0, g})
    for (int alias = 0; alias < 2; ++alias) {
      Pair p(c.ctx, 2, rng);
      N_VScale(s, p.ref[0], p.ref[alias]);
      N_VScale(s, p.ours[0], p.ours[alias]);
      CHECK(p.same());
    }
  Pair p(c.ctx, 4, rng);
  for (auto* v : {&p.ref, &p.ours}) {
    auto& x = *v;
    N_VProd(x[0], x[1], x[3]);
    N_VDiv(x[3], x[2], x[3]);
    N_VAbs(x[0], x[1]);
    N_VInv(x[2], x[2]);
    N_VAddConst(x[1], 0.25, x[0]);
    N_VCompare(0.5, x[3], x[1]);
  }
  CHECK(p.same());
  Pair q(c.ctx, 2, rng);
  for (auto* v : {&q.ref, &q.ours}) N_VConst(-3.5, (*v)[1]);
  CHECK(q.same());
}

TEST_CASE("fast serial kernels: reductions match SUNDIALS bit for bit", "[sim][nvector]") {
  Context c;
  std::mt19937 rng(11);
  Pair p(c.ctx, 3, rng);  // vector 2 is positive: a weight and a mask
  const auto& r = p.ref;
  const auto& o = p.ours;
  CHECK(bits_equal(N_VDotProd(r[0], r[1]), N_VDotProd(o[0], o[1])));
  CHECK(bits_equal(N_VMaxNorm(r[0]), N_VMaxNorm(o[0])));
  CHECK(bits_equal(N_VWrmsNorm(r[0], r[2]), N_VWrmsNorm(o[0], o[2])));
  CHECK(bits_equal(N_VWrmsNormMask(r[0], r[2], r[1]), N_VWrmsNormMask(o[0], o[2], o[1])));
  CHECK(bits_equal(N_VMin(r[0]), N_VMin(o[0])));
  CHECK(bits_equal(N_VWL2Norm(r[0], r[2]), N_VWL2Norm(o[0], o[2])));
  CHECK(bits_equal(N_VL1Norm(r[1]), N_VL1Norm(o[1])));
  CHECK(bits_equal(N_VMinQuotient(r[1], r[0]), N_VMinQuotient(o[1], o[0])));
  CHECK(bits_equal(N_VWSqrSumLocal(r[0], r[2]), N_VWSqrSumLocal(o[0], o[2])));
  CHECK(N_VInvTest(r[0], r[1]) == N_VInvTest(o[0], o[1]));  // r[0] has exact zeros
  CHECK(N_VInvTest(r[2], r[1]) == N_VInvTest(o[2], o[1]));
  CHECK(N_VConstrMask(r[0], r[1], r[2]) == N_VConstrMask(o[0], o[1], o[2]));
  CHECK(p.same());
}

TEST_CASE("fast serial kernels: fused and vector-array operations match SUNDIALS bit for bit",
          "[sim][nvector]") {
  Context c;
  std::mt19937 rng(13);
  double coef[6] = {1.0, -0.7, 0.3, 1.0, -1.0, 2.5};
  for (int nvec = 1; nvec <= 6; ++nvec)
    for (int in_place = 0; in_place < 2; ++in_place)
      for (double c0 : {1.0, 0.45}) {
        Pair p(c.ctx, 7, rng);
        coef[0] = c0;
        for (auto* v : {&p.ref, &p.ours}) {
          N_Vector X[6];
          for (int i = 0; i < nvec; ++i) X[i] = (*v)[static_cast<size_t>(i)];
          N_VLinearCombination(nvec, coef, X, in_place ? X[0] : (*v)[6]);
        }
        INFO("linear combination of " << nvec << ", in place " << in_place << ", c0 " << c0);
        CHECK(p.same());
      }
  for (int nvec = 1; nvec <= 3; ++nvec)
    for (int in_place = 0; in_place < 2; ++in_place) {
      Pair p(c.ctx, 7, rng);
      for (auto* v : {&p.ref, &p.ours}) {
        N_Vector Y[3], Z[3];
        for (int i = 0; i < nvec; ++i) {
          Y[i] = (*v)[static_cast<size_t>(1 + i)];
          Z[i] = (*v)[static_cast<size_t>(4 + i)];
        }
        N_VScaleAddMulti(nvec, coef + 1, (*v)[0], Y, in_place ? Y : Z);
      }
      INFO("scale-add-multi of " << nvec << ", in place " << in_place);
      CHECK(p.same());
    }
  {
    Pair p(c.ctx, 4, rng);
    double ref[3], ours[3];
    N_Vector Yr[3] = {p.ref[1], p.ref[2], p.ref[3]}, Yo[3] = {p.ours[1], p.ours[2], p.ours[3]};
    N_VDotProdMulti(3, p.ref[0], Yr, ref);
    N_VDotProdMulti(3, p.ours[0], Yo, ours);
    for (int i = 0; i < 3; ++i) CHECK(bits_equal(ref[i], ours[i]));
  }
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{{1, 1}, {0.3, 1}, {0.3, -0.2}}) {
    Pair p(c.ctx, 6, rng);
    for (auto* v : {&p.ref, &p.ours}) {
      auto& x = *v;
      N_Vector X[2] = {x[0], x[1]}, Y[2] = {x[2], x[3]}, Z[2] = {x[4], x[5]};
      N_VLinearSumVectorArray(2, a, X, b, Y, Z);
      double s[2] = {0.5, -2.0};
      N_VScaleVectorArray(2, s, Z, X);
      N_VConstVectorArray(1, 0.125, Y);
    }
    CHECK(p.same());
  }
  {
    Pair p(c.ctx, 5, rng);  // vector 2 is positive: the weight
    double nr[2], no[2];
    N_Vector Xr[2] = {p.ref[0], p.ref[1]}, Wr[2] = {p.ref[2], p.ref[2]};
    N_Vector Xo[2] = {p.ours[0], p.ours[1]}, Wo[2] = {p.ours[2], p.ours[2]};
    N_VWrmsNormVectorArray(2, Xr, Wr, nr);
    N_VWrmsNormVectorArray(2, Xo, Wo, no);
    CHECK(bits_equal(nr[0], no[0]));
    CHECK(bits_equal(nr[1], no[1]));
    N_VWrmsNormMaskVectorArray(2, Xr, Wr, p.ref[4], nr);
    N_VWrmsNormMaskVectorArray(2, Xo, Wo, p.ours[4], no);
    CHECK(bits_equal(nr[0], no[0]));
    CHECK(bits_equal(nr[1], no[1]));
  }
  for (int nsum = 1; nsum <= 4; ++nsum) {
    Pair p(c.ctx, 12, rng);
    for (auto* v : {&p.ref, &p.ours}) {
      auto& x = *v;
      // Linear combination of nsum vector arrays of two vectors each.
      N_Vector A0[2] = {x[0], x[1]}, A1[2] = {x[2], x[3]}, A2[2] = {x[4], x[5]},
               A3[2] = {x[6], x[7]};
      N_Vector* XX[4] = {A0, A1, A2, A3};
      N_Vector Z[2] = {x[8], x[9]};
      N_VLinearCombinationVectorArray(2, nsum, coef, XX, Z);
      // Scale-add-multi of one array into nsum arrays.
      N_Vector X1[2] = {x[10], x[11]};
      N_Vector* YY[4] = {A0, A1, A2, A3};
      N_VScaleAddMultiVectorArray(2, nsum, coef + 1, X1, YY, YY);
    }
    INFO("vector-array combinations with " << nsum << " terms");
    CHECK(p.same());
  }
}
