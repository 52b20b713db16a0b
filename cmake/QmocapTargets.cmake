# Helpers shared by every module: warnings, sanitizers and test registration.

function(qmocap_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                                           -Wnon-virtual-dtor -Wno-missing-field-initializers)
  # GCC 12 reports false -Wrestrict positives inside std::string at -O3 (GCC bug 105329).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(QMOCAP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(QMOCAP_ASAN)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# qmocap_library(NAME SOURCES ... DEPS ... [PRIVATE_DEPS ...])
# Creates static library qmocap_<NAME> with alias qmocap::<NAME>.
function(qmocap_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(qmocap_${name} STATIC ${ARG_SOURCES})
  add_library(qmocap::${name} ALIAS qmocap_${name})
  target_compile_features(qmocap_${name} PUBLIC cxx_std_20)
  target_include_directories(qmocap_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(qmocap_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  qmocap_set_warnings(qmocap_${name})
endfunction()

# qmocap_executable(NAME SOURCES ... DEPS ...): a thin command-line tool.
function(qmocap_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_features(${name} PRIVATE cxx_std_20)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  qmocap_set_warnings(${name})
endfunction()

# qmocap_test(MODULE NAME SOURCES ... DEPS ... [LABELS ...])
# Registers every GoogleTest case as "<MODULE>/<Suite>.<Case>" with ctest.
function(qmocap_test module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  set(target ${module}_${name})
  add_executable(${target} ${ARG_SOURCES})
  target_compile_features(${target} PRIVATE cxx_std_20)
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    QMOCAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" QMOCAP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  qmocap_set_warnings(${target})
  set(labels ${module} ${ARG_LABELS})
  # Scratch files go under the build tree, so that two checkouts or builds
  # testing at the same time on one machine never share a folder.
  file(MAKE_DIRECTORY "${PROJECT_BINARY_DIR}/test-tmp")
  gtest_discover_tests(${target} TEST_PREFIX "${module}/"
                       PROPERTIES LABELS "${module}"
                       ENVIRONMENT "TMPDIR=${PROJECT_BINARY_DIR}/test-tmp"
                       DISCOVERY_TIMEOUT 60)
  # gtest_discover_tests (CMake 3.25) flattens a list-valued property, so a
  # second label would become a bogus property name: set the full list from
  # an include file that ctest runs after the discovered tests are defined.
  if(ARG_LABELS)
    set(label_file "${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake")
    file(WRITE "${label_file}"
         "foreach(t IN LISTS ${target}_TESTS)\n"
         "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${labels}\")\n"
         "endforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${label_file}")
  endif()
endfunction()

# qmocap_benchmark(NAME SOURCES ... DEPS ...)
function(qmocap_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_features(${name} PRIVATE cxx_std_20)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  qmocap_set_warnings(${name})
endfunction()
