// The constant-density constraint of section 2.3: density (eq. 5), the alpha factor (eq. 11),
// lambda (eq. 9/11) and the position correction (eq. 12). One definition for both backends.
#pragma once

#include "cuda/core/host_device.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/neighbour_lanes.cuh"
#include "cuda/physics/neighbourhood.cuh"

#include <cstdint>
#include <type_traits>

namespace dfpbf {

// rho_i / rho0 = V W(0) + sum_j V W_ij + sum_b V_b W_ib   (eq. 5 with Akinci boundary volumes)
template <class Lanes = SingleLane>
DFPBF_HD inline float density_ratio(uint32_t i, const Neighbourhood& nb, const Lanes& lanes = Lanes{}) {
  const Vec3 xi = nb.x[i];
  float fluid = 0.0f;
  for_each_neighbour(nb.fluid, i, lanes, [&](uint32_t j) { fluid += nb.kernel.w(length_squared(xi - nb.x[j])); });
  float boundary = 0.0f;
  for_each_neighbour(nb.boundary, i, lanes, [&](uint32_t b) {
    boundary += nb.boundary_volume[b] * nb.kernel.w(length_squared(xi - nb.boundary_x[b]));
  });
  return nb.volume * (nb.kernel.w(0.0f) + lanes.sum(fluid)) + lanes.sum(boundary);
}

// alpha_i = -1 / (|sum_j V grad W_ij + sum_b V_b grad W_ib|^2 + sum_j |V grad W_ij|^2 + eps)
// (eq. 11). Boundary particles cannot move, so they enter the first sum only.
template <class Lanes = SingleLane>
DFPBF_HD inline float alpha_factor(uint32_t i, const Neighbourhood& nb, float epsilon, const Lanes& lanes = Lanes{}) {
  const Vec3 xi = nb.x[i];
  Vec3 fluid_sum{0.0f, 0.0f, 0.0f};
  float squares = 0.0f;
  for_each_neighbour(nb.fluid, i, lanes, [&](uint32_t j) {
    const Vec3 xij = xi - nb.x[j];
    const Vec3 g = nb.kernel.grad(xij, length_squared(xij));
    fluid_sum += g;
    squares += length_squared(g);
  });
  Vec3 boundary_sum{0.0f, 0.0f, 0.0f};
  for_each_neighbour(nb.boundary, i, lanes, [&](uint32_t b) {
    const Vec3 xib = xi - nb.boundary_x[b];
    boundary_sum += nb.boundary_volume[b] * nb.kernel.grad(xib, length_squared(xib));
  });
  const Vec3 sum = nb.volume * lanes.sum(fluid_sum) + lanes.sum(boundary_sum);
  return -1.0f / (length_squared(sum) + nb.volume * nb.volume * lanes.sum(squares) + epsilon);
}

// alpha_i (eq. 11) and rho_i / rho0 (eq. 5) from one walk of the rows, for the step's first
// density iteration at the same positions: each sum is formed exactly as alpha_factor() and
// density_ratio() form it (the same terms in the same order), so the bits are theirs.
struct AlphaAndDensity {
  float alpha;
  float density;
};

template <class Lanes = SingleLane>
DFPBF_HD inline AlphaAndDensity alpha_and_density(uint32_t i, const Neighbourhood& nb, float epsilon,
                                                  const Lanes& lanes = Lanes{}) {
  const Vec3 xi = nb.x[i];
  Vec3 fluid_sum{0.0f, 0.0f, 0.0f};
  float squares = 0.0f, fluid_w = 0.0f;
  for_each_neighbour(nb.fluid, i, lanes, [&](uint32_t j) {
    const Vec3 xij = xi - nb.x[j];
    float w;
    Vec3 g;
    nb.kernel.w_and_grad(xij, length_squared(xij), w, g);
    fluid_w += w;
    fluid_sum += g;
    squares += length_squared(g);
  });
  Vec3 boundary_sum{0.0f, 0.0f, 0.0f};
  float boundary_w = 0.0f;
  for_each_neighbour(nb.boundary, i, lanes, [&](uint32_t b) {
    const Vec3 xib = xi - nb.boundary_x[b];
    float w;
    Vec3 g;
    nb.kernel.w_and_grad(xib, length_squared(xib), w, g);
    boundary_w += nb.boundary_volume[b] * w;
    boundary_sum += nb.boundary_volume[b] * g;
  });
  const Vec3 sum = nb.volume * lanes.sum(fluid_sum) + lanes.sum(boundary_sum);
  const float alpha = -1.0f / (length_squared(sum) + nb.volume * nb.volume * lanes.sum(squares) + epsilon);
  return AlphaAndDensity{alpha, nb.volume * (nb.kernel.w(0.0f) + lanes.sum(fluid_w)) + lanes.sum(boundary_w)};
}

// lambda_i = C_i alpha_i (eq. 11). The inequality constraint of DFPBF (C_i <= 0, eq. 7) acts only
// on compressed particles; PBF's equality constraint acts on every particle.
DFPBF_HD inline float constraint_lambda(float c, float alpha, bool inequality) {
  if (inequality && c <= 0.0f) return 0.0f;
  return c * alpha;
}

// Warm start (docs/physics.md, not in the paper): a step may begin from the share theta of the
// last step's summed multipliers ("carried", <= 0: it pushes particles apart). The paper's
// inequality constraint never pulls, so a carried push that is no longer wanted (the particle
// is now expanded, C_i < 0) would stay; this gives back up to what the constraint asks for,
// C_i alpha_i > 0, and never more than is carried. Returns the lambda to apply and lowers the
// carried share by what was given back. With nothing carried it is constraint_lambda() exactly.
DFPBF_HD inline float warm_lambda(float c, float alpha, bool inequality, float& carried) {
  const float lambda = constraint_lambda(c, alpha, inequality);
  if (!inequality || c >= 0.0f || carried >= 0.0f) return lambda;
  const float want = c * alpha;  // > 0 since alpha < 0
  const float given = want < -carried ? want : -carried;
  carried += given;
  return lambda + given;
}

// The carried share of the last step's summed multipliers, theta * sum, no lower than `floor`
// (-solver.warm_start_cap / D0: the push that corrects a compression of the cap). Why the floor:
// deep in a tall column the carried pushes grow with the depth (at the floor of the 1M tall dam
// break up to the multiplier of a 19 % compression in its first steps, 2 % at 73.4k), and the
// correction of such a push is a small difference of large terms (the fluid above pushing down,
// the floor up). Carried into a step whose neighbours have moved, the balance breaks and leaves
// particle-sized noise: uncapped, the 1M run had 1,198 corrections over the trust region at
// step 23 and 236,311 at step 26; with a cap of 2 %, none in 30 steps (bench/RESULTS.md).
DFPBF_HD inline float carried_multiplier(float theta, float sum, float floor) {
  const float c = theta * sum;
  return c < floor ? floor : c;
}

// Macklin & Mueller's artificial pressure s_corr = -k (W_ij / W(dq h))^n; k = 0 switches it off.
struct TensileCorrection {
  float k;
  float n;
  float inv_w_dq;  // 1 / W(dq h)
};

// dx_i = sum_j V (lambda_i + lambda_j + s_corr) grad W_ij + sum_b V_b lambda_i grad W_ib   (eq. 12).
// The same sum with lambda^v is the velocity correction of eq. (20).
template <class Lanes = SingleLane>
DFPBF_HD inline Vec3 constraint_correction(uint32_t i, const Neighbourhood& nb, const float* lambda,
                                           TensileCorrection scorr, const Lanes& lanes = Lanes{}) {
  const Vec3 xi = nb.x[i];
  const float li = lambda[i];
  Vec3 fluid{0.0f, 0.0f, 0.0f};
  for_each_neighbour(nb.fluid, i, lanes, [&](uint32_t j) {
    const Vec3 xij = xi - nb.x[j];
    const float r2 = length_squared(xij);
    float coeff = li + lambda[j];
    if (scorr.k > 0.0f) coeff -= scorr.k * powf(nb.kernel.w(r2) * scorr.inv_w_dq, scorr.n);
    // With the inequality most multipliers are 0, and so is the term: adding 0 * grad W (a signed
    // zero) leaves the sum's bits as they are, so one thread skips the gradient's square root and
    // division. (Lanes keep the plain loop: a branch there would split the group.)
    if constexpr (std::is_same_v<Lanes, SingleLane>) {
      if (coeff == 0.0f) return;
    }
    fluid += coeff * nb.kernel.grad(xij, r2);
  });
  // lambda_i is the same for the whole lane group, so the branch is too.
  Vec3 boundary{0.0f, 0.0f, 0.0f};
  if (li != 0.0f) {
    for_each_neighbour(nb.boundary, i, lanes, [&](uint32_t b) {
      const Vec3 xib = xi - nb.boundary_x[b];
      boundary += nb.boundary_volume[b] * nb.kernel.grad(xib, length_squared(xib));
    });
    boundary = lanes.sum(boundary);
  }
  return nb.volume * lanes.sum(fluid) + li * boundary;
}

}  // namespace dfpbf
