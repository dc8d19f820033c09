# python: the cablesim module for Python (pybind11): load_scenario with the
# command line's errors, run returning the summary, campaign through the
# cablesim program. built when pybind11 is found (CABLESIM_PYTHON_MODULE).
# NO_EXTRAS: no link-time optimisation of the thin wrapper (gcc would warn
# about its serial LTRANS jobs)
pybind11_add_module(cablesim_python NO_EXTRAS module.cc)
set_target_properties(cablesim_python PROPERTIES OUTPUT_NAME _cablesim
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cablesim)
target_include_directories(cablesim_python PRIVATE ${CABLESIM_ROOT})
target_link_libraries(cablesim_python PRIVATE cablesim_pyctl cablesim_sim cablesim_scenarios)
# the package: its Python part, and where the cablesim program is
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/__init__.py ${CMAKE_CURRENT_BINARY_DIR}/cablesim/__init__.py COPYONLY)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/cablesim/_paths.py
     CONTENT "cablesim_program = '$<TARGET_FILE:cablesim>'\n")
