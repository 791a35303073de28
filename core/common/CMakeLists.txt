add_library(pc_common STATIC
  atomic_file.cpp
  bit_count.cpp
  circle_fit.cpp
)
target_include_directories(pc_common PUBLIC ${PRISMCAD_SOURCE_DIR})
target_link_libraries(pc_common PUBLIC Threads::Threads)
