// The reference's coarse correction (docs/physics.md, "The coarse correction"), written from the
// description in double precision, apart from the engine's coarse_pressure.cuh: the cells are
// the engine's solver grid (cells of h (1 + 1e-4), two of margin around the container), each
// fluid particle spread over the eight cells around it by its trilinear (cloud-in-cell) shares.
#include "reference/reference_solver.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace dfpbf::reference {

namespace {
enum Cell { kAir, kFluid, kWall };

struct Grid {
  glm::dvec3 origin;
  double cell;
  long nx, ny, nz;
  long count() const { return nx * ny * nz; }
  long key(long x, long y, long z) const { return (z * ny + y) * nx + x; }
  bool inside(long x, long y, long z) const { return x >= 0 && y >= 0 && z >= 0 && x < nx && y < ny && z < nz; }
  long key_of(const glm::dvec3& p) const {
    const glm::dvec3 u = (p - origin) / cell;
    return key(static_cast<long>(std::floor(u.x)), static_cast<long>(std::floor(u.y)),
               static_cast<long>(std::floor(u.z)));
  }
};

Grid solver_grid(const Scene& scene, double h) {
  Grid g;
  g.cell = h * (1.0 + 1e-4);
  g.origin = scene.container.min - glm::dvec3(2.0 * g.cell);
  const glm::dvec3 size = scene.container.max - scene.container.min;
  g.nx = static_cast<long>(std::ceil(size.x / g.cell)) + 4;
  g.ny = static_cast<long>(std::ceil(size.y / g.cell)) + 4;
  g.nz = static_cast<long>(std::ceil(size.z / g.cell)) + 4;
  return g;
}

// The six face neighbours, in the engine's order (+x, -x, +y, -y, +z, -z).
const long kFace[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

// The cells of one step's problem: counts, sources, types, pressure.
struct Problem {
  Grid g;
  std::vector<double> fill, source, p;  // fill: the shares over a full cell's count
  std::vector<int> type;

  template <class F>
  void each_face(long c, F&& f) const {
    const long x = c % g.nx, y = (c / g.nx) % g.ny, z = c / (g.nx * g.ny);
    for (int k = 0; k < 6; ++k) {
      const long X = x + kFace[k][0], Y = y + kFace[k][1], Z = z + kFace[k][2];
      if (g.inside(X, Y, Z)) f(k, g.key(X, Y, Z));
    }
  }
  // From a fluid cell's centre towards the air cell a, the surface lies sqrt(2 fill_a) cells away
  // (a flat surface d cells past a's centre leaves a (1 - d)^2 / 2 full), held to [0.1, 1].
  double gap(long a) const { return std::clamp(std::sqrt(2.0 * std::max(fill[a], 0.0)), 0.1, 1.0); }
};

// The weight of a share's tent (1 - |t| over t in [-1, 1]) within [lo, hi].
double tent_within(double lo, double hi) {
  const auto below = [](double t) {
    t = std::clamp(t, -1.0, 1.0);
    return t <= 0.0 ? 0.5 * (1.0 + t) * (1.0 + t) : 1.0 - 0.5 * (1.0 - t) * (1.0 - t);
  };
  return below(hi) - below(lo);
}

// Fills over the part of each cell's shares inside the container (a cell a wall cuts, full of
// water, is full); then fluid where the cell is at least half full (its centre in the fluid) and
// overlaps the container by more than 1 % of a cell, a wall where a body's particles are or where
// the cell reaches more than 1 % of a cell past a container face (the container's own particles
// lie on its faces, some of them cell faces), air elsewhere.
void classify(Problem& pb, const Scene& scene, const std::vector<long>& body_particles) {
  const Grid& g = pb.g;
  const glm::dvec3 &bmin = scene.container.min, &bmax = scene.container.max;
  const double slack = 0.01 * g.cell;
  pb.type.assign(g.count(), kAir);
  for (long z = 0; z < g.nz; ++z)
    for (long y = 0; y < g.ny; ++y)
      for (long x = 0; x < g.nx; ++x) {
        const long c = g.key(x, y, z);
        const glm::dvec3 lo = g.origin + g.cell * glm::dvec3(x, y, z), centre = lo + glm::dvec3(0.5 * g.cell);
        double accessible = 1.0;
        bool past = false, outside = false;
        for (int a = 0; a < 3; ++a) {
          accessible *= tent_within((bmin[a] - centre[a]) / g.cell, (bmax[a] - centre[a]) / g.cell);
          past = past || lo[a] < bmin[a] - slack || lo[a] + g.cell > bmax[a] + slack;
          outside = outside || lo[a] + g.cell < bmin[a] + slack || lo[a] > bmax[a] - slack;
        }
        pb.fill[c] = accessible > 0.0 ? pb.fill[c] / accessible : 0.0;
        pb.type[c] = pb.fill[c] >= 0.5 && !outside ? kFluid : (body_particles[c] > 0 || past) ? kWall : kAir;
      }
}

// A p >= B, p >= 0, complementary: the 7-point Laplacian, p = 0 at the surface (ghost fluid),
// closed walls; red-black projected SOR from pb.p (the last step's pressure in fluid cells).
void solve_pressure(Problem& pb, int sweeps, double omega) {
  const long cells = pb.g.count();
  std::vector<double> diagonal(cells, 1.0);
  for (long c = 0; c < cells; ++c)
    if (pb.type[c] != kFluid) pb.p[c] = 0.0;
  for (long c = 0; c < cells; ++c) {
    if (pb.type[c] != kFluid) continue;
    double d = 1e-4;
    pb.each_face(c, [&](int, long k) {
      d += pb.type[k] == kFluid ? 1.0 : pb.type[k] == kAir ? 1.0 / pb.gap(k) : 0.0;
    });
    diagonal[c] = d;
  }
  for (int sweep = 0; sweep < sweeps; ++sweep)
    for (int colour = 0; colour < 2; ++colour)
      for (long c = 0; c < cells; ++c) {
        const long x = c % pb.g.nx, y = (c / pb.g.nx) % pb.g.ny, z = c / (pb.g.nx * pb.g.ny);
        if (pb.type[c] != kFluid || ((x + y + z) & 1) != colour) continue;
        double s = pb.source[c];
        pb.each_face(c, [&](int, long k) { s += pb.type[k] == kFluid ? pb.p[k] : 0.0; });
        pb.p[c] = std::max(0.0, (1.0 - omega) * pb.p[c] + omega * s / diagonal[c]);
      }
}

// Centre values: p in fluid; in air the fluid faces' p through 0 at the surface; in a wall the
// fluid face's p extrapolated along the face.
std::vector<double> centre_values(const Problem& pb) {
  const Grid& g = pb.g;
  std::vector<double> centre(g.count(), 0.0);
  for (long c = 0; c < g.count(); ++c) {
    if (pb.type[c] == kFluid) {
      centre[c] = pb.p[c];
      continue;
    }
    double s = 0.0;
    int m = 0;
    pb.each_face(c, [&](int f, long k) {
      if (pb.type[k] != kFluid) return;
      ++m;
      if (pb.type[c] == kAir) {
        s += pb.p[k] * (1.0 - 1.0 / pb.gap(c));
        return;
      }
      const long x = k % g.nx + kFace[f][0], y = (k / g.nx) % g.ny + kFace[f][1], z = k / (g.nx * g.ny) + kFace[f][2];
      double far = pb.p[k];
      if (g.inside(x, y, z)) {
        const long b = g.key(x, y, z);
        far = pb.type[b] == kFluid ? pb.p[b] : pb.type[b] == kAir ? 0.0 : pb.p[k];
      }
      s += 2.0 * pb.p[k] - far;
    });
    centre[c] = m > 0 ? s / m : 0.0;
  }
  return centre;
}

// -grad p at x, trilinear over the centres around it (indices held to the grid).
glm::dvec3 down_the_gradient(const Grid& g, const std::vector<double>& centre, const glm::dvec3& x) {
  const glm::dvec3 u = (x - g.origin) / g.cell - glm::dvec3(0.5);
  const glm::dvec3 lo = glm::floor(u), t = u - lo;
  glm::dvec3 grad(0.0);
  for (int corner = 0; corner < 8; ++corner) {
    const int o[3] = {corner & 1, (corner >> 1) & 1, (corner >> 2) & 1};
    const long cx = std::clamp(static_cast<long>(lo.x) + o[0], 0L, g.nx - 1);
    const long cy = std::clamp(static_cast<long>(lo.y) + o[1], 0L, g.ny - 1);
    const long cz = std::clamp(static_cast<long>(lo.z) + o[2], 0L, g.nz - 1);
    const double v = centre[g.key(cx, cy, cz)];
    glm::dvec3 w, dw;
    for (int a = 0; a < 3; ++a) {
      w[a] = o[a] ? t[a] : 1.0 - t[a];
      dw[a] = o[a] ? 1.0 : -1.0;
    }
    grad += v * glm::dvec3(dw.x * w.y * w.z, w.x * dw.y * w.z, w.x * w.y * dw.z);
  }
  return -grad / g.cell;
}

// Particle at x: the cells of the 2 x 2 x 2 block of centres around it, with their trilinear
// shares (those of cells past the grid dropped).
template <class F>
void each_share(const Grid& g, const glm::dvec3& x, F&& f) {
  const glm::dvec3 u = (x - g.origin) / g.cell - glm::dvec3(0.5);
  const glm::dvec3 lo = glm::floor(u), t = u - lo;
  for (int corner = 0; corner < 8; ++corner) {
    const long o[3] = {corner & 1, (corner >> 1) & 1, (corner >> 2) & 1};
    const long cx = static_cast<long>(lo.x) + o[0], cy = static_cast<long>(lo.y) + o[1],
               cz = static_cast<long>(lo.z) + o[2];
    if (!g.inside(cx, cy, cz)) continue;
    double w = 1.0;
    for (int a = 0; a < 3; ++a) w *= o[a] ? t[a] : 1.0 - t[a];
    f(g.key(cx, cy, cz), w);
  }
}
}  // namespace

void ReferenceSolver::coarse_correction() {
  Problem pb;
  pb.g = solver_grid(scene_, h_);
  const std::size_t n = xp_.size();
  const long cells = pb.g.count();
  pb.fill.assign(cells, 0.0);
  pb.source.assign(cells, 0.0);
  const double full = pb.g.cell * pb.g.cell * pb.g.cell / volume_;  // particles that fill a cell
  rho_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    rho_[i] = density_ratio(i);
    each_share(pb.g, xp_[i], [&](long c, double w) {
      pb.fill[c] += w / full;
      pb.source[c] += w * (rho_[i] - 1.0);
    });
  }
  std::vector<long> body_particles(cells, 0);
  for (std::size_t b = 0; b < xb_.size(); ++b)
    if (body_of_[b] != 0) ++body_particles[pb.g.key_of(xb_[b])];
  classify(pb, scene_, body_particles);
  for (long c = 0; c < cells; ++c)
    if (pb.type[c] != kFluid) pb.source[c] = 0.0;
  if (coarse_pressure_.size() != static_cast<std::size_t>(cells)) coarse_pressure_.assign(cells, 0.0);
  pb.p = coarse_pressure_;
  solve_pressure(pb, scene_.solver.coarse_sweeps, scene_.solver.coarse_omega);
  coarse_pressure_ = pb.p;
  const std::vector<double> centre = centre_values(pb);
  std::vector<glm::dvec3> d(n);
  for (std::size_t i = 0; i < n; ++i) d[i] = down_the_gradient(pb.g, centre, xp_[i]);
  // The first-order change of each rho_i / rho0 under the move, spread by the same shares; the
  // step s fits the compressed fluid cells' sources B_c + s dB_c = 0 by least squares.
  std::vector<double> change(cells, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double dc = 0.0;
    for (int j : nf_[i]) dc += volume_ * glm::dot(kernel_gradient(xp_[i] - xp_[j]), d[i] - d[j]);
    for (int b : nb_[i]) dc += vb_[b] * glm::dot(kernel_gradient(xp_[i] - xb_[b]), d[i]);
    each_share(pb.g, xp_[i], [&](long c, double w) { change[c] += w * dc; });
  }
  double num = 0.0, den = 0.0;
  for (long c = 0; c < cells; ++c) {
    if (pb.type[c] != kFluid || pb.source[c] <= 0.0) continue;
    num += pb.source[c] * change[c];
    den += change[c] * change[c];
  }
  if (!(den > 0.0 && num < 0.0)) return;
  move_by(d, -num / den);
}

// x*_i += s d_i, within the trust region, then the container clamp, as every correction.
void ReferenceSolver::move_by(const std::vector<glm::dvec3>& d, double s) {
  const double bound = scene_.solver.max_correction * scene_.particle_radius;
  const double r = scene_.particle_radius;
  for (std::size_t i = 0; i < xp_.size(); ++i) {
    glm::dvec3 step = s * d[i];
    const double len = glm::length(step);
    if (bound > 0.0 && len > bound) {
      step *= bound / len;
      ++bounded_corrections_;
    }
    xp_[i] += step;
    if (scene_.clamp_to_container)
      for (int a = 0; a < 3; ++a)
        xp_[i][a] = std::min(std::max(xp_[i][a], scene_.container.min[a] + r), scene_.container.max[a] - r);
  }
}

}  // namespace dfpbf::reference
