cmake_minimum_required(VERSION 3.25)
project(glint LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# The executable lands at build/glint.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# glslang 12 on Debian needs Threads found before it.
find_package(Threads REQUIRED)
find_package(glslang CONFIG REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
# Header-only on Debian: read by glint grade's assignment files.
find_package(tomlplusplus REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Results must be the IEEE operations the source spells, as drivers compute
# them: a * b + c is never fused unless the code calls fma. This matters in
# the functions cloned for x86-64-v3, where FMA instructions exist.
add_compile_options(-ffp-contract=off)

# Each module is one library of every .cpp in its folder (and subfolders).
function(glint_add_module name folder)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${folder}/*.cpp)
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
endfunction()

glint_add_module(glint_interp interp)
target_compile_options(glint_interp PRIVATE -O3 -fno-math-errno)

glint_add_module(glint_frontend frontend)
target_link_libraries(glint_frontend PUBLIC glint_interp PRIVATE glslang::glslang glslang::glslang-default-resource-limits)

glint_add_module(glint_runtime runtime)
target_link_libraries(glint_runtime PUBLIC glint_interp glm::glm nlohmann_json::nlohmann_json PNG::PNG Threads::Threads)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# Only OSMesa's header: the library is opened with dlopen when a reference
# driver is first used (runtime/reference/osmesa_driver.cpp).
target_include_directories(glint_runtime PUBLIC ${OSMESA_INCLUDE_DIRS})
target_link_libraries(glint_runtime PUBLIC ${CMAKE_DL_LIBS})

file(GLOB_RECURSE cli_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cli/*.cpp)
add_executable(glint ${cli_sources})
target_link_libraries(glint PRIVATE glint_runtime glint_frontend CLI11::CLI11 tomlplusplus::tomlplusplus)
# GNU readline for glint debug's prompt (line editing and history on a terminal).
target_link_libraries(glint PRIVATE readline)

# Tests: one tests/<module>_test.cpp per module, each its own ctest entry.
enable_testing()
set(GLINT_SHARED_DIR ${CMAKE_SOURCE_DIR}/../shared CACHE PATH "The shared lecture, three.js and dEQP material")
function(glint_add_test module)
  add_executable(${module}_test ${CMAKE_SOURCE_DIR}/tests/${module}_test.cpp ${ARGN})
  target_link_libraries(${module}_test PRIVATE glint_runtime glint_frontend GTest::gtest GTest::gtest_main)
  target_compile_definitions(${module}_test PRIVATE
    GLINT_SOURCE_DIR="${CMAKE_SOURCE_DIR}" GLINT_BINARY_DIR="${CMAKE_BINARY_DIR}"
    GLINT_SHARED_DIR="${GLINT_SHARED_DIR}")
  add_test(NAME ${module} COMMAND ${module}_test WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(${module} PROPERTIES TIMEOUT 900)
endfunction()

file(GLOB test_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*_test.cpp)
foreach(test_file ${test_files})
  get_filename_component(test_name ${test_file} NAME_WE)
  string(REGEX REPLACE "_test$" "" module ${test_name})
  glint_add_test(${module})
endforeach()
# The debugger's test drives glint under a pseudo-terminal (forkpty).
if(TARGET debug_test)
  target_link_libraries(debug_test PRIVATE util)
endif()

# Microbenchmarks of the executor and the rasterizer: a program, not a ctest test.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  file(GLOB microbench_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
  add_executable(glint_microbench ${microbench_sources})
  target_link_libraries(glint_microbench PRIVATE glint_runtime glint_frontend benchmark::benchmark_main)
endif()
