# Box2D compiled from Debian's source package (scripts/fetch-box2d-source.sh)
# into an object library that ooze_sim absorbs, with its sinf, cosf and atan2f
# mapped to Ooze's portable ones (include/ooze/portable_math.hpp). The C
# libraries round those three differently (glibc, glibc's FMA variant, which
# it picks at run time, and emscripten's musl), and a body's rotation goes
# through them every substep: built against Debian's libbox2d, a scene with
# bodies gives other bits on another CPU and in the browser.
function(ooze_add_box2d_objects source_dir)
  file(GLOB_RECURSE sources ${source_dir}/src/*.cpp)
  add_library(ooze_box2d OBJECT ${sources})
  target_include_directories(ooze_box2d PUBLIC ${source_dir}/include
                             PRIVATE ${source_dir}/src ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/../include)
  target_compile_options(ooze_box2d PRIVATE -include
                         ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/box2d_portable_math.h)
  set_target_properties(ooze_box2d PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_STANDARD 17)
endfunction()
