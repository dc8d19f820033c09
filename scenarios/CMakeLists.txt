# scenarios: the YAML format of a run (plain structs, their one description,
# the strict loader, the writer, the key tables of the docs). depends on
# yaml-cpp and common only.
add_library(cablesim_scenarios read.cc read_reference.cc read_checks.cc write.cc docs.cc statics.cc video_spec.cc yaml_reader.cc)
target_include_directories(cablesim_scenarios PUBLIC ${CABLESIM_ROOT})
target_link_libraries(cablesim_scenarios PUBLIC yaml-cpp cablesim_common)
