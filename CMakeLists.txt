cmake_minimum_required(VERSION 3.18...4.4)
project(dfpbf VERSION 0.1.0 LANGUAGES CXX)

# CUDA is optional: the CPU build needs no toolkit. DFPBF_CUDA=AUTO compiles the CUDA parts
# when nvcc is found, ON insists on them, OFF leaves them out.
set(DFPBF_CUDA AUTO CACHE STRING "Build the CUDA parts: AUTO, ON or OFF")
set_property(CACHE DFPBF_CUDA PROPERTY STRINGS AUTO ON OFF)
option(DFPBF_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DFPBF_CUDA_DEBUG "Synchronise and check after every kernel launch" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(DFPBF_HAVE_CUDA OFF)
if(NOT DFPBF_CUDA STREQUAL "OFF")
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      # RTX-class workstations (Ampere, Ada, Blackwell) and Hopper; override on the command line.
      set(CMAKE_CUDA_ARCHITECTURES 86 89 90 120)
    endif()
    enable_language(CUDA)
    set(CMAKE_CUDA_STANDARD 17)
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    find_package(CUDAToolkit REQUIRED)
    set(DFPBF_HAVE_CUDA ON)
  elseif(DFPBF_CUDA STREQUAL "ON")
    message(FATAL_ERROR "DFPBF_CUDA=ON but no CUDA compiler was found (set CMAKE_CUDA_COMPILER or put nvcc on PATH)")
  endif()
endif()
message(STATUS "dfpbf: CUDA parts ${DFPBF_HAVE_CUDA}")

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(glm CONFIG QUIET)
find_path(GLM_INCLUDE_DIR glm/vec3.hpp REQUIRED)
find_package(nlohmann_json 3.9 REQUIRED)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wall> $<$<COMPILE_LANGUAGE:CXX>:-Wextra>)
endif()

# Scene description and sampling: the only code the engine and the reference share.
add_library(dfpbf_scene STATIC
  host/scene/scene.cpp
  host/scene/mesh.cpp
  host/scene/mesh_properties.cpp
  host/scene/body_sampling.cpp
  host/scene/surface_sampling.cpp
  host/scene/sampling.cpp
  host/scene/precision_bounds.cpp
  host/scene/scene_size.cpp
  host/scene/time_bounds.cpp
  host/scene/wind_settings.cpp)
target_include_directories(dfpbf_scene PUBLIC host ${GLM_INCLUDE_DIR})
find_package(tinyobjloader CONFIG REQUIRED)
target_link_libraries(dfpbf_scene PUBLIC nlohmann_json::nlohmann_json PRIVATE tinyobjloader::tinyobjloader_double)

# The independent double-precision reference.
add_library(dfpbf_reference STATIC
  host/reference/reference_solver.cpp
  host/reference/reference_kernels.cpp
  host/reference/reference_neighbours.cpp
  host/reference/reference_setup.cpp
  host/reference/reference_coarse.cpp
  host/reference/reference_density.cpp
  host/reference/reference_velocity.cpp
  host/reference/reference_wind.cpp
  host/reference/reference_rigid_bodies.cpp
  host/reference/reference_methods.cpp
  host/reference/reference_dfsph.cpp)
target_link_libraries(dfpbf_reference PUBLIC dfpbf_scene)

# The engine: per-particle physics in cuda/ (inline __host__ __device__), the OpenMP backend
# and the step driver in host/engine/.
add_library(dfpbf_engine STATIC
  host/engine/cpu_backend.cpp
  host/engine/cpu_coarse_correction.cpp
  host/engine/cpu_diffuse.cpp
  host/engine/diffuse_params.cpp
  host/engine/counting_sort_grid_cpu.cpp
  host/engine/lattice_volume.cpp
  host/engine/simulation.cpp
  host/engine/wind_schedule.cpp
  host/engine/cuda_tuning.cpp
  host/engine/backend_factory.cpp
  host/engine/boundary_set.cpp
  host/engine/body_surface_builder.cpp
  host/engine/rigid_bodies.cpp
  host/engine/rigid_contacts.cpp
  host/engine/method_registry.cpp
  host/engine/methods/step_phases.cpp
  host/engine/methods/pbf_method.cpp
  host/engine/methods/dfpbf_method.cpp
  host/engine/methods/dfsph_method.cpp)
target_include_directories(dfpbf_engine PUBLIC host ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dfpbf_engine PUBLIC dfpbf_scene OpenMP::OpenMP_CXX)
if(DFPBF_HAVE_CUDA)
  # The CUDA backend is part of the engine library: it uses the engine's host-side grid set-up,
  # and the engine's factory creates it.
  target_sources(dfpbf_engine PRIVATE cuda/device_query.cu cuda/counting_sort_grid.cu cuda/cuda_backend.cu
                                    cuda/solve_control.cu cuda/render_attributes.cu
                                    cuda/perlin_noise_device.cu cuda/body_impulse_sum.cu
                                    cuda/rigid_boundary_device.cu
                                    cuda/body_surfaces_device.cu cuda/dfsph_device.cu
                                    cuda/diffuse_device.cu cuda/cuda_backend_memory.cu
                                    cuda/bare_neighbour_timing.cu cuda/coarse_correction_device.cu
                                    cuda/kernel_timer.cu)
  target_compile_options(dfpbf_engine PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:-lineinfo --expt-relaxed-constexpr>)
  if(DFPBF_CUDA_DEBUG)
    target_compile_definitions(dfpbf_engine PRIVATE DFPBF_CUDA_DEBUG=1)
  endif()
  target_link_libraries(dfpbf_engine PUBLIC CUDA::cudart)
  target_compile_definitions(dfpbf_engine PUBLIC DFPBF_HAVE_CUDA=1)
endif()

# The scene reader: it takes method names and their defaults from the engine's registry.
add_library(dfpbf_scene_loader STATIC
  host/scene/scene_loader.cpp
  host/scene/scene_keys.cpp
  host/scene/scene_keys_wind_render.cpp
  host/scene/scene_keys_bodies.cpp
  host/scene/scene_diagnostics.cpp
  host/scene/scene_overrides.cpp
  host/scene/scene_reader.cpp
  host/scene/scene_sections.cpp
  host/scene/scene_printer.cpp)
target_link_libraries(dfpbf_scene_loader PUBLIC dfpbf_engine)

# Output writers (metrics, VTK), the run loop that drives them (host/app/run_loop.h: it steps a
# Simulation, hence the engine), and the command-line program.
add_library(dfpbf_io STATIC
  host/io/metrics_writer.cpp
  host/io/vtk_writer.cpp
  host/io/output_dir.cpp
  host/io/frame_timings.cpp
  host/app/run_loop.cpp
  host/app/run_observers.cpp
  host/app/bodies_observer.cpp
  host/app/progress.cpp)
target_link_libraries(dfpbf_io PUBLIC dfpbf_scene)
target_link_libraries(dfpbf_io PUBLIC dfpbf_engine)

# The headless renderer (optional: DFPBF_RENDER, see render/CMakeLists.txt).
add_subdirectory(render)

add_executable(dfpbf
  host/app/main.cpp
  host/app/cmd_run.cpp
  host/app/cmd_compare.cpp
  host/app/cmd_bench.cpp
  host/app/cmd_info.cpp
  host/app/comparison.cpp
  host/app/run_header.cpp
  host/app/video.cpp
  host/app/frame_output.cpp
  host/app/frame_path.cpp
  host/app/scene_options.cpp)
target_link_libraries(dfpbf PRIVATE dfpbf_scene_loader dfpbf_engine dfpbf_reference dfpbf_io)
target_include_directories(dfpbf PRIVATE ${CLI11_INCLUDE_DIR})
# Where `run` finds tools/make-video.py, its video path without ffmpeg (host/app/video.cpp).
target_compile_definitions(dfpbf PRIVATE DFPBF_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
if(DFPBF_HAVE_RENDER)
  target_link_libraries(dfpbf PRIVATE dfpbf_render)
endif()

if(DFPBF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
