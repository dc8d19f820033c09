# the dependency direction of docs/architecture.md, and the check itself
add_test(NAME architecture_layers COMMAND ${CABLESIM_PYTHON} ${CABLESIM_ROOT}/tools/check_layers.py)
add_test(NAME architecture_layers_check_catches COMMAND ${CABLESIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_check_layers.py)
