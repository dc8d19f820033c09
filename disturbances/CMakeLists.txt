# disturbances: unmodelled dynamics for stress tests (actuator faults, wind,
# sensor noise and delay, skipped NMPC updates), all seeded from the scenario.
set(CABLESIM_DISTURBANCES_SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/random.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/sensing.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/wind.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/actuators.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/computation.cc
    CACHE INTERNAL "disturbances sources (the no-malloc test compiles them with EIGEN_RUNTIME_NO_MALLOC)")
add_library(cablesim_disturbances ${CABLESIM_DISTURBANCES_SOURCES})
target_include_directories(cablesim_disturbances PUBLIC ${CABLESIM_ROOT})
target_link_libraries(cablesim_disturbances PUBLIC cablesim_bridge cablesim_models cablesim_scenarios cablesim_common
                      cablesim_mujoco Eigen3::Eigen)
