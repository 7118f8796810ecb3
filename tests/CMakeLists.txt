find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB OOZE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(ooze_tests ${OOZE_TEST_SOURCES})
target_include_directories(ooze_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(ooze_tests PRIVATE ooze_scene ooze_sim nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_options(ooze_tests PRIVATE ${OOZE_WARNINGS})
target_compile_definitions(ooze_tests PRIVATE
  OOZE_BINARY="$<TARGET_FILE:ooze>"
  OOZE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(ooze_tests ooze)
gtest_discover_tests(ooze_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# cmake --install and find_package(ooze) from another project. Not under the
# sanitizers: the consumer would need their runtime flags too.
if(NOT OOZE_SANITIZE)
  add_test(NAME Install.FindPackageFromAnotherProject
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(Install.FindPackageFromAnotherProject PROPERTIES TIMEOUT 300)
endif()
