# The Python module: the package ooze (ooze/__init__.py) around the compiled
# ooze._core (pybind11). In the build tree it lives in ${CMAKE_BINARY_DIR}/python,
# so PYTHONPATH=build/python finds it; `cmake --install` puts it in the
# interpreter's site directory under the install prefix.
file(GLOB OOZE_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation, which the libraries it links are built without.
pybind11_add_module(ooze_python MODULE NO_EXTRAS ${OOZE_PYTHON_SOURCES})
set_target_properties(ooze_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${OOZE_PYTHON_PACKAGE_DIR})
target_link_libraries(ooze_python PRIVATE ooze_app ooze_scene ooze_sim ooze_render)
target_include_directories(ooze_python PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_compile_options(ooze_python PRIVATE ${OOZE_WARNINGS})

file(GLOB OOZE_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ooze/*.py)
foreach(file ${OOZE_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${OOZE_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
endforeach()

# Where this interpreter looks for packages, relative to its prefix
# (lib/python3.11/dist-packages on Debian, lib/python3.11/site-packages elsewhere).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
          "import sys, sysconfig; p = sysconfig.get_path('platlib').replace(chr(92), '/'); k = p.find('lib/python'); print(p[k:] if k >= 0 else 'lib/python%d.%d/site-packages' % sys.version_info[:2])"
  OUTPUT_VARIABLE ooze_python_site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(OOZE_PYTHON_INSTALL_DIR ${ooze_python_site} CACHE STRING
    "Where `cmake --install` puts the package ooze, relative to the prefix")
install(TARGETS ooze_python LIBRARY DESTINATION ${OOZE_PYTHON_INSTALL_DIR}/ooze)
install(FILES ${OOZE_PYTHON_FILES} DESTINATION ${OOZE_PYTHON_INSTALL_DIR}/ooze)
