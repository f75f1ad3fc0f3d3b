# import terrell (README.md, "Python"): a pybind11 module next to the terrell binary, built with
# Debian's python3 (the one with python3-numpy; another python3 may come first on PATH).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(terrell_py module.cpp image.cpp options.cpp render.cpp scene.cpp)
set_target_properties(terrell_py PROPERTIES OUTPUT_NAME terrell
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(terrell_py PRIVATE TERRELL_VERSION="${PROJECT_VERSION}")
terrell_on_floor(terrell_py python)
target_link_libraries(terrell_py PRIVATE terrell_job)
add_dependencies(terrell_py rgb2spec_table)

if(TERRELL_TESTS)
  add_test(NAME Python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(Python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR};TERRELL_CLI=$<TARGET_FILE:terrell>"
    LABELS integration TIMEOUT 600)
endif()
