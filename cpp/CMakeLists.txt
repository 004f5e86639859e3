# Eigen comes from PyPI's cmeel-eigen, whose CMake config sits in <site-packages>/cmeel.prefix.
find_package(Eigen3 3.4 CONFIG QUIET)
if(NOT Eigen3_FOUND)
  find_package(Python COMPONENTS Interpreter REQUIRED)
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -c
      "import os, sys; print(';'.join(p for p in (os.path.join(d, 'cmeel.prefix') for d in sys.path) if os.path.isdir(p)))"
    OUTPUT_VARIABLE _ei_cmeel_prefixes
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND CMAKE_PREFIX_PATH ${_ei_cmeel_prefixes})
  find_package(Eigen3 3.4 CONFIG)
  if(NOT Eigen3_FOUND)
    message(FATAL_ERROR "Eigen 3.4 not found: run `${Python_EXECUTABLE} -m pip install cmeel-eigen` or set Eigen3_DIR")
  endif()
endif()

if(MSVC)
  add_compile_options(/W4 $<$<BOOL:${EI_WERROR}>:/WX>)
else()
  add_compile_options(-Wall -Wextra $<$<BOOL:${EI_WERROR}>:-Werror>)
endif()

# Link-time optimisation lets the fleet stepper inline the small geometry functions of the other sources
# (measured 7-9 % per step); results are unchanged because nothing here relaxes IEEE arithmetic.
include(CheckIPOSupported)
check_ipo_supported(RESULT EI_IPO_SUPPORTED OUTPUT EI_IPO_MESSAGE LANGUAGES CXX)

# Built once; the Python module and every test executable link this same library.
file(GLOB EI_KERNEL_SOURCES CONFIGURE_DEPENDS kernel/*.cpp)
add_library(ei_kernel STATIC ${EI_KERNEL_SOURCES})
target_include_directories(ei_kernel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/kernel)
target_link_libraries(ei_kernel PUBLIC Eigen3::Eigen)
# The reference's single-precision arithmetic (kernel/single_precision.hpp) is reproduced bit for bit only
# if every product and sum is rounded on its own, so no multiply-add may be fused, wherever FMA exists.
if(NOT MSVC)
  target_compile_options(ei_kernel PRIVATE -ffp-contract=off)
endif()
if(EI_IPO_SUPPORTED AND CMAKE_BUILD_TYPE MATCHES "Release|RelWithDebInfo")
  set_property(TARGET ei_kernel PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
endif()
# Hidden visibility matches what pybind11 gives the module it is linked into.
set_target_properties(ei_kernel PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

if(EI_BUILD_PYTHON)
  find_package(Python 3.10 COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG QUIET)
  if(NOT pybind11_FOUND)
    execute_process(
      COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
      OUTPUT_VARIABLE pybind11_DIR
      OUTPUT_STRIP_TRAILING_WHITESPACE)
    find_package(pybind11 CONFIG REQUIRED)
  endif()
  file(GLOB EI_BINDING_SOURCES CONFIGURE_DEPENDS bindings/*.cpp)
  if(NOT EI_BINDING_SOURCES)
    message(FATAL_ERROR "EI_BUILD_PYTHON is ON but cpp/bindings/ has no .cpp files")
  endif()
  pybind11_add_module(_kernel MODULE ${EI_BINDING_SOURCES})
  target_link_libraries(_kernel PRIVATE ei_kernel)
  if(EI_IPO_SUPPORTED AND CMAKE_BUILD_TYPE MATCHES "Release|RelWithDebInfo")
    set_property(TARGET _kernel PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
  endif()
  install(TARGETS _kernel LIBRARY DESTINATION ei_framework)
  # The Hydra configs travel inside the package so that an installed ei-run finds them.
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/conf/ DESTINATION ei_framework/conf)
endif()

if(EI_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB EI_TEST_SOURCES CONFIGURE_DEPENDS tests/test_*.cpp)
  foreach(source IN LISTS EI_TEST_SOURCES)
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE ei_kernel GTest::gtest_main)
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST)
  endforeach()
endif()
