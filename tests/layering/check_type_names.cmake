# One definition per name: every struct, class and enum defined at namespace level in a header under
# core/, render/, ui/ or app/ must have a name no other header defines. Two types of the same name in
# namespace prismcad, linked into one binary, break the one-definition rule: the linker keeps one
# copy of their inline member functions for both (a crash, not a build error).
# Usage: cmake -DSRC=<tree> -P check_type_names.cmake
file(GLOB_RECURSE headers RELATIVE ${SRC} ${SRC}/core/*.h ${SRC}/render/*.h ${SRC}/ui/*.h ${SRC}/app/*.h)
set(failures "")
foreach(h ${headers})
  file(STRINGS ${SRC}/${h} lines REGEX "^(struct|class|enum class|enum) [A-Za-z_][A-Za-z0-9_]*")
  foreach(line ${lines})
    if(line MATCHES ";[ \t]*$" OR line MATCHES "^(struct|class|enum class|enum) [A-Za-z0-9_]+::")
      continue()  # a forward declaration, or a member defined out of its class
    endif()
    string(REGEX REPLACE "^(struct|class|enum class|enum) ([A-Za-z_][A-Za-z0-9_]*).*" "\\2" name "${line}")
    if(DEFINED seen_${name} AND NOT "${seen_${name}}" STREQUAL "${h}")
      string(APPEND failures "  ${name}: ${seen_${name}} and ${h}\n")
    else()
      set(seen_${name} ${h})
    endif()
  endforeach()
endforeach()
if(failures)
  message(FATAL_ERROR "type names defined in two headers (rename one):\n${failures}")
endif()
message(STATUS "type names: ${SRC}: every name defined once")
