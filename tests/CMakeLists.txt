# cablesim_test(name SOURCES a.cc b.cc LIBS lib1 lib2 [LABELS slow])
function(cablesim_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CABLESIM_ROOT})
  target_compile_definitions(${name} PRIVATE CABLESIM_SOURCE_DIR="${CABLESIM_ROOT}")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()
include(GoogleTest)

# cablesim_cli_test(name EXIT code REGEX regex COMMAND "shell command"): the
# command's output (stdout and stderr) must match regex and its exit status be
# code (ctest ignores the exit status of a test with PASS_REGULAR_EXPRESSION,
# so the status is printed after the output and matched too, whole: exit=1
# does not match a status of 130)
function(cablesim_cli_test name)
  cmake_parse_arguments(T "" "EXIT;REGEX;COMMAND" "" ${ARGN})
  add_test(NAME ${name} COMMAND sh -c "${T_COMMAND} 2>&1; echo \"exit=$? (end)\"")
  set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${T_REGEX}.*exit=${T_EXIT} \\(end\\)")
endfunction()

set(test_dirs common platform scenarios models controller bridge disturbances sim render campaign app report slurm tools)
if(CABLESIM_PYTHON_MODULE)
  list(APPEND test_dirs python)
endif()
foreach(dir ${test_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# the results tables of README.md and docs/speed.md are what tools/results_tables.py
# generates from results/ (exit 1 and the difference when a table is stale)
add_test(NAME docs_results_tables COMMAND ${CABLESIM_PYTHON} ${CABLESIM_ROOT}/tools/results_tables.py --check)
