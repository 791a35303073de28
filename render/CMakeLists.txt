# render: GL contexts by name, framebuffers, mesh drawing, camera, PNG io and image compare, over OpenGL
# 3.3 core. Depends on core, never the reverse.
#
# GL entry points are resolved when an executable links one of the two flavours below, never both:
#   pc_render_glvnd   glfw + surfaceless EGL contexts, GL from GLVND's libOpenGL (the `prismcad` binary);
#                     ImGui's stock OpenGL3 backend (in libimgui.a) loads GL itself.
#   pc_render_osmesa  the OSMesa context, GL from libOSMesa (the `prismcad-gui-osmesa` binary), with ImGui's
#                     OpenGL3 backend compiled here with a custom loader: the stock one cannot load GL
#                     from OSMesa. An OBJECT library so its backend objects win over libimgui.a's.
add_library(pc_render STATIC
  camera.cpp
  framebuffer.cpp
  image.cpp
  mesh_renderer.cpp
  axes.cpp
  thumbnail.cpp
  side_by_side.cpp
  texture.cpp
)
target_include_directories(pc_render SYSTEM PUBLIC ${STB_INCLUDE_DIR})
target_link_libraries(pc_render PUBLIC pc_mesh pc_common)
find_library(PRISMCAD_STB_LIBRARY stb)
if(PRISMCAD_STB_LIBRARY)
  target_link_libraries(pc_render PRIVATE ${PRISMCAD_STB_LIBRARY})
endif()

add_library(pc_render_glvnd STATIC
  gl_context.cpp
  context_glfw.cpp
  context_egl.cpp
)
target_compile_definitions(pc_render_glvnd PRIVATE PRISMCAD_HAVE_GLFW=1 PRISMCAD_HAVE_EGL=1)
target_link_libraries(pc_render_glvnd PUBLIC pc_render glfw OpenGL::GL OpenGL::EGL)

if(OSMESA_FOUND)
  set(PRISMCAD_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
  add_library(pc_render_osmesa OBJECT
    gl_context.cpp
    context_osmesa.cpp
    ${PRISMCAD_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp
  )
  target_compile_definitions(pc_render_osmesa PRIVATE PRISMCAD_HAVE_OSMESA=1)
  set_source_files_properties(${PRISMCAD_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp PROPERTIES
    COMPILE_DEFINITIONS "IMGUI_IMPL_OPENGL_LOADER_CUSTOM=1;GL_GLEXT_PROTOTYPES=1"
    COMPILE_OPTIONS "-include;${PRISMCAD_SOURCE_DIR}/render/gl.h;-w")
  target_include_directories(pc_render_osmesa PRIVATE /usr/include/imgui/backends)
  target_link_libraries(pc_render_osmesa PUBLIC pc_render PkgConfig::OSMESA PkgConfig::IMGUI)
endif()
