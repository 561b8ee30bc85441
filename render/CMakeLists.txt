# The headless renderer (issue 4): EGL + OpenGL 4.5 core through GLAD loaders generated at build
# time by python3-glad, PNG frames through stb_image_write. Nothing links libGL or libEGL: the
# loaders open them at run time. DFPBF_RENDER=AUTO builds it when `glad` and stb_image_write.h
# are found, ON insists on it, OFF leaves it out. Defines DFPBF_HAVE_RENDER=1 for its users.
set(DFPBF_RENDER AUTO CACHE STRING "Build the headless renderer: AUTO, ON or OFF")
set_property(CACHE DFPBF_RENDER PROPERTY STRINGS AUTO ON OFF)

set(DFPBF_HAVE_RENDER OFF)
if(NOT DFPBF_RENDER STREQUAL "OFF")
  find_program(DFPBF_GLAD_EXECUTABLE glad)
  find_path(DFPBF_STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb)
  if(DFPBF_GLAD_EXECUTABLE AND DFPBF_STB_INCLUDE_DIR)
    set(DFPBF_HAVE_RENDER ON)
  elseif(DFPBF_RENDER STREQUAL "ON")
    message(FATAL_ERROR "DFPBF_RENDER=ON but the glad generator (python3-glad: ${DFPBF_GLAD_EXECUTABLE}) "
                        "or stb_image_write.h (libstb-dev: ${DFPBF_STB_INCLUDE_DIR}) was not found")
  endif()
endif()
message(STATUS "dfpbf: renderer ${DFPBF_HAVE_RENDER}")
set(DFPBF_HAVE_RENDER ${DFPBF_HAVE_RENDER} PARENT_SCOPE)
if(NOT DFPBF_HAVE_RENDER)
  return()
endif()

enable_language(C)

# GLAD 2: GL 4.5 core and EGL 1.5 with every extension, loaders included.
set(DFPBF_GLAD_DIR ${CMAKE_BINARY_DIR}/glad)
add_custom_command(
  OUTPUT ${DFPBF_GLAD_DIR}/src/gl.c ${DFPBF_GLAD_DIR}/src/egl.c
         ${DFPBF_GLAD_DIR}/include/glad/gl.h ${DFPBF_GLAD_DIR}/include/glad/egl.h
  COMMAND ${DFPBF_GLAD_EXECUTABLE} --quiet --reproducible --api gl:core=4.5,egl=1.5
          --out-path ${DFPBF_GLAD_DIR} c --loader
  COMMENT "Generating the GLAD loaders (GL 4.5 core, EGL 1.5)"
  VERBATIM)
add_library(dfpbf_glad STATIC ${DFPBF_GLAD_DIR}/src/gl.c ${DFPBF_GLAD_DIR}/src/egl.c)
target_include_directories(dfpbf_glad PUBLIC ${DFPBF_GLAD_DIR}/include)
target_link_libraries(dfpbf_glad PUBLIC ${CMAKE_DL_LIBS})
set_target_properties(dfpbf_glad PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The shaders of shaders/, embedded as string constants so that the program does not depend on
# the working directory.
set(DFPBF_SHADERS
  ${PROJECT_SOURCE_DIR}/shaders/points.vert ${PROJECT_SOURCE_DIR}/shaders/points.frag
  ${PROJECT_SOURCE_DIR}/shaders/lines.vert ${PROJECT_SOURCE_DIR}/shaders/lines.frag
  ${PROJECT_SOURCE_DIR}/shaders/overlay.vert ${PROJECT_SOURCE_DIR}/shaders/overlay.frag)
set(DFPBF_SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/render/embedded_shaders.h)
add_custom_command(
  OUTPUT ${DFPBF_SHADER_HEADER}
  COMMAND ${CMAKE_COMMAND} -DOUT=${DFPBF_SHADER_HEADER} "-DSHADERS=${DFPBF_SHADERS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${DFPBF_SHADERS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding shaders/"
  VERBATIM)

add_library(dfpbf_render STATIC
  camera.cpp
  colour_map.cpp
  egl_context.cpp
  gl_program.cpp
  point_renderer.cpp
  png_writer.cpp
  png_queue.cpp
  overlay.cpp
  frame_renderer.cpp
  ${DFPBF_SHADER_HEADER})
target_include_directories(dfpbf_render
  PUBLIC ${PROJECT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${GLM_INCLUDE_DIR})
target_include_directories(dfpbf_render SYSTEM PUBLIC ${DFPBF_STB_INCLUDE_DIR})
target_link_libraries(dfpbf_render PRIVATE dfpbf_glad)
target_compile_definitions(dfpbf_render PUBLIC DFPBF_HAVE_RENDER=1)
