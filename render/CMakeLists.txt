# The GL backends (WASHBOARD_GL, set in the top CMakeLists.txt): "auto" compiles every one
# whose development files are found, "osmesa" or "egl" exactly that one, and the other's
# package is then not even looked up, so that a system without it builds.
set(render_sources canvas.cpp color.cpp figure.cpp figures.cpp gl_context.cpp image.cpp layout_boxes.cpp
  text.cpp ticks.cpp)
set(render_gl_targets)
set(render_gl_definitions)
if(WASHBOARD_GL STREQUAL "auto" OR WASHBOARD_GL STREQUAL "egl")
  if(WASHBOARD_GL STREQUAL "egl")
    pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
  else()
    pkg_check_modules(EGL IMPORTED_TARGET egl)
  endif()
  if(EGL_FOUND)
    list(APPEND render_sources gl_egl.cpp)
    list(APPEND render_gl_targets PkgConfig::EGL)
    list(APPEND render_gl_definitions WASHBOARD_HAVE_EGL)
  endif()
endif()
if(WASHBOARD_GL STREQUAL "auto" OR WASHBOARD_GL STREQUAL "osmesa")
  if(WASHBOARD_GL STREQUAL "osmesa")
    pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  else()
    pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
  endif()
  if(OSMESA_FOUND)
    list(APPEND render_sources gl_osmesa.cpp)
    list(APPEND render_gl_targets PkgConfig::OSMESA)
    list(APPEND render_gl_definitions WASHBOARD_HAVE_OSMESA)
  endif()
endif()
if(NOT render_gl_targets)
  message(FATAL_ERROR "WASHBOARD_GL=${WASHBOARD_GL}: found neither EGL (Debian: libegl-dev) "
    "nor OSMesa (Debian: libosmesa6-dev)")
endif()
message(STATUS "washboard GL backends: ${render_gl_definitions}")

add_library(washboard_render STATIC ${render_sources})
target_include_directories(washboard_render PUBLIC ${WASHBOARD_INCLUDE_ROOT})
target_link_libraries(washboard_render PUBLIC washboard_core PNG::PNG ZLIB::ZLIB Freetype::Freetype
  ${render_gl_targets})
target_compile_definitions(washboard_render PRIVATE WASHBOARD_FONT_DIR="/usr/share/fonts/truetype/dejavu"
  ${render_gl_definitions})
