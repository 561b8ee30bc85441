// Smoothing kernels with support radius h (= 4r): the cubic spline, and Poly6 with the Spiky
// gradient for classic PBF (Macklin & Mueller 2013). docs/physics.md gives the formulas.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"

namespace dfpbf {

enum class KernelType : int { cubic = 0, poly6_spiky = 1 };

struct SphKernel {
  KernelType type;
  float h;
  float h2;
  float inv_h;
  float w_coeff;     // cubic: sigma = 8/(pi h^3); poly6: 315/(64 pi h^9)
  float grad_coeff;  // cubic: 6 sigma / h; spiky: -45/(pi h^6)

  // W as a function of the squared distance, so that the common "out of support" test costs
  // no square root.
  DFPBF_HD float w(float r2) const {
    if (r2 >= h2) return 0.0f;
    if (type == KernelType::cubic) {
      const float q = sqrtf(r2) * inv_h;
      if (q <= 0.5f) return w_coeff * (6.0f * q * q * (q - 1.0f) + 1.0f);
      const float t = 1.0f - q;
      return w_coeff * 2.0f * t * t * t;
    }
    const float t = h2 - r2;
    return w_coeff * t * t * t;
  }

  // grad W at x (the vector from the neighbour to the particle), r2 = |x|^2.
  DFPBF_HD Vec3 grad(Vec3 x, float r2) const {
    if (r2 >= h2 || r2 <= 1e-20f * h2) return Vec3{0.0f, 0.0f, 0.0f};
    const float r = sqrtf(r2);
    float dw_dr_over_r;
    if (type == KernelType::cubic) {
      const float q = r * inv_h;
      const float dwdq = q <= 0.5f ? q * (3.0f * q - 2.0f) : -(1.0f - q) * (1.0f - q);
      dw_dr_over_r = grad_coeff * dwdq / r;
    } else {
      const float t = h - r;
      dw_dr_over_r = grad_coeff * t * t / r;
    }
    return dw_dr_over_r * x;
  }

  // w(r2) and grad(x, r2) with one square root: the same expressions, so the same bits as the
  // two calls (for a walk that needs both, alpha_and_density()).
  DFPBF_HD void w_and_grad(Vec3 x, float r2, float& w_out, Vec3& grad_out) const {
    w_out = 0.0f;
    grad_out = Vec3{0.0f, 0.0f, 0.0f};
    if (r2 >= h2) return;
    if (type != KernelType::cubic) {
      w_out = w(r2);
      grad_out = grad(x, r2);
      return;
    }
    const float r = sqrtf(r2);
    const float q = r * inv_h;
    if (q <= 0.5f) {
      w_out = w_coeff * (6.0f * q * q * (q - 1.0f) + 1.0f);
    } else {
      const float t = 1.0f - q;
      w_out = w_coeff * 2.0f * t * t * t;
    }
    if (r2 <= 1e-20f * h2) return;
    const float dwdq = q <= 0.5f ? q * (3.0f * q - 2.0f) : -(1.0f - q) * (1.0f - q);
    grad_out = (grad_coeff * dwdq / r) * x;
  }
};

inline SphKernel make_sph_kernel(KernelType type, float h) {
  const double pi = 3.14159265358979323846;
  const double hd = h;
  SphKernel k{};
  k.type = type;
  k.h = h;
  k.h2 = h * h;
  k.inv_h = 1.0f / h;
  if (type == KernelType::cubic) {
    const double sigma = 8.0 / (pi * hd * hd * hd);
    k.w_coeff = static_cast<float>(sigma);
    k.grad_coeff = static_cast<float>(6.0 * sigma / hd);
  } else {
    k.w_coeff = static_cast<float>(315.0 / (64.0 * pi * std::pow(hd, 9)));
    k.grad_coeff = static_cast<float>(-45.0 / (pi * std::pow(hd, 6)));
  }
  return k;
}

}  // namespace dfpbf
