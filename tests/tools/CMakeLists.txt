# the dependency direction of docs/architecture.md, and the check itself
add_test(NAME architecture_layers COMMAND ${CABLESIM_PYTHON} ${CABLESIM_ROOT}/tools/check_layers.py)
add_test(NAME architecture_layers_check_catches COMMAND ${CABLESIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_check_layers.py)
# no source file over 800 lines, no function over 80 (docs/architecture.md names the exceptions)
add_test(NAME source_sizes COMMAND ${CABLESIM_PYTHON} ${CABLESIM_ROOT}/tools/check_sizes.py)
