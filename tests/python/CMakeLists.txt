# the Python package's tests, with the build's package on the path
add_test(NAME python_bindings COMMAND ${CABLESIM_PYTHON} -m unittest -v test_bindings
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_bindings PROPERTIES LABELS mujoco
                     ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CABLESIM_SOURCE_DIR=${CABLESIM_ROOT}")
add_test(NAME python_lockstep COMMAND ${CABLESIM_PYTHON} -m unittest -v test_lockstep
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_lockstep PROPERTIES LABELS mujoco
                     ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CABLESIM_SOURCE_DIR=${CABLESIM_ROOT}")
