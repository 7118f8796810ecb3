# Google Benchmark micro-benchmarks of the grid build and of each pass of a
# substep (passes_benchmark.cpp says what each isolates). Run by hand, not a
# test: timings need a quiet machine, which ctest does not promise.
find_package(benchmark REQUIRED)

add_executable(ooze_passes_benchmark passes_benchmark.cpp)
# src/ for the solver's internal headers (sim/world_state.hpp): the passes are
# called directly, below the public World API.
target_include_directories(ooze_passes_benchmark PRIVATE
  ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include)
# box2d: couple_bodies needs the Box2D world that World::step() builds, so the
# benchmark builds one itself (sim/body_engine.hpp), and ooze_sim links Box2D
# only privately.
target_link_libraries(ooze_passes_benchmark PRIVATE ooze_sim box2d::box2d benchmark::benchmark)
target_compile_options(ooze_passes_benchmark PRIVATE ${OOZE_WARNINGS})
if(OOZE_MARCH_NATIVE)
  # The inline helpers of world_state.hpp compile into this binary: same flags as the library.
  target_compile_options(ooze_passes_benchmark PRIVATE -march=native)
endif()
set_target_properties(ooze_passes_benchmark PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
