prismcad_add_test(test_render SOURCES test_render.cpp LIBS pc_render_glvnd pc_render)
if(TARGET pc_render_osmesa)
  # The same tests against the OSMesa flavour (GL from libOSMesa only).
  prismcad_add_test(test_render_osmesa SOURCES test_render.cpp LIBS pc_render_osmesa pc_render)
endif()
