# pyctl: Python controllers: the observation and command conversions, the
# FlightController that calls a Python object (cablesim_pyctl, for the
# Python package and for programs), and the embedded interpreter of the
# cablesim program (cablesim_pyembed). built with CABLESIM_PYTHON_MODULE.
add_library(cablesim_pyctl STATIC convert.cc python_flight.cc)
target_include_directories(cablesim_pyctl PUBLIC ${CABLESIM_ROOT})
target_link_libraries(cablesim_pyctl PUBLIC cablesim_sim cablesim_scenarios pybind11::pybind11)
set_target_properties(cablesim_pyctl PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden)
add_library(cablesim_pyembed STATIC embed.cc)
target_link_libraries(cablesim_pyembed PUBLIC cablesim_pyctl pybind11::embed)
set_target_properties(cablesim_pyembed PROPERTIES CXX_VISIBILITY_PRESET hidden)
