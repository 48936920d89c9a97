// Forward-mode dual numbers that nest: Dual<T, K> carries a value of type T and K derivative
// directions of type T, where T is double, ceres::Jet<double, N> or another Dual. The derived models
// (model/derived_dynamics.hpp) need second derivatives of a walker's kinematics (the Christoffel
// symbols), and the simulator differentiates the vector field once more for its sensitivities, so the
// kinematics a user writes once as a template on the scalar type is evaluated on
// Dual<Dual<ceres::Jet<double, N>, nq>, 1>. ceres::Jet itself does not nest (a Jet of Jets does not
// mix with double constants: `0.5 * x` does not compile), which is why this type exists.
//
// Every operation with a double constant is defined (no conversion of the constant to a Dual), so a
// kinematics written for double compiles unchanged: `0.5 * l * sin(q[0])`, `Vec2T<T>(x, z)`.
// Comparisons compare values (as ceres::Jet does). Eigen sees the type through NumTraits and the
// scalar-binary-op traits below; solve linear systems with solve_linear() (model/derived_dynamics.hpp),
// not Eigen's LU (model/dense_solve.hpp says why).
#pragma once

#include <ceres/jet.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <type_traits>

namespace stridemap {

template <class T, int K>
struct Dual {
  T a;
  std::array<T, K> v;

  Dual() : a(0.0) { v.fill(T(0.0)); }
  Dual(double x) : a(x) { v.fill(T(0.0)); }  // NOLINT: constants mix freely
  template <class U = T, std::enable_if_t<!std::is_same_v<U, double>, int> = 0>
  explicit Dual(const T& x) : a(x) {
    v.fill(T(0.0));
  }
  // value x with derivative 1 in direction k
  Dual(const T& x, int k) : a(x) {
    v.fill(T(0.0));
    v[k] = T(1.0);
  }

  Dual& operator+=(const Dual& y) { return *this = *this + y; }
  Dual& operator-=(const Dual& y) { return *this = *this - y; }
  Dual& operator*=(const Dual& y) { return *this = *this * y; }
  Dual& operator/=(const Dual& y) { return *this = *this / y; }
  Dual& operator+=(double y) { a += y; return *this; }
  Dual& operator-=(double y) { a -= y; return *this; }
  Dual& operator*=(double y) { return *this = *this * y; }
  Dual& operator/=(double y) { return *this = *this / y; }

  friend Dual operator+(const Dual& x) { return x; }
  friend Dual operator-(const Dual& x) {
    Dual r;
    r.a = -x.a;
    for (int k = 0; k < K; ++k) r.v[k] = -x.v[k];
    return r;
  }
  friend Dual operator+(const Dual& x, const Dual& y) {
    Dual r;
    r.a = x.a + y.a;
    for (int k = 0; k < K; ++k) r.v[k] = x.v[k] + y.v[k];
    return r;
  }
  friend Dual operator-(const Dual& x, const Dual& y) {
    Dual r;
    r.a = x.a - y.a;
    for (int k = 0; k < K; ++k) r.v[k] = x.v[k] - y.v[k];
    return r;
  }
  friend Dual operator*(const Dual& x, const Dual& y) {
    Dual r;
    r.a = x.a * y.a;
    for (int k = 0; k < K; ++k) r.v[k] = x.a * y.v[k] + x.v[k] * y.a;
    return r;
  }
  friend Dual operator/(const Dual& x, const Dual& y) {
    Dual r;
    const T inv = T(1.0) / y.a;
    r.a = x.a * inv;
    for (int k = 0; k < K; ++k) r.v[k] = (x.v[k] - r.a * y.v[k]) * inv;
    return r;
  }
  friend Dual operator+(const Dual& x, double s) {
    Dual r = x;
    r.a = x.a + s;
    return r;
  }
  friend Dual operator+(double s, const Dual& x) { return x + s; }
  friend Dual operator-(const Dual& x, double s) {
    Dual r = x;
    r.a = x.a - s;
    return r;
  }
  friend Dual operator-(double s, const Dual& x) {
    Dual r = -x;
    r.a = s - x.a;
    return r;
  }
  friend Dual operator*(const Dual& x, double s) {
    Dual r;
    r.a = x.a * s;
    for (int k = 0; k < K; ++k) r.v[k] = x.v[k] * s;
    return r;
  }
  friend Dual operator*(double s, const Dual& x) { return x * s; }
  friend Dual operator/(const Dual& x, double s) { return x * (1.0 / s); }
  friend Dual operator/(double s, const Dual& y) {
    Dual r;
    const T inv = T(1.0) / y.a;
    r.a = s * inv;
    for (int k = 0; k < K; ++k) r.v[k] = -r.a * y.v[k] * inv;
    return r;
  }

  friend bool operator<(const Dual& x, const Dual& y) { return x.a < y.a; }
  friend bool operator>(const Dual& x, const Dual& y) { return x.a > y.a; }
  friend bool operator<=(const Dual& x, const Dual& y) { return x.a <= y.a; }
  friend bool operator>=(const Dual& x, const Dual& y) { return x.a >= y.a; }
  friend bool operator==(const Dual& x, const Dual& y) { return x.a == y.a; }
  friend bool operator!=(const Dual& x, const Dual& y) { return x.a != y.a; }
  friend bool operator<(const Dual& x, double y) { return x.a < y; }
  friend bool operator>(const Dual& x, double y) { return x.a > y; }
  friend bool operator<=(const Dual& x, double y) { return x.a <= y; }
  friend bool operator>=(const Dual& x, double y) { return x.a >= y; }
  friend bool operator==(const Dual& x, double y) { return x.a == y; }
  friend bool operator!=(const Dual& x, double y) { return x.a != y; }
  friend bool operator<(double x, const Dual& y) { return x < y.a; }
  friend bool operator>(double x, const Dual& y) { return x > y.a; }
};

namespace dual_detail {
// f(x) with f(x.a) = fa and f'(x.a) = da: the chain rule in every direction.
template <class T, int K>
Dual<T, K> chain(const Dual<T, K>& x, const T& fa, const T& da) {
  Dual<T, K> r;
  r.a = fa;
  for (int k = 0; k < K; ++k) r.v[k] = da * x.v[k];
  return r;
}
}  // namespace dual_detail

template <class T, int K>
Dual<T, K> sin(const Dual<T, K>& x) {
  using std::cos;
  using std::sin;
  return dual_detail::chain(x, T(sin(x.a)), T(cos(x.a)));
}
template <class T, int K>
Dual<T, K> cos(const Dual<T, K>& x) {
  using std::cos;
  using std::sin;
  return dual_detail::chain(x, T(cos(x.a)), T(-sin(x.a)));
}
template <class T, int K>
Dual<T, K> tan(const Dual<T, K>& x) {
  using std::tan;
  const T t = tan(x.a);
  return dual_detail::chain(x, t, T(1.0 + t * t));
}
template <class T, int K>
Dual<T, K> sqrt(const Dual<T, K>& x) {
  using std::sqrt;
  const T s = sqrt(x.a);
  return dual_detail::chain(x, s, T(0.5 / s));
}
template <class T, int K>
Dual<T, K> exp(const Dual<T, K>& x) {
  using std::exp;
  const T e = exp(x.a);
  return dual_detail::chain(x, e, e);
}
template <class T, int K>
Dual<T, K> log(const Dual<T, K>& x) {
  using std::log;
  return dual_detail::chain(x, T(log(x.a)), T(1.0 / x.a));
}
template <class T, int K>
Dual<T, K> pow(const Dual<T, K>& x, double p) {
  using std::pow;
  return dual_detail::chain(x, T(pow(x.a, p)), T(p * pow(x.a, p - 1.0)));
}
template <class T, int K>
Dual<T, K> asin(const Dual<T, K>& x) {
  using std::asin;
  using std::sqrt;
  return dual_detail::chain(x, T(asin(x.a)), T(1.0 / sqrt(1.0 - x.a * x.a)));
}
template <class T, int K>
Dual<T, K> acos(const Dual<T, K>& x) {
  using std::acos;
  using std::sqrt;
  return dual_detail::chain(x, T(acos(x.a)), T(-1.0 / sqrt(1.0 - x.a * x.a)));
}
template <class T, int K>
Dual<T, K> atan(const Dual<T, K>& x) {
  using std::atan;
  return dual_detail::chain(x, T(atan(x.a)), T(1.0 / (1.0 + x.a * x.a)));
}
template <class T, int K>
Dual<T, K> atan2(const Dual<T, K>& y, const Dual<T, K>& x) {
  using std::atan2;
  Dual<T, K> r;
  r.a = atan2(y.a, x.a);
  const T d = x.a * x.a + y.a * y.a;
  for (int k = 0; k < K; ++k) r.v[k] = (x.a * y.v[k] - y.a * x.v[k]) / d;
  return r;
}
template <class T, int K>
Dual<T, K> abs(const Dual<T, K>& x) {
  return x < 0.0 ? -x : x;
}
template <class T, int K>
bool isfinite(const Dual<T, K>& x) {
  using std::isfinite;
  if (!isfinite(x.a)) return false;
  for (const T& d : x.v)
    if (!isfinite(d)) return false;
  return true;
}

// The double value inside any of the scalar types (double, ceres::Jet, Dual).
inline double value_of(double x) { return x; }
template <class T, int N>
double value_of(const ceres::Jet<T, N>& x) {
  return value_of(x.a);
}
template <class T, int K>
double value_of(const Dual<T, K>& x) {
  return value_of(x.a);
}

}  // namespace stridemap

namespace Eigen {
template <class T, int K>
struct NumTraits<stridemap::Dual<T, K>> : GenericNumTraits<stridemap::Dual<T, K>> {
  using Real = stridemap::Dual<T, K>;
  using NonInteger = stridemap::Dual<T, K>;
  using Nested = stridemap::Dual<T, K>;
  using Literal = stridemap::Dual<T, K>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = (K + 1) * NumTraits<T>::ReadCost,
    AddCost = (K + 1) * NumTraits<T>::AddCost,
    MulCost = (2 * K + 1) * NumTraits<T>::MulCost,
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(-std::numeric_limits<double>::max()); }
  static inline int digits10() { return NumTraits<double>::digits10(); }
};
template <class T, int K, typename BinaryOp>
struct ScalarBinaryOpTraits<stridemap::Dual<T, K>, double, BinaryOp> {
  using ReturnType = stridemap::Dual<T, K>;
};
template <class T, int K, typename BinaryOp>
struct ScalarBinaryOpTraits<double, stridemap::Dual<T, K>, BinaryOp> {
  using ReturnType = stridemap::Dual<T, K>;
};
}  // namespace Eigen
