// Picks and builds the backend a run asked for (--backend auto|cpu|cuda).
#pragma once

#include "engine/backend.h"
#include "engine/boundary_set.h"
#include "scene/sampling.h"
#include "scene/scene.h"

#include <memory>
#include <stdexcept>
#include <string>

namespace dfpbf {

class BackendError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BackendChoice {
  std::unique_ptr<Backend> backend;
  std::string note;  // why this one was taken, for the run's first lines
  int cuda_device = -1;  // the CUDA device it runs on; -1 for the CPU (the renderer matches it)
};

// The sampled boundary as the backends take it (prepare_boundary): positions and body ids and,
// where the scene has bodies and the body clamp is on (config.body_clamp_margin > 0), their meshes
// (body_surfaces.h), resolved within 2r of their surfaces.
BoundaryInput boundary_input(const EngineConfig& config, const InitialState& initial);

// Throws BackendError naming what is missing when the asked-for backend cannot run.
BackendChoice make_backend(const std::string& which, const Scene& scene, const InitialState& initial);

}  // namespace dfpbf
