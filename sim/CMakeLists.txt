# sim: the simulated world (stepping, warnings), the run loop and its logs.
add_library(cablesim_sim adapters.cc physics.cc tracking_figures.cc runner.cc run_loop.cc run_summary.cc run_observers.cc
            csv_observers.cc csv_log.cc compute_timing.cc output_file.cc run_folder.cc json.cc reference.cc horizon_reference.cc closed_loop.cc run_metrics.cc
            flight_controller.cc nmpc_flight.cc geometric_flight.cc stepper.cc)
target_include_directories(cablesim_sim PUBLIC ${CABLESIM_ROOT})
target_link_libraries(cablesim_sim PUBLIC cablesim_bridge cablesim_disturbances cablesim_nmpc cablesim_controller cablesim_models cablesim_platform cablesim_scenarios cablesim_mujoco Eigen3::Eigen)
