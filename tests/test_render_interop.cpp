// CUDA-GL sharing (render/cuda_gl_buffer.h, cuda/render_attributes.cu): where a GPU is usable and
// the renderer gets the EGL device that is the CUDA device, the image drawn from the buffer CUDA
// wrote equals the image drawn from the same particles uploaded from the host. These run on the
// GPU machine (tools/gpu-check.sh render) and report skipped everywhere else.
#include <gtest/gtest.h>

#include "engine/device_query.h"

#if defined(DFPBF_HAVE_RENDER) && defined(DFPBF_RENDER_CUDA_SHARING)

#include "engine/backend_factory.h"
#include "engine/cuda_backend.h"
#include "engine/diffuse_params.h"
#include "engine/simulation.h"
#include "engine_test_support.h"
#include "process_test_support.h"
#include "render/frame_renderer.h"
#include "render_test_support.h"

#include <cmath>
#include <cstdlib>
#include <fstream>

using namespace dfpbf;

namespace {

// The renderer on CUDA device 0, or a skip that says why there is none.
#define GPU_RENDERER_OR_SKIP(name, w, h)                                                       \
  const GpuQuery name##_q = query_gpus();                                                      \
  if (name##_q.devices.empty()) GTEST_SKIP() << "no usable GPU: " << name##_q.error;           \
  std::unique_ptr<render::FrameRenderer> name;                                                 \
  try {                                                                                        \
    name = std::make_unique<render::FrameRenderer>(w, h, 0);                                   \
  } catch (const render::RenderError& e) {                                                     \
    GTEST_SKIP() << "a GPU but no renderer (EGL/GL libraries missing?): " << e.what();          \
  }

}  // namespace

TEST(RenderInterop, TheRendererIsOnTheCudaDevice) {
  GPU_RENDERER_OR_SKIP(r, 64, 64);
  EXPECT_TRUE(r->on_cuda_device()) << r->device_note() << "\n" << r->description();
}

TEST(RenderInterop, SharedBufferImageEqualsUploadedImage) {
  constexpr int W = 320, H = 180;
  GPU_RENDERER_OR_SKIP(r, W, H);
  ASSERT_TRUE(r->on_cuda_device()) << r->device_note();
  // A small dam break, a few steps in, so that the particles move and have different speeds.
  const Scene scene = test::box_scene({0.6, 0.3, 0.4}, {0, 0, 0}, {0.25, 0.3, 0.3}, 0.0125, "rdfpbf");
  const InitialState st = sample_scene(scene);
  Simulation sim(scene, make_backend("cuda", scene, st).backend);
  for (int i = 0; i < 20; ++i) sim.step();
  Backend& b = sim.backend();
  const std::size_t n = b.fluid_count();
  const render::RenderBox box{{0, 0, 0}, {0.6f, 0.3f, 0.4f}};
  const float radius = static_cast<float>(scene.particle_radius), vmax = 1.0f;
  r->set_time(sim.time());

  ASSERT_TRUE(r->write_particles_from_cuda(n, [&](void* p) { return b.write_render_attributes(p, n); }))
      << r->cuda_sharing_note();
  r->render_buffered(n, box, radius, vmax);
  const std::vector<uint8_t> shared = r->pixels();

  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
  b.download(x, v, id);
  std::vector<float> speed(n);
  double max_speed = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    speed[i] = std::sqrt(v[i].x * v[i].x + v[i].y * v[i].y + v[i].z * v[i].z);
    max_speed = std::max<double>(max_speed, speed[i]);
  }
  ASSERT_GT(max_speed, 0.05) << "the particles should be moving after 20 steps";
  r->render(x, speed, box, radius, vmax);
  const std::vector<uint8_t>& uploaded = r->pixels();
  ASSERT_EQ(shared.size(), uploaded.size());

  // The same floats in the same order draw the same image; |v| may differ in its last bit
  // (nvcc fuses the multiply-adds), which moves a colour by at most one level.
  long differing = 0, far = 0, background = 0;
  for (std::size_t i = 0; i < shared.size(); i += 4) {
    int d = 0;
    for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(shared[i + k]) - int(uploaded[i + k])));
    differing += d > 0;
    far += d > 1;
    background += test::is_background({shared[i] / 255.0f, shared[i + 1] / 255.0f, shared[i + 2] / 255.0f});
  }
  const long pixels = W * H;
  EXPECT_EQ(far, 0) << "pixels differing by more than one level";
  EXPECT_LE(differing, pixels / 1000) << "pixels differing at all";
  EXPECT_LT(background, pixels * 95 / 100) << "the frame should show particles";
}

// The spray, foam and bubbles that CUDA writes into the diffuse buffer draw the same water frame
// as the same particles downloaded, packed and uploaded.
TEST(RenderInterop, SharedDiffuseImageEqualsUploadedImage) {
  constexpr int W = 320, H = 180;
  GPU_RENDERER_OR_SKIP(r, W, H);
  ASSERT_TRUE(r->on_cuda_device()) << r->device_note();
  Scene scene = test::box_scene({1.2, 0.3, 0.8}, {0, 0, 0}, {0.3, 0.3, 0.6}, 0.02, "rdfpbf");
  scene.render.foam_max_particles = 20000;
  const InitialState st = sample_scene(scene);
  Simulation sim(scene, make_backend("cuda", scene, st).backend);
  Backend& b = sim.backend();
  for (int i = 0; i < 120; ++i) {
    const StepReport rep = sim.step();
    b.update_diffuse(make_diffuse_params(scene, rep.dt, rep.step));
  }
  const DiffuseParams p = make_diffuse_params(scene, 0.0, 0);
  std::vector<DiffuseParticle> d;
  b.download_diffuse(d);
  ASSERT_GT(d.size(), 10u) << "the dam break should have made spray and foam by now";
  const std::size_t n = b.fluid_count();
  const render::RenderBox box{{0, 0, 0}, {1.2f, 0.3f, 0.8f}};
  const float radius = static_cast<float>(scene.particle_radius);
  r->set_style(render::RenderStyle::water);
  ASSERT_TRUE(r->write_particles_from_cuda(n, [&](void* q) { return b.write_render_attributes(q, n); }));
  long written = -1;
  ASSERT_TRUE(r->write_diffuse_from_cuda(p.capacity, [&](void* q) {
    return written = b.write_diffuse_attributes(q, p.capacity, p.lifetime);
  })) << r->cuda_sharing_note();
  EXPECT_EQ(written, static_cast<long>(d.size()));
  r->render_buffered(n, box, radius, 1.0f);
  const std::vector<uint8_t> shared = r->pixels();
  std::vector<float> packed;
  for (const DiffuseParticle& q : d)
    packed.insert(packed.end(), {q.x.x, q.x.y, q.x.z, diffuse_kind_and_life(q, p.lifetime)});
  r->set_diffuse_particles(packed);
  r->render_buffered(n, box, radius, 1.0f);
  EXPECT_EQ(shared, r->pixels()) << "the same diffuse particles should draw the same frame";
}

TEST(RenderInterop, CudaRunSharesTheVertexBuffer) {
  const GpuQuery q = query_gpus();
  if (q.devices.empty()) GTEST_SKIP() << "no usable GPU: " << q.error;
  test::TempDir t("dfpbf_render_interop");
  std::ofstream(t / "s.json") << R"({"name": "s", "particle_radius": 0.025,
    "container": {"min": [0, 0, 0], "max": [0.6, 0.3, 0.4]},
    "fluid_blocks": [{"min": [0, 0, 0], "max": [0.25, 0.3, 0.3]}],
    "solver": {"method": "rdfpbf", "omega": "default", "density_error": 1e-4, "divergence_error": 1e-3,
      "min_density_iterations": 1, "max_density_iterations": 100, "min_velocity_iterations": 1,
      "max_velocity_iterations": 100, "epsilon": "default", "kernel": "cubic", "viscosity": 1e-3,
      "scorr_k": 0, "scorr_n": 4, "scorr_dq": 0.2},
    "time": {"mode": "fixed", "dt": 0.005, "duration": 0.1}})";
  const auto r = test::run_dfpbf("run " + t / "s.json" + " --backend cuda --quiet --width 160 --height 90 --out " + t / "o");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("particles to GL: CUDA-GL sharing on"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(EGL_NV_device_cuda)"), std::string::npos) << r.output;
}

#else

TEST(RenderInterop, NotBuilt) {
  GTEST_SKIP() << "built without CUDA-GL sharing (needs the renderer and the CUDA parts)";
}

#endif
