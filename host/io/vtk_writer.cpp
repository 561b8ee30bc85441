#include "io/vtk_writer.h"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace dfpbf {
namespace {

static_assert(sizeof(float) == 4 && sizeof(int) == 4, "legacy VTK float and int are 32 bits");

// Legacy binary VTK is big-endian. Building the bytes from shifts gives big-endian output on
// any host, which on the usual little-endian host is the byte swap.
void put_be32(std::vector<char>& out, std::uint32_t u) {
  out.push_back(static_cast<char>(u >> 24));
  out.push_back(static_cast<char>(u >> 16));
  out.push_back(static_cast<char>(u >> 8));
  out.push_back(static_cast<char>(u));
}
void put_be(std::vector<char>& out, float v) {
  std::uint32_t u;
  std::memcpy(&u, &v, 4);
  put_be32(out, u);
}
void put_be(std::vector<char>& out, int v) {
  std::uint32_t u;
  std::memcpy(&u, &v, 4);
  put_be32(out, u);
}
void put_be(std::vector<char>& out, const Vec3& p) {
  put_be(out, p.x);
  put_be(out, p.y);
  put_be(out, p.z);
}
void put_text(std::vector<char>& out, const std::string& s) { out.insert(out.end(), s.begin(), s.end()); }

template <class T>
void check_size(const std::vector<T>& a, const char* name, std::size_t n) {
  if (!a.empty() && a.size() != n) {
    throw std::invalid_argument(std::string("write_vtk_particles: ") + name + " has " + std::to_string(a.size()) +
                                " entries but positions has " + std::to_string(n));
  }
}

// One scalar array: header lines, the big-endian values, then the newline VTK's own writer
// puts after binary data (its reader expects the next keyword on a fresh line).
template <class T>
void put_scalars(std::vector<char>& out, const char* name, const char* type, const std::vector<T>& values) {
  put_text(out, std::string("SCALARS ") + name + " " + type + " 1\nLOOKUP_TABLE default\n");
  for (T v : values) put_be(out, v);
  out.push_back('\n');
}

}  // namespace

void write_vtk_particles(const std::string& path, const std::vector<Vec3>& positions,
                         const std::vector<Vec3>& velocities,
                         const std::vector<float>& density_ratio, const std::vector<int>& ids) {
  const std::size_t n = positions.size();
  check_size(velocities, "velocities", n);
  check_size(density_ratio, "density_ratio", n);
  check_size(ids, "ids", n);
  // VERTICES stores 2 ints per point (count, index) and its size field is a 32-bit int.
  if (n > static_cast<std::size_t>(INT_MAX / 2)) {
    throw std::invalid_argument("write_vtk_particles: " + std::to_string(n) + " points exceed legacy VTK's int range");
  }
  const std::string count = std::to_string(n);

  // The whole file is built in memory first, so one fwrite either succeeds or fails cleanly.
  std::vector<char> out;
  out.reserve(256 + n * (12 + 8 + (velocities.empty() ? 0 : 16) + (density_ratio.empty() ? 0 : 4) +
                         (ids.empty() ? 0 : 4)));
  put_text(out, "# vtk DataFile Version 3.0\ndfpbf particles\nBINARY\nDATASET POLYDATA\n");
  put_text(out, "POINTS " + count + " float\n");
  for (const Vec3& p : positions) put_be(out, p);
  out.push_back('\n');
  put_text(out, "VERTICES " + count + " " + std::to_string(2 * n) + "\n");
  for (std::size_t i = 0; i < n; ++i) {
    put_be(out, 1);
    put_be(out, static_cast<int>(i));
  }
  out.push_back('\n');

  if (!velocities.empty() || !density_ratio.empty() || !ids.empty()) {
    put_text(out, "POINT_DATA " + count + "\n");
    if (!velocities.empty()) {
      put_text(out, "VECTORS velocity float\n");
      for (const Vec3& v : velocities) put_be(out, v);
      out.push_back('\n');
      std::vector<float> speed;
      speed.reserve(n);
      // In double, so the squares of large or tiny components neither overflow nor underflow.
      for (const Vec3& v : velocities) {
        const double x = v.x, y = v.y, z = v.z;
        speed.push_back(static_cast<float>(std::sqrt(x * x + y * y + z * z)));
      }
      put_scalars(out, "speed", "float", speed);
    }
    if (!density_ratio.empty()) put_scalars(out, "density_ratio", "float", density_ratio);
    if (!ids.empty()) put_scalars(out, "id", "int", ids);
  }

  const std::string partial = path + ".partial";
  std::FILE* f = std::fopen(partial.c_str(), "wb");
  if (!f) throw std::runtime_error("vtk: cannot open " + partial + ": " + std::strerror(errno));
  const bool written = std::fwrite(out.data(), 1, out.size(), f) == out.size() && std::fflush(f) == 0;
  const int write_err = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    const int err = written ? errno : write_err;
    std::remove(partial.c_str());  // a half file is of no use to anyone
    throw std::runtime_error("vtk: cannot write " + partial + ": " + std::strerror(err));
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(partial.c_str());
    throw std::runtime_error("vtk: cannot rename " + partial + " to " + path + ": " + std::strerror(err));
  }
}

}  // namespace dfpbf
