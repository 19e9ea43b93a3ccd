# Shared compile settings for every odori target.
function(odori_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  if(ODORI_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(ODORI_SANITIZE)
  add_compile_options(-fsanitize=${ODORI_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ODORI_SANITIZE})
endif()

# odori_library(NAME SOURCES ... DEPS ...): a static library with the project's defaults,
# its headers included as "folder/file.h" from the source root.
function(odori_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  odori_target_defaults(${name})
endfunction()
