# cmake -DOUT=header -DSHADERS="a.vert;b.frag" -P embed_shaders.cmake
# Writes each shader as `inline constexpr const char* kShader_<name>_<ext>` (a raw string).
set(text "// Generated from shaders/ by render/embed_shaders.cmake; do not edit.\n#pragma once\n\nnamespace dfpbf::render::shaders {\n")
foreach(f IN LISTS SHADERS)
  file(READ ${f} body)
  get_filename_component(name ${f} NAME_WE)
  get_filename_component(ext ${f} EXT)
  string(REPLACE "." "" ext "${ext}")
  string(APPEND text "inline constexpr const char* ${name}_${ext} = R\"glsl(${body})glsl\";\n")
endforeach()
string(APPEND text "}  // namespace dfpbf::render::shaders\n")
file(WRITE ${OUT}.tmp "${text}")
file(RENAME ${OUT}.tmp ${OUT})
