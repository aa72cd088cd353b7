// Three doubles that the vectoriser sees through, the type the contact law is written on
// (contact_law.hpp) so that the pair pass's `#pragma omp simd` loop and the scalar wall pass run
// the same code: Eigen's Vec3 copies, made conditional by a select, stay whole-object moves that
// GCC 12 will not turn into masked vector operations, and the loop stays scalar.
#pragma once

#include "scaleup/dem.hpp"

#include <vector>

namespace scaleup::dem {

struct V3 {
  double x, y, z;
};

[[gnu::always_inline]] inline V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
[[gnu::always_inline]] inline V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
[[gnu::always_inline]] inline V3 operator*(double s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
[[gnu::always_inline]] inline double dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
[[gnu::always_inline]] inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// Per component, so that a conditional vector is three selects, not a branch.
[[gnu::always_inline]] inline V3 select(bool take, const V3& a, const V3& b) {
  return {take ? a.x : b.x, take ? a.y : b.y, take ? a.z : b.z};
}

// Where the scalar wall pass meets the law, from and back to the particles' Eigen vectors.
[[gnu::always_inline]] inline V3 v3(const Vec3& a) { return {a.x(), a.y(), a.z()}; }
[[gnu::always_inline]] inline Vec3 vec3(const V3& a) { return {a.x, a.y, a.z}; }

// Vec3 arrays as flat doubles (Eigen stores a Vector3d as three contiguous doubles), indexed so
// that the vectoriser sees a base plus a scaled index and can gather.
// An empty array (a term the scene compiles out keeps none) has no element to ask for its data:
// reading through its null data() is undefined (UBSan's finding), so it gives a null pointer.
static_assert(sizeof(Vec3) == 3 * sizeof(double));
[[gnu::always_inline]] inline const double* flat(const std::vector<Vec3>& a) {
  return a.empty() ? nullptr : a.data()->data();
}
[[gnu::always_inline]] inline double* flat(std::vector<Vec3>& a) { return a.empty() ? nullptr : a.data()->data(); }
[[gnu::always_inline]] inline V3 load(const double* a, int i) { return {a[3 * i], a[3 * i + 1], a[3 * i + 2]}; }
[[gnu::always_inline]] inline void store(double* a, int i, const V3& b) {
  a[3 * i] = b.x, a[3 * i + 1] = b.y, a[3 * i + 2] = b.z;
}

}  // namespace scaleup::dem
