// Rigid bodies drawn as shaded triangle meshes (render/mesh_renderer.*, FrameRenderer::set_meshes):
// normals that keep a box's edges and round a torus or a tower, the mesh where the camera
// projects it, depth against the particle sprites both ways (a sprite's depth is its sphere's),
// model matrices that move and turn it, Lambert shading under the sprites' light, and the same
// bits for the same frame. With Mesa in CI.
#include <gtest/gtest.h>

#if defined(DFPBF_HAVE_RENDER)

#include "render/colour_map.h"
#include "render/frame_renderer.h"
#include "render/lighting.h"
#include "render/mesh_normals.h"
#include "render/render_mesh.h"
#include "render_test_support.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

using namespace dfpbf::render;
using dfpbf::Vec3;
using dfpbf::test::is_background;
using dfpbf::test::pixel;

namespace {

constexpr int W = 320, H = 240;
constexpr float kPi = 3.14159265f;
const Rgb kGreen{0.2f, 0.8f, 0.3f};
const Rgb kGrey{0.7f, 0.7f, 0.7f};

// An axis-aligned box from lo to hi: 8 corners (bit 0 of the index is x, bit 1 y, bit 2 z),
// two triangles a face, counter-clockwise seen from outside.
RenderMesh box_mesh(const Vec3& lo, const Vec3& hi, const Rgb& colour) {
  RenderMesh m;
  for (int k = 0; k < 8; ++k) m.vertices.push_back({(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z});
  m.triangles = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  m.colour = colour;
  return m;
}

// A square of side 2 * half in the plane y = 0, facing -y (the test camera).
RenderMesh square_mesh(float half, const Rgb& colour) {
  RenderMesh m;
  m.vertices = {{-half, 0, -half}, {half, 0, -half}, {half, 0, half}, {-half, 0, half}};
  m.triangles = {0, 1, 2, 0, 2, 3};
  m.colour = colour;
  return m;
}

// A torus about z (major radius R, tube radius r), n segments around z, m around the tube.
RenderMesh torus_mesh(float R, float r, int n, int m) {
  RenderMesh t;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const float u = 2 * kPi * i / n, v = 2 * kPi * j / m;
      t.vertices.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
    }
  auto at = [&](int i, int j) { return static_cast<uint32_t>((i % n) * m + (j % m)); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j)
      t.triangles.insert(t.triangles.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)});
  return t;
}

// A closed cylinder (a lighthouse's tower) about z from 0 to h: rings of n, a centre on each cap.
RenderMesh tower_mesh(float radius, float h, int n) {
  RenderMesh t;
  for (float z : {0.0f, h})
    for (int i = 0; i < n; ++i)
      t.vertices.push_back({radius * std::cos(2 * kPi * i / n), radius * std::sin(2 * kPi * i / n), z});
  t.vertices.push_back({0, 0, 0});
  t.vertices.push_back({0, 0, h});
  const auto bottom = [&](int i) { return static_cast<uint32_t>(i % n); };
  const auto top = [&](int i) { return static_cast<uint32_t>(n + i % n); };
  const auto cb = static_cast<uint32_t>(2 * n), ct = cb + 1;
  for (int i = 0; i < n; ++i)
    t.triangles.insert(t.triangles.end(), {bottom(i), bottom(i + 1), top(i + 1), bottom(i), top(i + 1), top(i), ct,
                                           top(i), top(i + 1), cb, bottom(i + 1), bottom(i)});
  return t;
}

ModelMatrix model_of(const glm::mat4& m) {
  ModelMatrix out;
  std::memcpy(out.data(), glm::value_ptr(m), sizeof out);
  return out;
}

Vec3 normal_at(const MeshWithNormals& m, uint32_t v) {
  const float* p = m.vertices.data() + MeshWithNormals::kFloatsPerVertex * v;
  return {p[3], p[4], p[5]};
}

Vec3 position_at(const MeshWithNormals& m, uint32_t v) {
  const float* p = m.vertices.data() + MeshWithNormals::kFloatsPerVertex * v;
  return {p[0], p[1], p[2]};
}

// 2 m in front of the origin, looking at it along +y; nothing drawn but what a test gives.
Camera front_view(FrameRenderer& r) {
  Camera cam;
  cam.eye = {0, -2, 0};
  cam.target = {0, 0, 0};
  cam.up = {0, 0, 1};
  cam.fov_y_deg = 40.0f;
  cam.near_plane = 0.1f;
  cam.far_plane = 10.0f;
  r.set_camera(cam);
  r.set_draw_container(false);
  r.set_overlay(false);
  return cam;
}

// Where the camera sees p: continuous pixel coordinates (column, row from the top; pixel
// (c, r) spans [c, c + 1) x [r, r + 1)), from GLM, independent of the renderer's matrices.
glm::vec2 project(const Camera& c, const Vec3& p) {
  const glm::mat4 view = glm::lookAt(glm::vec3(c.eye.x, c.eye.y, c.eye.z), glm::vec3(c.target.x, c.target.y, c.target.z),
                                     glm::vec3(c.up.x, c.up.y, c.up.z));
  const glm::mat4 proj = glm::perspective(glm::radians(c.fov_y_deg), float(W) / float(H), c.near_plane, c.far_plane);
  const glm::vec4 clip = proj * view * glm::vec4(p.x, p.y, p.z, 1.0f);
  return {(clip.x / clip.w * 0.5f + 0.5f) * W, (0.5f - clip.y / clip.w * 0.5f) * H};
}

std::array<float, 3> pixel_at(const FrameRenderer& r, const glm::vec2& at) {
  return pixel(r, static_cast<int>(std::floor(at.x)), static_cast<int>(std::floor(at.y)));
}

float chroma_distance(const std::array<float, 3>& a, const Rgb& b) {
  const float sa = a[0] + a[1] + a[2] + 1e-6f, sb = b[0] + b[1] + b[2] + 1e-6f;
  float d = 0;
  for (int k = 0; k < 3; ++k) d += std::abs(a[k] / sa - b[k] / sb);
  return d;
}

// The mesh's colour (and not the particles' blue) at this pixel.
bool shows(const std::array<float, 3>& c, const Rgb& colour) {
  return !is_background(c) && chroma_distance(c, colour) < 0.1f && chroma_distance(c, colour_stops()[0]) > 0.3f;
}

// A fluid particle at rest (blue) rather than the mesh at this pixel; a particle's highlight
// whitens it, so nearer in chroma to blue than to the mesh is all that is asked.
bool shows_particle(const std::array<float, 3>& c, const Rgb& mesh_colour) {
  return !is_background(c) && chroma_distance(c, colour_stops()[0]) < chroma_distance(c, mesh_colour);
}

float brightness(const std::array<float, 3>& c) { return (c[0] + c[1] + c[2]) / 3.0f; }

// The centre of the pixels that are not background, and how many there are.
glm::vec2 drawn_centroid(const FrameRenderer& r, int* count) {
  glm::dvec2 sum(0.0);
  int n = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (!is_background(pixel(r, x, y))) {
        sum += glm::dvec2(x + 0.5, y + 0.5);
        ++n;
      }
  *count = n;
  return n ? glm::vec2(sum / double(n)) : glm::vec2(-1.0f);
}

}  // namespace

// --- normals, without GL --------------------------------------------------------------------

TEST(RenderMeshNormals, BoxKeepsItsFlatFacesAndSharpEdges) {
  const MeshWithNormals m = with_normals(box_mesh({-1, -1, -1}, {1, 1, 1}, kGreen), "box");
  EXPECT_EQ(m.vertex_count(), 24u);  // each corner once for each of its three faces
  ASSERT_EQ(m.triangles.size(), 36u);
  for (std::size_t t = 0; t < 12; ++t) {
    const Vec3 a = position_at(m, m.triangles[3 * t]), b = position_at(m, m.triangles[3 * t + 1]),
               c = position_at(m, m.triangles[3 * t + 2]);
    const Vec3 face = cross(b - a, c - a);
    const Vec3 centre = (1.0f / 3.0f) * (a + b + c);
    EXPECT_GT(dot(face, centre), 0.0f) << "triangle " << t << " does not face outwards";
    for (int k = 0; k < 3; ++k) {
      const Vec3 n = normal_at(m, m.triangles[3 * t + k]);
      EXPECT_NEAR(dot(n, (1.0f / length(face)) * face), 1.0f, 1e-5f) << "triangle " << t << " corner " << k;
    }
  }
}

TEST(RenderMeshNormals, TorusAndTowerLookRoundWithTheTowersCapEdgesSharp) {
  constexpr float R = 0.5f, r = 0.15f;
  const RenderMesh torus = torus_mesh(R, r, 32, 16);
  const MeshWithNormals t = with_normals(torus, "torus");
  EXPECT_EQ(t.vertex_count(), torus.vertices.size());  // no crease: every vertex shared
  for (std::size_t v = 0; v < t.vertex_count(); ++v) {
    const Vec3 p = position_at(t, static_cast<uint32_t>(v));
    const float rho = std::sqrt(p.x * p.x + p.y * p.y);
    const Vec3 tube_centre{R * p.x / rho, R * p.y / rho, 0};
    const Vec3 want = (1.0f / r) * (p - tube_centre);
    EXPECT_GT(dot(normal_at(t, static_cast<uint32_t>(v)), want), std::cos(5.0f * kPi / 180.0f)) << "vertex " << v;
  }
  constexpr int n = 24;
  const MeshWithNormals tower = with_normals(tower_mesh(0.2f, 1.0f, n), "tower");
  EXPECT_EQ(tower.vertex_count(), std::size_t(4 * n + 2));  // each ring vertex once for the side, once for its cap
  for (std::size_t v = 0; v < tower.vertex_count(); ++v) {
    const Vec3 p = position_at(tower, static_cast<uint32_t>(v)), nrm = normal_at(tower, static_cast<uint32_t>(v));
    const bool side = std::abs(nrm.z) < 1e-5f;
    if (side) EXPECT_NEAR(dot(nrm, {p.x / 0.2f, p.y / 0.2f, 0}), 1.0f, 1e-5f) << "side vertex " << v;
    else EXPECT_NEAR(nrm.z, p.z > 0.5f ? 1.0f : -1.0f, 1e-6f) << "cap vertex " << v;
  }
}

TEST(RenderMeshNormals, BadIndicesAreRefusedNamingTheTriangle) {
  RenderMesh m = box_mesh({0, 0, 0}, {1, 1, 1}, kGreen);
  m.triangles[7] = 8;
  try {
    with_normals(m, "mesh 3");
    FAIL() << "an index past the vertices was taken";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("mesh 3: triangle 2 uses vertex 8 of 8"), std::string::npos) << e.what();
  }
  m.triangles.resize(35);
  EXPECT_THROW(with_normals(m, "mesh"), RenderError);
}

// --- frames ---------------------------------------------------------------------------------

TEST(RenderMeshes, BoxShowsItsColourWhereTheCameraProjectsItAndBackgroundElsewhere) {
  RENDERER_OR_SKIP(r, W, H);
  const Camera cam = front_view(*r);
  const Vec3 lo{0.1f, -0.15f, -0.05f}, hi{0.4f, 0.15f, 0.25f};  // off the camera's axis
  r->set_meshes({box_mesh(lo, hi, kGreen)});
  r->render({}, {}, RenderBox{}, 0.05f, 1.0f);
  EXPECT_TRUE(shows(pixel_at(*r, project(cam, 0.5f * (lo + hi))), kGreen));
  // The front face, a rectangle on the screen, shows all in the mesh's colour; outside the
  // box of every projected corner is background.
  const glm::vec2 f0 = project(cam, {lo.x, lo.y, hi.z}), f1 = project(cam, {hi.x, lo.y, lo.z});
  glm::vec2 all0(1e9f), all1(-1e9f);
  for (int k = 0; k < 8; ++k) {
    const glm::vec2 p = project(cam, {(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z});
    all0 = glm::min(all0, p);
    all1 = glm::max(all1, p);
  }
  int inside = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const glm::vec2 c(x + 0.5f, y + 0.5f);
      if (c.x > f0.x + 1.5f && c.x < f1.x - 1.5f && c.y > f0.y + 1.5f && c.y < f1.y - 1.5f) {
        EXPECT_TRUE(shows(pixel(*r, x, y), kGreen)) << "front face missing at " << x << "," << y;
        ++inside;
      } else if (c.x < all0.x - 1.5f || c.x > all1.x + 1.5f || c.y < all0.y - 1.5f || c.y > all1.y + 1.5f) {
        EXPECT_TRUE(is_background(pixel(*r, x, y))) << "something at " << x << "," << y;
      }
    }
  EXPECT_GT(inside, 1000);
  // Without meshes the frame is empty again.
  r->set_meshes({});
  r->render({}, {}, RenderBox{}, 0.05f, 1.0f);
  EXPECT_TRUE(is_background(pixel_at(*r, project(cam, 0.5f * (lo + hi)))));
}

TEST(RenderMeshes, ParticleInFrontHidesTheMeshAndOneBehindIsHidden) {
  RENDERER_OR_SKIP(r, W, H);
  const Camera cam = front_view(*r);
  const Vec3 in_front{0.1f, -0.5f, 0.05f}, behind{-0.1f, 0.5f, -0.05f};
  const std::vector<Vec3> p = {in_front, behind};
  const std::vector<float> speed = {0.0f, 0.0f};  // blue
  r->set_meshes({box_mesh({-0.2f, -0.2f, -0.2f}, {0.2f, 0.2f, 0.2f}, kGreen)});
  r->render(p, speed, RenderBox{}, 0.04f, 1.0f);
  const auto front_px = pixel_at(*r, project(cam, in_front)), behind_px = pixel_at(*r, project(cam, behind));
  EXPECT_TRUE(shows_particle(front_px, kGreen)) << "the particle in front is not seen";
  EXPECT_TRUE(shows(behind_px, kGreen)) << "the particle behind the box shows through it";
  // The same particles as body particles (another draw of the same sprites) hide the same way.
  r->set_body_particles(p, 0.04f, colour_stops()[0]);
  r->render({}, {}, RenderBox{}, 0.04f, 1.0f);
  EXPECT_TRUE(shows_particle(pixel_at(*r, project(cam, in_front)), kGreen));
  EXPECT_TRUE(shows(pixel_at(*r, project(cam, behind)), kGreen));
  // Without the mesh the particle behind is seen: the box is what hid it.
  r->set_body_particles({}, 0.04f);
  r->set_meshes({});
  r->render(p, speed, RenderBox{}, 0.04f, 1.0f);
  EXPECT_TRUE(shows_particle(pixel_at(*r, project(cam, behind)), kGreen));
}

// A sphere half sunk into the box's front face: its cap shows, its rim is behind the face. Only
// a sprite that writes its sphere's depth does this (a flat depth hides or shows it all).
TEST(RenderMeshes, SpriteMeetsTheMeshWhereItsSphereCrossesTheFace) {
  RENDERER_OR_SKIP(r, W, H);
  const Camera cam = front_view(*r);
  const float radius = 0.15f, face_y = -0.2f;
  const Vec3 centre{0, face_y + 0.6f * radius, 0};  // the face cuts the sphere 0.8 radii off its axis
  r->set_meshes({box_mesh({-0.3f, face_y, -0.3f}, {0.3f, 0.3f, 0.3f}, kGreen)});
  r->render({centre}, {0.0f}, RenderBox{}, radius, 1.0f);
  const glm::vec2 mid = project(cam, centre);
  const float cut = project(cam, {0.8f * radius, face_y, 0}).x - mid.x;  // ~22 px
  const float rim = project(cam, {radius, centre.y, 0}).x - mid.x;       // ~26 px: about the silhouette
  ASSERT_GT(rim - cut, 3.0f);
  const float between = 0.5f * (cut + rim), inner = cut - 4.0f;
  const glm::vec2 dirs[4] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  EXPECT_TRUE(shows_particle(pixel_at(*r, mid), kGreen)) << "the cap does not show";
  for (const glm::vec2& d : dirs) {
    EXPECT_TRUE(shows_particle(pixel_at(*r, mid + inner * d), kGreen)) << d.x << "," << d.y;
    EXPECT_TRUE(shows(pixel_at(*r, mid + between * d), kGreen)) << "the rim shows through at " << d.x << "," << d.y;
  }
  // The sprite does cover the rim's pixels: without the box they are the particle's.
  r->set_meshes({});
  r->render({centre}, {0.0f}, RenderBox{}, radius, 1.0f);
  for (const glm::vec2& d : dirs)
    EXPECT_TRUE(shows_particle(pixel_at(*r, mid + between * d), kGreen)) << d.x << "," << d.y;
}

TEST(RenderMeshes, TranslationMovesTheMeshByTheProjectedOffset) {
  RENDERER_OR_SKIP(r, W, H);
  const Camera cam = front_view(*r);
  r->set_meshes({square_mesh(0.1f, kGreen)});
  r->render({}, {}, RenderBox{}, 0.05f, 1.0f);  // before any set_mesh_transforms: the identity
  int n0 = 0, n1 = 0;
  const glm::vec2 c0 = drawn_centroid(*r, &n0);
  const glm::vec2 want0 = project(cam, {0, 0, 0});
  EXPECT_LT(glm::length(c0 - want0), 1.0f) << c0.x << "," << c0.y;
  const Vec3 shift{0.3f, 0.0f, -0.15f};
  r->set_mesh_transforms({model_of(glm::translate(glm::mat4(1.0f), glm::vec3(shift.x, shift.y, shift.z)))});
  r->render({}, {}, RenderBox{}, 0.05f, 1.0f);
  const glm::vec2 c1 = drawn_centroid(*r, &n1);
  const glm::vec2 moved = c1 - c0, want = project(cam, shift) - want0;  // about (+49, +25) px
  EXPECT_GT(glm::length(want), 40.0f);
  EXPECT_LT(glm::length(moved - want), 1.5f) << "moved " << moved.x << "," << moved.y << ", want " << want.x << ","
                                              << want.y;
  EXPECT_NEAR(n1, n0, 0.15 * n0);  // the same square, only elsewhere
  // The transform stays for the frames that follow.
  r->render({}, {}, RenderBox{}, 0.05f, 1.0f);
  EXPECT_LT(glm::length(drawn_centroid(*r, &n1) - c1), 1e-3f);
}

// The box turned 45 degrees about z shows two faces; the one turned to the light (view space
// (-0.3, 0.4, 1): left, up, towards the camera) is brighter, each as Lambert with ambient says,
// evenly over each face (flat normals). Unturned normals would make the right face the brighter.
TEST(RenderMeshes, FaceTurnedToTheLightIsBrighterThanOneTurnedAway) {
  RENDERER_OR_SKIP(r, W, H);
  const Camera cam = front_view(*r);
  r->set_meshes({box_mesh({-0.2f, -0.2f, -0.2f}, {0.2f, 0.2f, 0.2f}, kGrey)});
  r->set_mesh_transforms({model_of(glm::rotate(glm::mat4(1.0f), kPi / 4, glm::vec3(0, 0, 1)))});
  r->render({}, {}, RenderBox{}, 0.05f, 1.0f);
  const glm::vec3 light = glm::normalize(glm::vec3(kLightTowardsView[0], kLightTowardsView[1], kLightTowardsView[2]));
  const float h = 0.2f * std::sqrt(0.5f);
  struct Face {
    float side;           // -1: left in the frame, +1: right
    glm::vec3 view_normal;  // world (side, -1, 0) / sqrt(2) seen by the camera (x right, y up, z to it)
  };
  float seen[2];
  for (int f = 0; f < 2; ++f) {
    const Face face{f == 0 ? -1.0f : 1.0f, glm::normalize(glm::vec3(f == 0 ? -1.0f : 1.0f, 0.0f, 1.0f))};
    const float want = kGrey[0] * (0.3f + 0.7f * std::max(glm::dot(face.view_normal, light), 0.0f));
    seen[f] = brightness(pixel_at(*r, project(cam, {face.side * h, -h, 0})));
    EXPECT_NEAR(seen[f], want, 0.03f) << "face " << f;
    // Flat: the same brightness a quarter up and a quarter down the face, and near its edges.
    for (const Vec3& q : {Vec3{face.side * h, -h, 0.1f}, Vec3{face.side * h, -h, -0.1f},
                          Vec3{face.side * 0.5f * h, -1.5f * h, 0}, Vec3{face.side * 1.5f * h, -0.5f * h, 0}})
      EXPECT_NEAR(brightness(pixel_at(*r, project(cam, q))), seen[f], 2.5f / 255.0f) << "face " << f;
  }
  EXPECT_GT(seen[0], seen[1] + 0.1f);
}

// A face looking straight at the camera and a sprite's centre have the same normal: with the
// same light and coefficients they come out the same. An odd frame size puts the middle
// pixel's centre on the camera's axis, where the sphere's normal is exactly the face's (the
// specular highlight would show a fraction of a pixel's tilt).
TEST(RenderMeshes, FaceTowardsTheCameraIsLitLikeASpritesCentre) {
  constexpr int w = 161, h = 121;
  RENDERER_OR_SKIP(r, w, h);
  front_view(*r);
  r->set_meshes({square_mesh(0.15f, kGrey)});
  r->render({}, {}, RenderBox{}, 0.05f, 1.0f);
  const auto mesh_px = pixel(*r, w / 2, h / 2);
  r->set_meshes({});
  r->set_body_particles({{0, 0, 0}}, 0.15f, kGrey);
  r->render({}, {}, RenderBox{}, 0.05f, 1.0f);
  const auto sprite_px = pixel(*r, w / 2, h / 2);
  EXPECT_FALSE(is_background(mesh_px));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mesh_px[k], sprite_px[k], 1.5f / 255.0f) << "channel " << k;
}

TEST(RenderMeshes, SameFrameTwiceIsTheSameBits) {
  RENDERER_OR_SKIP(r, W, H);
  front_view(*r);
  r->set_draw_container(true);
  r->set_overlay(true);
  RenderMesh torus = torus_mesh(0.3f, 0.08f, 32, 16);
  torus.colour = {0.9f, 0.2f, 0.1f};
  r->set_meshes({box_mesh({-0.5f, -0.1f, -0.4f}, {-0.3f, 0.1f, -0.2f}, kGreen), torus});
  const ModelMatrix turned = model_of(glm::rotate(glm::mat4(1.0f), 1.1f, glm::normalize(glm::vec3(1, 0.3f, 0.2f))));
  r->set_mesh_transforms({kIdentityModelMatrix, turned});
  const std::vector<Vec3> p = {{0.0f, -0.2f, 0.0f}, {0.3f, 0.0f, 0.1f}, {-0.2f, 0.1f, 0.3f}};
  const std::vector<float> speed = {0.1f, 0.6f, 1.0f};
  const RenderBox box{{-0.6f, -0.6f, -0.6f}, {0.6f, 0.6f, 0.6f}};
  r->render(p, speed, box, 0.05f, 1.0f);
  const std::vector<uint8_t> first = r->pixels();
  r->render(p, speed, box, 0.05f, 1.0f);
  EXPECT_TRUE(first == r->pixels()) << "the same frame drawn twice differs";
  r->set_mesh_transforms({kIdentityModelMatrix, kIdentityModelMatrix});
  r->render(p, speed, box, 0.05f, 1.0f);
  EXPECT_FALSE(first == r->pixels()) << "turning the torus changed nothing";
  r->set_mesh_transforms({kIdentityModelMatrix, turned});
  r->render(p, speed, box, 0.05f, 1.0f);
  EXPECT_TRUE(first == r->pixels()) << "turning it back does not give the first frame";
}

TEST(RenderMeshes, BadMeshesAndWrongTransformCountsAreRefusedKeepingWhatWasThere) {
  RENDERER_OR_SKIP(r, W, H);
  const Camera cam = front_view(*r);
  r->set_meshes({square_mesh(0.1f, kGreen)});
  RenderMesh bad = square_mesh(0.1f, kGreen);
  bad.triangles[2] = 4;
  EXPECT_THROW(r->set_meshes({square_mesh(0.1f, kGreen), bad}), RenderError);
  EXPECT_THROW(r->set_mesh_transforms({}), RenderError);
  EXPECT_THROW(r->set_mesh_transforms({kIdentityModelMatrix, kIdentityModelMatrix}), RenderError);
  r->render({}, {}, RenderBox{}, 0.05f, 1.0f);
  EXPECT_TRUE(shows(pixel_at(*r, project(cam, {0, 0, 0})), kGreen)) << "the square before the refusals is gone";
}

#else

TEST(RenderMeshes, NotBuilt) { GTEST_SKIP() << "built without the renderer (DFPBF_RENDER)"; }

#endif
