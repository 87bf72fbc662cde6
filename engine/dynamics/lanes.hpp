#pragma once
// Spatial algebra on four lanes at once, for GS_GRADIENT_CLONES kernels that run one formula
// over four bodies or joints (structure-of-arrays data: component c of item k at [c][k]).
// A 3-vector is three V4s (x, y, z of four items); a spatial vector two 3-vectors. Every
// function is always_inline and takes references, so it is compiled inside each copy of the
// calling kernel (AVX2 in the x86-64-v3 copy) and no V4 crosses a call (gradient_clones.hpp).
// Internal to the analytic derivatives; no Eigen here.

#include "dynamics/gradient_clones.hpp"

namespace gs::lanes {

using simd::V4;

#define GS_LANES_INLINE [[gnu::always_inline]] inline

/// Four 3-vectors.
struct V3 {
  V4 x, y, z;
};
/// Four numbers, wrapped: returning a bare V4 would change the ABI between the copies.
struct L1 {
  V4 v;
};

GS_LANES_INLINE V3 operator+(const V3& a, const V3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
GS_LANES_INLINE V3 operator-(const V3& a, const V3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
GS_LANES_INLINE V3 operator*(const L1& s, const V3& a) {
  return {s.v * a.x, s.v * a.y, s.v * a.z};
}
GS_LANES_INLINE V3 operator*(double s, const V3& a) {
  return {s * a.x, s * a.y, s * a.z};
}
GS_LANES_INLINE V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
GS_LANES_INLINE L1 dot(const V3& a, const V3& b) {
  return {a.x * b.x + a.y * b.y + a.z * b.z};
}

/// Four symmetric 3x3 matrices: xx, yy, zz, xy, xz, yz.
struct Sym3 {
  V4 xx, yy, zz, xy, xz, yz;
};
GS_LANES_INLINE V3 operator*(const Sym3& J, const V3& a) {
  return {J.xx * a.x + J.xy * a.y + J.xz * a.z, J.xy * a.x + J.yy * a.y + J.yz * a.z,
          J.xz * a.x + J.yz * a.y + J.zz * a.z};
}

/// Four spatial motions [lin; ang] or forces [force; moment], as in derivatives_analytic.cpp.
struct Sp {
  V3 lin, ang;
};
GS_LANES_INLINE Sp operator+(const Sp& a, const Sp& b) {
  return {a.lin + b.lin, a.ang + b.ang};
}
GS_LANES_INLINE Sp operator-(const Sp& a, const Sp& b) {
  return {a.lin - b.lin, a.ang - b.ang};
}
GS_LANES_INLINE Sp operator*(double s, const Sp& a) {
  return {s * a.lin, s * a.ang};
}
GS_LANES_INLINE Sp operator*(const L1& s, const Sp& a) {
  return {s * a.lin, s * a.ang};
}
/// m × n: a motion's cross product with a motion.
GS_LANES_INLINE Sp crossMotion(const Sp& m, const Sp& n) {
  return {cross(m.ang, n.lin) + cross(m.lin, n.ang), cross(m.ang, n.ang)};
}
/// m ×* f: a motion's cross product with a force.
GS_LANES_INLINE Sp crossForce(const Sp& m, const Sp& f) {
  return {cross(m.ang, f.lin), cross(m.ang, f.ang) + cross(m.lin, f.lin)};
}

/// Four spatial inertias at the S origin: mass m, first moment h, rotational inertia J about
/// the origin (m = 0 for a rate İ).
struct Inertia {
  V4 m;
  V3 h;
  Sym3 J;
};
GS_LANES_INLINE Sp operator*(const Inertia& I, const Sp& x) {
  return {L1{I.m} * x.lin - cross(I.h, x.ang), cross(I.h, x.lin) + I.J * x.ang};
}
/// İ x for a rate (its mass is zero): [−ḣ × x_ang; ḣ × x_lin + J̇ x_ang].
GS_LANES_INLINE Sp rateTimes(const V3& hdot, const Sym3& Jdot, const Sp& x) {
  return {V3{} - cross(hdot, x.ang), cross(hdot, x.lin) + Jdot * x.ang};
}

// Loads and stores of lanes k…k+3 of SoA rows: `rows` points at row `c` of an array
// double[rows][N]; a 3-vector takes rows c, c+1, c+2.
template <int N>
GS_LANES_INLINE void load(V4& o, const double (*rows)[N], int c, int k) {
  GS_LOAD4(o, &rows[c][k]);
}
template <int N>
GS_LANES_INLINE void store(double (*rows)[N], int c, int k, const V4& o) {
  GS_STORE4(&rows[c][k], o);
}
template <int N>
GS_LANES_INLINE V3 load3(const double (*rows)[N], int c, int k) {
  V3 o;
  load(o.x, rows, c, k);
  load(o.y, rows, c + 1, k);
  load(o.z, rows, c + 2, k);
  return o;
}
template <int N>
GS_LANES_INLINE void store3(double (*rows)[N], int c, int k, const V3& o) {
  store(rows, c, k, o.x);
  store(rows, c + 1, k, o.y);
  store(rows, c + 2, k, o.z);
}
template <int N>
GS_LANES_INLINE Sp loadSp(const double (*rows)[N], int c, int k) {
  return {load3(rows, c, k), load3(rows, c + 3, k)};
}
template <int N>
GS_LANES_INLINE void storeSp(double (*rows)[N], int c, int k, const Sp& o) {
  store3(rows, c, k, o.lin);
  store3(rows, c + 3, k, o.ang);
}
template <int N>
GS_LANES_INLINE Sym3 loadSym3(const double (*rows)[N], int c,
                              int k) {  // rows c…c+5: xx yy zz xy xz yz
  const V3 d = load3(rows, c, k), o = load3(rows, c + 3, k);
  return {d.x, d.y, d.z, o.x, o.y, o.z};
}
template <int N>
GS_LANES_INLINE void storeSym3(double (*rows)[N], int c, int k, const Sym3& o) {
  store3(rows, c, k, V3{o.xx, o.yy, o.zz});
  store3(rows, c + 3, k, V3{o.xy, o.xz, o.yz});
}

}  // namespace gs::lanes
