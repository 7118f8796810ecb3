# The browser build (scripts/build-web.sh runs it under emcmake): the
# simulation and scene libraries, the desktop's renderer on WebGL2 and the
# page's bindings, compiled to one WebAssembly module with wasm SIMD. Box2D is
# Debian's source package, compiled in as the native build does
# (cmake/box2d_source.cmake).
cmake_minimum_required(VERSION 3.20)
project(ooze_web LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(OOZE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(OOZE_BOX2D_SOURCE ${OOZE_ROOT}/third_party/box2d CACHE PATH
    "Box2D's unpacked Debian source package (scripts/fetch-box2d-source.sh)")
set(OOZE_JSON_INCLUDE "" CACHE PATH "A directory holding nlohmann/json.hpp")

# The same rounding as the native build (its CMakeLists.txt says why), and
# wasm-native exceptions: the scene loader reports errors by throwing.
set(OOZE_WEB_FLAGS -O3 -msimd128 -ffp-contract=off -fwasm-exceptions)

file(GLOB OOZE_SIM_SOURCES ${OOZE_ROOT}/src/sim/*.cpp)
file(GLOB OOZE_SCENE_SOURCES ${OOZE_ROOT}/src/scene/*.cpp)
# The page does not write scene files (`save_scene`), and the writer's
# shortest float text needs std::to_chars for floats, which emscripten's libc++
# lacks.
list(REMOVE_ITEM OOZE_SCENE_SOURCES ${OOZE_ROOT}/src/scene/scene_writer.cpp)
file(GLOB OOZE_WEB_SOURCES ${OOZE_ROOT}/src/web/*.cpp)
file(GLOB OOZE_SCENE_FILES ${OOZE_ROOT}/scenes/*.json)
set(OOZE_BUILTIN_SCENES_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_scenes_data.cpp)
add_custom_command(
  OUTPUT ${OOZE_BUILTIN_SCENES_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${OOZE_BUILTIN_SCENES_CPP} -DSCENE_DIR=${OOZE_ROOT}/scenes
          -P ${OOZE_ROOT}/cmake/embed_scenes.cmake
  DEPENDS ${OOZE_SCENE_FILES} ${OOZE_ROOT}/cmake/embed_scenes.cmake)

include(${OOZE_ROOT}/cmake/box2d_source.cmake)
ooze_add_box2d_objects(${OOZE_BOX2D_SOURCE})
target_compile_options(ooze_box2d PRIVATE ${OOZE_WEB_FLAGS} -w)

add_executable(ooze
  ${OOZE_SIM_SOURCES} ${OOZE_SCENE_SOURCES} ${OOZE_BUILTIN_SCENES_CPP} ${OOZE_WEB_SOURCES}
  ${OOZE_ROOT}/src/render/renderer.cpp ${OOZE_ROOT}/src/render/gl_program.cpp
  ${OOZE_ROOT}/src/render/snapshot.cpp ${OOZE_ROOT}/src/app/tools.cpp
  $<TARGET_OBJECTS:ooze_box2d>)
target_include_directories(ooze PRIVATE ${OOZE_ROOT}/include ${OOZE_ROOT}/src
  ${OOZE_BOX2D_SOURCE}/include ${OOZE_JSON_INCLUDE})
target_compile_definitions(ooze PRIVATE "OOZE_ISA_NAME=\"wasm-simd128\"")
target_compile_options(ooze PRIVATE ${OOZE_WEB_FLAGS} -Wall -Wextra -Wshadow)
# One module for the page and for Node (the tests): ooze.js defines
# createOoze(), which resolves to the module with World and View.
target_link_options(ooze PRIVATE ${OOZE_WEB_FLAGS} --bind -sMODULARIZE=1
  -sEXPORT_NAME=createOoze -sENVIRONMENT=web,node -sALLOW_MEMORY_GROWTH=1
  -sMAXIMUM_MEMORY=2GB -sMIN_WEBGL_VERSION=2 -sMAX_WEBGL_VERSION=2)
