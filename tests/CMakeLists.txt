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
# Behaviour tests that simulate many seconds carry the label "slow": the
# sanitizer run (scripts/test.sh) leaves them out with ctest -LE slow. So does
# the longest determinism test, 90 s under the sanitizers; the renumbering it
# checks runs there in Sources.IdsStayBoundedAndSpringsFollowTheirRenumbering.
set(OOZE_SLOW_TESTS
  Sources.RenumberedRunsStayDeterministic
  FluidBehaviour.TenSecondDamBreakStaysHealthy
  FluidBehaviour.ThreeLayersSettleInOrderOfDensity
  FluidBehaviour.TwoFluidsTurnOver
  FluidBehaviour.AnInterfaceAtRestIsNoLivelierThanTheFluidsBesideIt
  Bodies.ATiltedPlankSettlesFlat
  Bodies.FloatingBoxesRestAtTheirArchimedesDepths
  Bodies.ABodyBetweenTwoFluidDensitiesRestsAtTheirInterface
  Bodies.ADenseBoxSinksToTheFloor
  Bodies.APoolWithABodyHeldInItStaysAtRest
  BodyGhosts.APoolWithABodyHeldInItStaysAtRestUnderTheSoftenedPressure
  RelaxationEnergy.WithTheTensionInThePressureAPoolStaysAtRestAtManySubsteps
  DensityProjection.HoldsAReleasedColumnWithinThreePercentOfRestAtEightSubsteps
  DensityProjection.ASettledPoolIsAsStillAsWithoutIt
  DensityProjection.HoldsTheColumnBesideALargeFixedBlock
  DensityProjection.HoldsTheTankAtSpacing0006WithinThreePercentAtAFifthOfTheSubsteps)
list(JOIN OOZE_SLOW_TESTS ":" OOZE_SLOW_FILTER)
gtest_discover_tests(ooze_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${OOZE_SLOW_FILTER}"
                     PROPERTIES TIMEOUT 600)
gtest_discover_tests(ooze_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${OOZE_SLOW_FILTER}"
                     PROPERTIES TIMEOUT 900 LABELS slow)

# cmake --install and find_package(ooze) from another project. Not under the
# sanitizers: the consumer would need their runtime flags too.
if(NOT OOZE_SANITIZE)
  add_test(NAME Install.FindPackageFromAnotherProject
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(Install.FindPackageFromAnotherProject PROPERTIES TIMEOUT 300)
endif()

# ooze run --export read back by VTK's own readers and meshio (Debian's
# python3-vtk9 and python3-meshio).
find_program(OOZE_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME Export.FramesOpenInVtkAndMeshioAndMatchTheReport
         COMMAND ${OOZE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/export/export_test.py
                 $<TARGET_FILE:ooze>)
set_tests_properties(Export.FramesOpenInVtkAndMeshioAndMatchTheReport PROPERTIES TIMEOUT 300)

# The browser build (scripts/build-web.sh; scripts/test.sh passes its
# directory): the same results as this build, and the page in headless
# Chromium, which keeps its screenshot in artifacts/.
set(OOZE_WEB_DIR "" CACHE PATH "The built browser page, for its tests (scripts/build-web.sh)")
if(OOZE_WEB_DIR AND NOT OOZE_SANITIZE)
  find_program(OOZE_NODE NAMES node nodejs REQUIRED)
  add_test(NAME Web.SameStateHashesAsTheNativeBuild
           COMMAND ${OOZE_NODE} --no-experimental-fetch
                   ${CMAKE_CURRENT_SOURCE_DIR}/web/same_results.js ${OOZE_WEB_DIR}/ooze.js
                   $<TARGET_FILE:ooze>)
  add_test(NAME Web.ThePageWorksInHeadlessChromium
           COMMAND ${OOZE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/web/page_test.py
                   ${OOZE_WEB_DIR} $<TARGET_FILE:ooze> ${PROJECT_BINARY_DIR}/artifacts/web_page.png)
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/artifacts)
  set_tests_properties(Web.SameStateHashesAsTheNativeBuild Web.ThePageWorksInHeadlessChromium
                       PROPERTIES TIMEOUT 300)
endif()

# Each extra copy of the pair kernels exports its table and nothing else.
if(OOZE_DISPATCH_COPIES)
  foreach(isa avx2 avx512)
    add_test(NAME PairKernels.ExtraCopyExportsOnlyItsTable_${isa}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pair_kernel_symbols.sh
                     ${PROJECT_BINARY_DIR}/pair_kernels_${isa}.o ooze_pair_kernels_isa_${isa})
  endforeach()
endif()

# The real app, driven from outside: the sandbox in a window under its own
# Xvfb (xdotool input, status lines and screenshots), and `ooze render` with
# no display (ffprobe on the MP4, the PNG frames). They skip (exit 77) when
# Xvfb, xdotool or ffmpeg is missing. Under the sanitizers leak checking is
# off for them: Mesa and SDL keep allocations until exit.
find_program(OOZE_PYTHON3 python3)
if(OOZE_PYTHON3)
  add_test(NAME Gui.SandboxUnderXvfb
           COMMAND ${OOZE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/gui/sandbox_test.py $<TARGET_FILE:ooze>)
  add_test(NAME Gui.RenderHeadless
           COMMAND ${OOZE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/gui/render_test.py $<TARGET_FILE:ooze>)
  set_tests_properties(Gui.SandboxUnderXvfb Gui.RenderHeadless PROPERTIES
    TIMEOUT 600 SKIP_RETURN_CODE 77 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  # The sandbox test starts an X server: one at a time, and not beside the render test's load.
  set_tests_properties(Gui.SandboxUnderXvfb PROPERTIES RUN_SERIAL TRUE)
endif()

# The Python module (python/), with pytest: one test per file. Not in the
# sanitizer build, which builds no module (a sanitized extension cannot load
# into an unsanitized interpreter).
if(OOZE_HAVE_PYTHON)
  foreach(area scenes world views threads install dataset dask)
    string(SUBSTRING ${area} 0 1 first)
    string(TOUPPER ${first} first)
    string(SUBSTRING ${area} 1 -1 rest)
    add_test(NAME Python.${first}${rest}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${area}.py)
    set_tests_properties(Python.${first}${rest} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;OOZE_CLI=$<TARGET_FILE:ooze>;OOZE_BUILD_DIR=${PROJECT_BINARY_DIR};OOZE_CMAKE=${CMAKE_COMMAND};OOZE_PYTHON_INSTALL_DIR=${OOZE_PYTHON_INSTALL_DIR}")
  endforeach()
  # Timing checks, and a cluster of worker processes: the cores to themselves.
  set_tests_properties(Python.Threads Python.Dask PROPERTIES RUN_SERIAL TRUE)
endif()
if(OOZE_HAVE_PYTHON)
  # docs/PYTHON.md's tutorial runs as written (shorter).
  add_test(NAME Python.TutorialSweepRuns
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/viscosity_sweep.py
                   --seconds 0.2 --out ${CMAKE_CURRENT_BINARY_DIR}/python_viscosity_sweep.png)
  set_tests_properties(Python.TutorialSweepRuns PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endif()
