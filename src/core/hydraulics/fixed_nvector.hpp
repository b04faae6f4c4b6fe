#pragma once
// Private: vector operations of a serial N_Vector specialised for a fixed length known at
// compile time. CVODE spends most of a servo period of the 18-state plant in generic
// N_Vector calls (WRMS norms, linear sums: about 60 per period); with the length fixed the
// compiler unrolls and vectorises them. Installed on the plant's state vector only;
// every vector CVODE clones from it inherits these operations.
//
// Only the operations CVODE's BDF/Newton path uses are replaced; the rest keep the
// serial implementation. Each checks nothing: the plant creates the vector with length N.

#include <cmath>

#include <nvector/nvector_serial.h>

namespace motioncue::detail {

template <int N>
struct FixedNVector {
  static double* d(N_Vector v) { return NV_DATA_S(v); }

  static void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
    const double *xd = d(x), *yd = d(y);
    double* zd = d(z);
    for (int i = 0; i < N; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
  static void constant(realtype c, N_Vector z) {
    double* zd = d(z);
    for (int i = 0; i < N; ++i) zd[i] = c;
  }
  static void prod(N_Vector x, N_Vector y, N_Vector z) {
    const double *xd = d(x), *yd = d(y);
    double* zd = d(z);
    for (int i = 0; i < N; ++i) zd[i] = xd[i] * yd[i];
  }
  static void div(N_Vector x, N_Vector y, N_Vector z) {
    const double *xd = d(x), *yd = d(y);
    double* zd = d(z);
    for (int i = 0; i < N; ++i) zd[i] = xd[i] / yd[i];
  }
  static void scale(realtype c, N_Vector x, N_Vector z) {
    const double* xd = d(x);
    double* zd = d(z);
    for (int i = 0; i < N; ++i) zd[i] = c * xd[i];
  }
  static void abs(N_Vector x, N_Vector z) {
    const double* xd = d(x);
    double* zd = d(z);
    for (int i = 0; i < N; ++i) zd[i] = std::abs(xd[i]);
  }
  static void inv(N_Vector x, N_Vector z) {
    const double* xd = d(x);
    double* zd = d(z);
    for (int i = 0; i < N; ++i) zd[i] = 1.0 / xd[i];
  }
  static void add_const(N_Vector x, realtype b, N_Vector z) {
    const double* xd = d(x);
    double* zd = d(z);
    for (int i = 0; i < N; ++i) zd[i] = xd[i] + b;
  }
  static realtype wsqrsum(N_Vector x, N_Vector w) {
    const double *xd = d(x), *wd = d(w);
    double s = 0.0;
    for (int i = 0; i < N; ++i) {
      const double p = xd[i] * wd[i];
      s += p * p;
    }
    return s;
  }
  static realtype wrms_norm(N_Vector x, N_Vector w) { return std::sqrt(wsqrsum(x, w) / N); }
  static realtype max_norm(N_Vector x) {
    const double* xd = d(x);
    double m = 0.0;
    for (int i = 0; i < N; ++i) m = std::max(m, std::abs(xd[i]));
    return m;
  }
  static realtype dot(N_Vector x, N_Vector y) {
    const double *xd = d(x), *yd = d(y);
    double s = 0.0;
    for (int i = 0; i < N; ++i) s += xd[i] * yd[i];
    return s;
  }
  static int linear_combination(int nv, realtype* c, N_Vector* X, N_Vector z) {
    double* zd = d(z);
    double acc[N];
    const double* x0 = d(X[0]);
    for (int i = 0; i < N; ++i) acc[i] = c[0] * x0[i];
    for (int j = 1; j < nv; ++j) {
      const double* xj = d(X[j]);
      for (int i = 0; i < N; ++i) acc[i] += c[j] * xj[i];
    }
    for (int i = 0; i < N; ++i) zd[i] = acc[i];
    return 0;
  }
  static int scale_add_multi(int nv, realtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
    const double* xd = d(x);
    for (int j = 0; j < nv; ++j) {
      const double* yd = d(Y[j]);
      double* zd = d(Z[j]);
      for (int i = 0; i < N; ++i) zd[i] = a[j] * xd[i] + yd[i];
    }
    return 0;
  }

  static void install(N_Vector v) {
    N_Vector_Ops o = v->ops;
    o->nvlinearsum = linear_sum;
    o->nvconst = constant;
    o->nvprod = prod;
    o->nvdiv = div;
    o->nvscale = scale;
    o->nvabs = abs;
    o->nvinv = inv;
    o->nvaddconst = add_const;
    o->nvwrmsnorm = wrms_norm;
    o->nvwsqrsumlocal = wsqrsum;
    o->nvmaxnorm = max_norm;
    o->nvdotprod = dot;
    o->nvlinearcombination = linear_combination;
    o->nvscaleaddmulti = scale_add_multi;
  }
};

}  // namespace motioncue::detail
