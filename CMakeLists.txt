cmake_minimum_required(VERSION 3.20)
project(ooze VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OOZE_BUILD_TESTS "Build the tests" ON)
option(OOZE_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(OOZE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OOZE_CHECK_INVARIANTS "Check the world's invariants after every substep (on with OOZE_SANITIZE)" OFF)
option(OOZE_NATIVE "Optimise the whole library for the build machine's CPU (-march=native), without runtime dispatch" OFF)
option(OOZE_DISPATCH "On x86-64, build the pair kernels for AVX2 and AVX-512 too, chosen at run time" ON)
option(OOZE_WERROR "Treat the project's warnings as errors (CI)" OFF)
option(OOZE_BUILD_PYTHON "Build the Python module (pybind11, python/)" ON)
option(OOZE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; scripts/fuzz.sh)" OFF)

include(GNUInstallDirs)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
# Box2D: its Debian source package compiled in (cmake/box2d_source.cmake says
# why), else Debian's libbox2d-dev, whose results for bodies follow the C library.
set(OOZE_BOX2D_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/third_party/box2d CACHE PATH
    "Box2D's unpacked Debian source package (scripts/fetch-box2d-source.sh)")
set(OOZE_BOX2D_BUNDLED OFF)
if(EXISTS ${OOZE_BOX2D_SOURCE}/include/box2d/box2d.h)
  set(OOZE_BOX2D_BUNDLED ON)
else()
  message(WARNING "No Box2D source in ${OOZE_BOX2D_SOURCE} (scripts/fetch-box2d-source.sh): "
                  "linking Debian's libbox2d, so scenes with bodies are not bit-identical "
                  "across CPUs or with the browser build")
  find_package(box2d 2.4 REQUIRED)
endif()

# Results must not depend on the machine that built them: GCC's default
# (-ffp-contract=fast) fuses a * b + c into one FMA where the target has it,
# which rounds once instead of twice, so an -march=native build and a portable
# one would drift apart bit by bit. Determinism.DamBreakGivesTheGoldenHash
# pins the result.
add_compile_options(-ffp-contract=off)

# -Wno-psabi: the eight-lane vectors of simd.hpp are passed between internal
# functions, whose ABI without AVX (the x86-64 copy of the pair kernels) is of no concern.
set(OOZE_WARNINGS -Wall -Wextra -Wshadow -Wno-psabi)
if(OOZE_WERROR)
  list(APPEND OOZE_WARNINGS -Werror)
endif()
# OOZE_ASSERT live and every substep checking the world (src/sim/invariants.hpp):
# always under the sanitizers.
if(OOZE_SANITIZE OR OOZE_CHECK_INVARIANTS)
  add_compile_definitions(OOZE_CHECK_INVARIANTS)
endif()
if(OOZE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(OOZE_FUZZ)
  # Coverage for libFuzzer in every library; only the fuzz targets link its main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Not the cached result of the check itself: that stays set when a build
# directory is reconfigured with OOZE_NATIVE off.
set(OOZE_MARCH_NATIVE OFF)
if(OOZE_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native OOZE_HAS_MARCH_NATIVE)
  set(OOZE_MARCH_NATIVE ${OOZE_HAS_MARCH_NATIVE})
endif()

# The simulation library: standard library only (and Box2D, for bodies).
file(GLOB OOZE_SIM_SOURCES CONFIGURE_DEPENDS src/sim/*.cpp)
add_library(ooze_sim ${OOZE_SIM_SOURCES})
add_library(ooze::ooze_sim ALIAS ooze_sim)
target_include_directories(ooze_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ooze_sim PUBLIC Threads::Threads)
if(OOZE_BOX2D_BUNDLED)
  include(cmake/box2d_source.cmake)
  ooze_add_box2d_objects(${OOZE_BOX2D_SOURCE})
  target_compile_options(ooze_box2d PRIVATE -w)  # a dependency's own warnings
  target_sources(ooze_sim PRIVATE $<TARGET_OBJECTS:ooze_box2d>)
  target_include_directories(ooze_sim PRIVATE ${OOZE_BOX2D_SOURCE}/include)
  # What links ooze_sim's passes directly (bench/) sees the same headers.
  add_library(ooze_box2d_headers INTERFACE)
  target_include_directories(ooze_box2d_headers INTERFACE ${OOZE_BOX2D_SOURCE}/include)
  add_library(box2d::box2d ALIAS ooze_box2d_headers)
else()
  target_link_libraries(ooze_sim PRIVATE box2d::box2d)
endif()
target_compile_options(ooze_sim PRIVATE ${OOZE_WARNINGS})
if(OOZE_MARCH_NATIVE)
  target_compile_options(ooze_sim PRIVATE -march=native)
endif()

# Runtime dispatch of the pair kernels (src/sim/pair_kernels.hpp): the library
# is built for plain x86-64, and its vectorised passes once more for AVX2 and
# for AVX-512, each copy in its own namespace. A copy is linked into one
# relocatable object whose groups are resolved (--force-group-allocation) and
# whose symbols are all made local but its kernel table: the inline functions
# and templates it instantiates, built for its CPU, can then never be picked by
# the linker for code that runs on a lesser one.
set(OOZE_PAIR_KERNEL_SOURCES src/sim/collisions.cpp src/sim/density_relaxation.cpp
    src/sim/springs.cpp src/sim/viscosity.cpp src/sim/wall_images.cpp
    src/sim/pair_kernel_table.cpp)
set(OOZE_DISPATCH_COPIES OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT OOZE_MARCH_NATIVE)
  set(OOZE_DISPATCH_COPIES ${OOZE_DISPATCH})
  set(OOZE_BASE_INSTRUCTION_SET "x86-64")
  # GNU ld (binutils) resolves section groups in a relocatable link; lld,
  # which CMake may pick as the linker for clang, does not.
  find_program(OOZE_GNU_LD NAMES ld.bfd ld)
  find_program(OOZE_GNU_OBJCOPY NAMES objcopy)
  if(OOZE_DISPATCH_COPIES)
    execute_process(COMMAND ${OOZE_GNU_LD} --help OUTPUT_VARIABLE ooze_ld_help ERROR_QUIET)
    if(NOT OOZE_GNU_OBJCOPY OR NOT ooze_ld_help MATCHES "force-group-allocation")
      message(STATUS "No GNU ld with --force-group-allocation: one copy of the pair kernels")
      set(OOZE_DISPATCH_COPIES OFF)
    endif()
  endif()
elseif(OOZE_MARCH_NATIVE)
  set(OOZE_BASE_INSTRUCTION_SET "native")
else()
  set(OOZE_BASE_INSTRUCTION_SET "portable")
endif()
target_compile_definitions(ooze_sim PRIVATE "OOZE_ISA_NAME=\"${OOZE_BASE_INSTRUCTION_SET}\"")
function(ooze_add_pair_kernels isa)
  add_library(ooze_pair_kernels_${isa} OBJECT ${OOZE_PAIR_KERNEL_SOURCES})
  target_include_directories(ooze_pair_kernels_${isa} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(ooze_pair_kernels_${isa} PRIVATE ${OOZE_WARNINGS} ${ARGN})
  target_compile_definitions(ooze_pair_kernels_${isa} PRIVATE OOZE_ISA=isa_${isa}
                             "OOZE_ISA_NAME=\"${isa}\"")
  set_target_properties(ooze_pair_kernels_${isa} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  set(linked ${CMAKE_CURRENT_BINARY_DIR}/pair_kernels_${isa}_linked.o)
  set(private ${CMAKE_CURRENT_BINARY_DIR}/pair_kernels_${isa}.o)
  add_custom_command(
    OUTPUT ${private}
    COMMAND ${OOZE_GNU_LD} -r --force-group-allocation -o ${linked}
            $<TARGET_OBJECTS:ooze_pair_kernels_${isa}>
    COMMAND ${OOZE_GNU_OBJCOPY} --keep-global-symbol=ooze_pair_kernels_isa_${isa} ${linked}
            ${private}
    DEPENDS ooze_pair_kernels_${isa} $<TARGET_OBJECTS:ooze_pair_kernels_${isa}>
    COMMAND_EXPAND_LISTS VERBATIM)
  target_sources(ooze_sim PRIVATE ${private})
  set_source_files_properties(${private} PROPERTIES EXTERNAL_OBJECT TRUE GENERATED TRUE)
endfunction()
if(OOZE_DISPATCH_COPIES)
  target_compile_definitions(ooze_sim PRIVATE OOZE_DISPATCH)
  ooze_add_pair_kernels(avx2 -mavx2 -mfma -mbmi -mbmi2)
  ooze_add_pair_kernels(avx512 -mavx2 -mfma -mbmi -mbmi2 -mavx512f -mavx512bw -mavx512cd
                        -mavx512dq -mavx512vl)
endif()
# No -ffast-math or -fassociative-math: with them GCC evaluates a pair's terms
# differently in the vector body and the scalar tail of a loop, which breaks the
# exact antisymmetry of the pair passes; momentum then drifts by 1e-4 per step
# instead of 1e-8 (measured on two colliding blobs).
set_target_properties(ooze_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Built-in scenes: every scenes/*.json compiled into the binary.
file(GLOB OOZE_SCENE_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenes/*.json)
set(OOZE_BUILTIN_SCENES_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_scenes_data.cpp)
add_custom_command(
  OUTPUT ${OOZE_BUILTIN_SCENES_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${OOZE_BUILTIN_SCENES_CPP}
          -DSCENE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/scenes
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_scenes.cmake
  DEPENDS ${OOZE_SCENE_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_scenes.cmake
  COMMENT "Embedding built-in scenes")

# Scene files: JSON parsing and strict validation into a WorldConfig.
file(GLOB OOZE_SCENE_SOURCES CONFIGURE_DEPENDS src/scene/*.cpp)
add_library(ooze_scene ${OOZE_SCENE_SOURCES} ${OOZE_BUILTIN_SCENES_CPP})
add_library(ooze::ooze_scene ALIAS ooze_scene)
target_include_directories(ooze_scene PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ooze_scene PUBLIC ooze_sim PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(ooze_scene PRIVATE ${OOZE_WARNINGS})
set_target_properties(ooze_scene PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The renderer (OpenGL 3.3 core through libepoxy; Dear ImGui for text) and the
# sandbox (SDL2). Dear ImGui is Debian's libimgui-dev 1.86, whose SDL2 and
# OpenGL 3 backends ship as sources; the OpenGL one loads its functions through
# epoxy, like the rest of the renderer.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(SDL2 REQUIRED IMPORTED_TARGET sdl2)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
set(OOZE_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends CACHE PATH
    "Where libimgui-dev puts the sources of its backends")
add_library(ooze_imgui_backends STATIC
  ${OOZE_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp ${OOZE_IMGUI_BACKENDS}/imgui_impl_sdl.cpp)
target_include_directories(ooze_imgui_backends PUBLIC /usr/include/imgui/backends)
target_compile_definitions(ooze_imgui_backends PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(ooze_imgui_backends PRIVATE -include epoxy/gl.h)
target_link_libraries(ooze_imgui_backends PUBLIC PkgConfig::IMGUI PkgConfig::EPOXY PkgConfig::SDL2 stb)

file(GLOB OOZE_RENDER_SOURCES CONFIGURE_DEPENDS src/render/*.cpp)
add_library(ooze_render STATIC ${OOZE_RENDER_SOURCES})
target_include_directories(ooze_render PUBLIC src)
target_link_libraries(ooze_render PUBLIC ooze_sim ooze_imgui_backends PkgConfig::EPOXY)
target_compile_options(ooze_render PRIVATE ${OOZE_WARNINGS})

file(GLOB OOZE_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_library(ooze_app STATIC ${OOZE_APP_SOURCES})
target_include_directories(ooze_app PUBLIC src)
target_link_libraries(ooze_app PUBLIC ooze_render ooze_scene PkgConfig::SDL2
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(ooze_app PRIVATE ${OOZE_WARNINGS})
# The Python module (python/) is a shared object that links these in.
set_target_properties(ooze_imgui_backends ooze_render ooze_app PROPERTIES
  POSITION_INDEPENDENT_CODE ON)

# The command-line tool.
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
file(GLOB OOZE_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(ooze ${OOZE_CLI_SOURCES})
target_include_directories(ooze PRIVATE ${CLI11_INCLUDE_DIR} src)
target_link_libraries(ooze PRIVATE ooze_app ooze_scene ooze_sim ooze_render nlohmann_json::nlohmann_json)
target_compile_options(ooze PRIVATE ${OOZE_WARNINGS})
set_target_properties(ooze PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The Python module (python/): Debian's pybind11-dev and python3-dev.
set(OOZE_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/ooze)
set(OOZE_HAVE_PYTHON OFF)
if(OOZE_BUILD_PYTHON AND (OOZE_SANITIZE OR OOZE_FUZZ))
  message(STATUS "No Python module under the sanitizers: it could not load into python3")
elseif(OOZE_BUILD_PYTHON)
  # Debian's own interpreter, whose packages (python3-numpy, python3-pytest)
  # the module and its tests use, before any other python3 on the PATH.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development)
  find_package(pybind11 CONFIG)
  if(Python3_FOUND AND pybind11_FOUND)
    set(OOZE_HAVE_PYTHON ON)
    add_subdirectory(python)
    # `ooze dataset` runs the module's generator (src/cli/dataset_command.cpp).
    target_compile_definitions(ooze PRIVATE
      "OOZE_PYTHON_EXECUTABLE=\"${Python3_EXECUTABLE}\""
      "OOZE_PYTHON_BUILD_DIR=\"${CMAKE_BINARY_DIR}/python\""
      "OOZE_PYTHON_INSTALL_DIR=\"${CMAKE_INSTALL_PREFIX}/${OOZE_PYTHON_INSTALL_DIR}\"")
  else()
    message(WARNING "No pybind11 or Python headers (Debian pybind11-dev python3-dev): "
                    "no Python module")
  endif()
endif()

if(OOZE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OOZE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Micro-benchmarks of the solver's passes (bench/): built, never run by ctest.
if(OOZE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Installation: library, headers, CMake package, binary, scenes.
install(TARGETS ooze_sim ooze_scene EXPORT oozeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS ooze RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ooze DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${OOZE_SCENE_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/ooze/scenes)
install(EXPORT oozeTargets NAMESPACE ooze:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ooze)
include(CMakePackageConfigHelpers)
if(OOZE_BOX2D_BUNDLED)
  set(OOZE_BOX2D_DEPENDENCY "# Box2D is compiled into ooze_sim (cmake/box2d_source.cmake).")
else()
  set(OOZE_BOX2D_DEPENDENCY "# ooze_sim uses Box2D privately (rigid bodies); static, so its users link it too.
find_dependency(box2d 2.4)")
endif()
configure_package_config_file(cmake/oozeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/oozeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ooze)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/oozeConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/oozeConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/oozeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ooze)
