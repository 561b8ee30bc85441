// Rigid bodies' meshes (host/scene/mesh.h) and their Poisson-disk boundary sampling
// (host/scene/surface_sampling.h): the shipped meshes are closed, oriented and of the volume
// their shapes have; broken meshes are refused naming the file and the edge; samples keep their
// distance, cover the surface and repeat from their seed.
#include "scene/mesh.h"
#include "scene/surface_sampling.h"

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <cstdlib>
#include <iterator>
#include <random>

using namespace dfpbf;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string mesh_path(const char* name) { return std::string(DFPBF_SOURCE_DIR) + "/scenes/meshes/" + name; }

// A unit cube's OBJ text, each face two counter-clockwise triangles seen from outside; `drop`
// leaves that many faces out, `flip` turns the first face's first triangle over.
std::string cube_obj(int drop = 0, bool flip = false) {
  std::string s = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n";
  const char* faces[] = {"f 1 4 3\nf 1 3 2\n", "f 5 6 7\nf 5 7 8\n", "f 1 2 6\nf 1 6 5\n",
                         "f 2 3 7\nf 2 7 6\n", "f 3 4 8\nf 3 8 7\n", "f 4 1 5\nf 4 5 8\n"};
  for (int f = drop; f < 6; ++f) s += faces[f];
  if (flip) s.replace(s.find("f 4 1 5"), 7, "f 1 4 5");
  return s;
}

std::string written(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string refusal(const std::string& path) {
  try {
    check_closed_and_oriented(load_obj_mesh(path), path);
  } catch (const MeshError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Mesh, ShippedMeshesAreClosedOrientedAndOfTheirShapesVolume) {
  struct Expect {
    const char* file;
    double volume;     // of the exact shape; the polygon's is a little smaller
    double tolerance;  // relative
  };
  // The torus is the revolved 16-gon of its tube, 48 segments round: its volume is the smooth
  // torus's times N sin(2 pi / N) / (2 pi) for each polygon (0.9717; tools/make-meshes.py).
  const double R = 0.25, r = 0.07;
  const auto polygon = [](double n) { return n * std::sin(2.0 * kPi / n) / (2.0 * kPi); };
  const Expect meshes[] = {
      {"box.obj", 1.0, 1e-9},
      {"lifebuoy.obj", 2.0 * kPi * kPi * R * r * r * polygon(48) * polygon(16), 1e-4},
      {"lighthouse.obj", 0.0, 0.0},
      {"boat_hull.obj", 0.0, 0.0},
  };
  for (const Expect& e : meshes) {
    SCOPED_TRACE(e.file);
    const TriangleMesh m = load_obj_mesh(mesh_path(e.file));
    EXPECT_NO_THROW(check_closed_and_oriented(m, e.file));
    const double v = mesh_volume(m);
    EXPECT_GT(v, 0.0) << "outward normals";
    if (e.volume > 0.0) {
      EXPECT_NEAR(v, e.volume, e.tolerance * e.volume);
    }
  }
}

TEST(Mesh, AnOpenMeshIsRefusedNamingTheFileAndTheEdge) {
  const std::string path = written("dfpbf_open_cube.obj", cube_obj(1));
  const std::string why = refusal(path);
  EXPECT_NE(why.find(path), std::string::npos) << why;
  EXPECT_NE(why.find("not closed: edge v"), std::string::npos) << why;
  EXPECT_NE(why.find("(0, 0, 0)"), std::string::npos) << "the edge's positions: " << why;
}

TEST(Mesh, AnInconsistentlyOrientedMeshIsRefused) {
  const std::string path = written("dfpbf_flipped_cube.obj", cube_obj(0, true));
  const std::string why = refusal(path);
  EXPECT_NE(why.find(path), std::string::npos) << why;
  EXPECT_NE(why.find("not consistently oriented"), std::string::npos) << why;
  EXPECT_EQ(refusal(written("dfpbf_cube.obj", cube_obj())), "") << "the intact cube passes";
}

TEST(Mesh, WhatIsNoMeshIsRefusedByName) {
  const std::string missing = "/nonexistent/dfpbf/no_such.obj";
  EXPECT_NE(refusal(missing).find(missing), std::string::npos);
  const std::string empty = written("dfpbf_no_faces.obj", "v 0 0 0\nv 1 0 0\n");
  EXPECT_NE(refusal(empty).find("no faces"), std::string::npos) << refusal(empty);
}

TEST(Mesh, PlacementScalesRotatesAndMoves) {
  const TriangleMesh cube = load_obj_mesh(written("dfpbf_cube.obj", cube_obj()));
  MeshPlacement p;
  p.scale = 2.0;
  p.rotation_degrees = glm::dvec3(30.0, -45.0, 70.0);
  p.translation = glm::dvec3(1.0, -2.0, 3.0);
  const TriangleMesh m = placed(cube, p);
  EXPECT_NEAR(mesh_volume(m), 8.0, 1e-9) << "a rotation keeps the volume, the scale cubes it";
  EXPECT_NEAR(mesh_area(m), 24.0, 1e-9);
  EXPECT_NEAR(glm::length(m.vertices[0] - p.translation), 0.0, 1e-12) << "the origin goes to the translation";
  MeshPlacement quarter;
  quarter.rotation_degrees = glm::dvec3(0.0, 0.0, 90.0);
  const glm::dvec3 x = placed(cube, quarter).vertices[1];  // (1, 0, 0) turned a quarter about z
  EXPECT_NEAR(x.x, 0.0, 1e-12);
  EXPECT_NEAR(x.y, 1.0, 1e-12);
}

// No two samples closer than the spacing; every point of the surface near a sample; a count
// about that of a hexagonal packing; the same points from the same seed.
TEST(SurfaceSampling, PoissonDiskKeepsItsDistanceCoversAndRepeats) {
  const TriangleMesh m = load_obj_mesh(mesh_path("lifebuoy.obj"));
  const double d = 0.02;
  const std::vector<glm::dvec3> s = poisson_disk_surface_samples(m, d, 7u);
  ASSERT_GT(s.size(), 100u);
  double closest = 1e300;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) closest = std::min(closest, glm::length(s[i] - s[j]));
  EXPECT_GE(closest, d * (1.0 - 1e-12));
  // Coverage: random points of the surface (another seed's candidates) lie near a sample.
  const std::vector<glm::dvec3> probes = poisson_disk_surface_samples(m, d / 4.0, 99u, 0.05);
  double gap = 0.0;
  for (const glm::dvec3& p : probes) {
    double nearest = 1e300;
    for (const glm::dvec3& q : s) nearest = std::min(nearest, glm::length(p - q));
    gap = std::max(gap, nearest);
  }
  EXPECT_LT(gap, 1.5 * d) << probes.size() << " probes";
  const double hexagonal = mesh_area(m) / (0.5 * std::sqrt(3.0) * d * d);
  // Dart throwing saturates near 0.547 of the plane covered by the disks of radius d / 2 (random
  // sequential adsorption), 0.60 of a hexagonal packing's count; 30 candidates a sample come close.
  EXPECT_GT(static_cast<double>(s.size()), 0.5 * hexagonal);
  EXPECT_LT(static_cast<double>(s.size()), 1.0 * hexagonal);
  EXPECT_EQ(poisson_disk_surface_samples(m, d, 7u), s) << "the same seed, the same points";
  EXPECT_NE(poisson_disk_surface_samples(m, d, 8u), s);
  EXPECT_THROW(poisson_disk_surface_samples(m, 0.0, 7u), MeshError);
}

// The shipped meshes are what tools/make-meshes.py writes, byte for byte.
TEST(Mesh, ShippedMeshesAreTheGeneratorsOutput) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "dfpbf_made_meshes";
  std::filesystem::remove_all(dir);
  const std::string command = "python3 " + std::string(DFPBF_SOURCE_DIR) + "/tools/make-meshes.py " + dir.string() +
                              " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  for (const char* name : {"box.obj", "lifebuoy.obj", "lighthouse.obj", "boat_hull.obj"}) {
    std::ifstream made(dir / name, std::ios::binary), shipped(mesh_path(name), std::ios::binary);
    const std::string a((std::istreambuf_iterator<char>(made)), {}), b((std::istreambuf_iterator<char>(shipped)), {});
    EXPECT_FALSE(a.empty()) << name;
    EXPECT_EQ(a, b) << name << ": run tools/make-meshes.py to remake scenes/meshes/";
  }
}
