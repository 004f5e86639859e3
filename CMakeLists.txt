cmake_minimum_required(VERSION 3.18...3.31)
project(ei_framework LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# A wheel build (scikit-build-core defines SKBUILD) needs only the module; a plain build is for ctest.
if(DEFINED SKBUILD)
  set(_ei_python_default ON)
  set(_ei_tests_default OFF)
else()
  set(_ei_python_default OFF)
  set(_ei_tests_default ON)
endif()
option(EI_WERROR "Treat compiler warnings as errors" OFF)
option(EI_BUILD_PYTHON "Build the _kernel Python module" ${_ei_python_default})
option(EI_BUILD_TESTS "Build the GoogleTest executables" ${_ei_tests_default})

enable_testing()
add_subdirectory(cpp)
