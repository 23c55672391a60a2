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
# glint grade package deflates its zip with zlib.
find_package(ZLIB REQUIRED)
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
# Header-only on Debian: read by glint grade's assignment files.
find_package(tomlplusplus REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Results must be the IEEE operations the source spells, as drivers compute
# them: a * b + c is never fused unless the code calls fma. This matters in
# the functions cloned for x86-64-v3, where FMA instructions exist.
add_compile_options(-ffp-contract=off)

# Each module is one library of every .cpp in its folder (and subfolders),
# less the subfolders named after EXCLUDE.
function(glint_add_module name folder)
  cmake_parse_arguments(PARSE_ARGV 2 module "" "" "EXCLUDE")
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${folder}/*.cpp)
  foreach(excluded ${module_EXCLUDE})
    list(FILTER sources EXCLUDE REGEX "^${CMAKE_SOURCE_DIR}/${folder}/${excluded}/")
  endforeach()
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
endfunction()

# The layers, lowest first: interp ← frontend, interp ← runtime ← reference,
# and tools over all of them; cli is the glint program over tools.
glint_add_module(glint_interp interp EXCLUDE native)
target_compile_options(glint_interp PRIVATE -O3 -fno-math-errno)
target_link_libraries(glint_interp PUBLIC ${CMAKE_DL_LIBS})

# The machine-code compiler (interp/native/): a module of its own, the only
# code that links LLVM, opened by interp/native_code.cpp when first needed.
find_package(LLVM 14 CONFIG)
if(LLVM_FOUND)
  add_library(glint_native MODULE ${CMAKE_SOURCE_DIR}/interp/native/compiler.cpp)
  target_include_directories(glint_native PRIVATE ${CMAKE_SOURCE_DIR})
  target_include_directories(glint_native SYSTEM PRIVATE ${LLVM_INCLUDE_DIRS})
  target_compile_definitions(glint_native PRIVATE ${LLVM_DEFINITIONS})
  target_link_libraries(glint_native PRIVATE LLVM)
  set_target_properties(glint_native PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR} PREFIX "lib"
                        OUTPUT_NAME glint_native CXX_VISIBILITY_PRESET hidden)
  target_compile_definitions(glint_interp PRIVATE GLINT_NATIVE_MODULE_DIR="${CMAKE_BINARY_DIR}")
else()
  message(WARNING "LLVM 14 not found: glint runs every shader in its executor, with no machine code")
endif()

glint_add_module(glint_frontend frontend)
target_link_libraries(glint_frontend PUBLIC glint_interp PRIVATE glslang::glslang glslang::glslang-default-resource-limits)

glint_add_module(glint_runtime runtime EXCLUDE reference)
target_link_libraries(glint_runtime PUBLIC glint_interp glm::glm nlohmann_json::nlohmann_json PNG::PNG Threads::Threads)

# The reference drivers: Mesa through OSMesa or EGL. Only the headers are
# needed to build; the libraries are opened with dlopen when a driver is
# first used (runtime/reference/driver_library.h).
option(GLINT_WITH_OSMESA "Build the OSMesa reference driver (llvmpipe, softpipe)" ON)
file(GLOB reference_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/runtime/reference/*.cpp)
if(GLINT_WITH_OSMESA)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  list(FILTER reference_sources EXCLUDE REGEX "/without_osmesa\\.cpp$")
else()
  list(FILTER reference_sources EXCLUDE REGEX "/(osmesa_driver|probe_draw)\\.cpp$")
endif()
add_library(glint_reference STATIC ${reference_sources})
target_include_directories(glint_reference PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(glint_reference PUBLIC glint_runtime ${CMAKE_DL_LIBS})
if(GLINT_WITH_OSMESA)
  target_include_directories(glint_reference PRIVATE ${OSMESA_INCLUDE_DIRS})
endif()

# The tools as a library: what every face of glint (the cli, the web page,
# the DAP server) and the tests call.
glint_add_module(glint_tools tools)
target_link_libraries(glint_tools PUBLIC glint_reference glint_runtime glint_frontend tomlplusplus::tomlplusplus ZLIB::ZLIB)
# glint view's server (tools/view/) and its page, whose files are built in as bytes.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(glint_tools PUBLIC PkgConfig::HTTPLIB)
file(GLOB view_page_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/view/page/*)
set(view_page_assets ${CMAKE_BINARY_DIR}/generated/view_page_assets.cpp)
add_custom_command(OUTPUT ${view_page_assets}
  COMMAND ${CMAKE_COMMAND} -DPAGE_FOLDER=${CMAKE_SOURCE_DIR}/tools/view/page -DOUTPUT=${view_page_assets}
          -P ${CMAKE_SOURCE_DIR}/tools/view/embed_page.cmake
  DEPENDS ${view_page_files} ${CMAKE_SOURCE_DIR}/tools/view/embed_page.cmake
  COMMENT "Embedding glint view's page")
target_sources(glint_tools PRIVATE ${view_page_assets})

file(GLOB_RECURSE cli_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cli/*.cpp)
add_executable(glint ${cli_sources})
target_link_libraries(glint PRIVATE glint_tools CLI11::CLI11)
# GNU readline for glint debug's prompt (line editing and history on a terminal).
target_link_libraries(glint PRIVATE readline)
# glint --version names the commit it was built from, found again at every build.
add_custom_target(glint_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${CMAKE_BINARY_DIR}/generated/glint_commit.h
          -P ${CMAKE_SOURCE_DIR}/cli/glint_commit.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/glint_commit.h)
add_dependencies(glint glint_commit)
if(TARGET glint_native)
  add_dependencies(glint glint_native)
endif()
target_include_directories(glint PRIVATE ${CMAKE_BINARY_DIR}/generated)

# Tests: one tests/<module>_test.cpp per module, each its own ctest entry.
enable_testing()
set(GLINT_SHARED_DIR ${CMAKE_SOURCE_DIR}/../shared CACHE PATH "The shared lecture, three.js and dEQP material")
function(glint_add_test module)
  add_executable(${module}_test ${CMAKE_SOURCE_DIR}/tests/${module}_test.cpp ${ARGN})
  target_link_libraries(${module}_test PRIVATE glint_tools GTest::gtest GTest::gtest_main)
  target_compile_definitions(${module}_test PRIVATE
    GLINT_SOURCE_DIR="${CMAKE_SOURCE_DIR}" GLINT_BINARY_DIR="${CMAKE_BINARY_DIR}"
    GLINT_SHARED_DIR="${GLINT_SHARED_DIR}")
  # Tests that run the glint program must never run a stale one.
  add_dependencies(${module}_test glint)
  add_test(NAME ${module} COMMAND ${module}_test WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(${module} PROPERTIES TIMEOUT 900)
endfunction()

# Tests that compare against llvmpipe or softpipe by name need OSMesa.
set(GLINT_OSMESA_TESTS bench browser crosscheck diff_modes first_divergence float_semantics frame_diff reference show view)
file(GLOB test_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*_test.cpp)
foreach(test_file ${test_files})
  get_filename_component(test_name ${test_file} NAME_WE)
  string(REGEX REPLACE "_test$" "" module ${test_name})
  if(NOT GLINT_WITH_OSMESA AND module IN_LIST GLINT_OSMESA_TESTS)
    continue()
  endif()
  glint_add_test(${module})
endforeach()
# A walk of a kept parse that wrote into the pool of a shader glslang has
# freed would still pass as a plain test; memcheck sees it.
# (A grading package's build has no tests.)
if(TARGET lowering_test)
  find_program(GLINT_VALGRIND valgrind REQUIRED)
  add_test(NAME lowering_memcheck COMMAND ${GLINT_VALGRIND} --error-exitcode=9 --quiet
           $<TARGET_FILE:lowering_test> --gtest_filter=SharedParse.*)
  set_tests_properties(lowering_memcheck PROPERTIES TIMEOUT 300)
endif()
# glint view in headless Chromium; scripts/setup-browser.sh installs Chromium and playwright-core.
if(GLINT_WITH_OSMESA)
  add_test(NAME view_browser COMMAND node ${CMAKE_SOURCE_DIR}/tests/browser/view_page.mjs
           ${CMAKE_BINARY_DIR}/glint ${CMAKE_SOURCE_DIR} WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  # Alone, so that its latencies are the page's and not the other tests'.
  set_tests_properties(view_browser PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
endif()
# glint dap driven by @vscode/debugadapter-testsupport, VS Code's own DAP client; scripts/setup-browser.sh
# installs it from tests/dap/package-lock.json.
add_test(NAME dap_client COMMAND node ${CMAKE_SOURCE_DIR}/tests/dap/dap_session.mjs
         ${CMAKE_BINARY_DIR}/glint ${CMAKE_SOURCE_DIR} WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
set_tests_properties(dap_client PROPERTIES TIMEOUT 300)
# The debugger's test drives glint under a pseudo-terminal (forkpty).
if(TARGET debug_test)
  target_link_libraries(debug_test PRIVATE util)
endif()

# Microbenchmarks of the executor and the rasterizer: a program, not a ctest test.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  file(GLOB microbench_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
  add_executable(glint_microbench ${microbench_sources})
  target_link_libraries(glint_microbench PRIVATE glint_tools benchmark::benchmark_main)
endif()
