# specimens: the virtual laboratory of [KM07] §3-5 (tension_x/y, compression prism/cylinder,
# drop hammer, gas gun) on the explicit engine, their static-equilibrium path
# (Solver::static_equilibrium, calib/fe/static), and the FE homogeneous block that calib/fit
# checks its loop with.
add_library(calib_specimens STATIC specimen.cpp specimen_build.cpp specimen_simulate.cpp
                                   specimen_measures.cpp static_simulate.cpp quasi_static.cpp
                                   corded_rubber.cpp meshes.cpp curve_text.cpp homogeneous_block.cpp)
target_include_directories(calib_specimens PUBLIC ${PROJECT_SOURCE_DIR})
# fmt after calib_fe: calib/fe/vtu.cpp uses fmt but calib_fe does not link it; a static
# library's dependencies must follow it on the link line.
target_link_libraries(calib_specimens PUBLIC calib_fe_static calib_fe fmt::fmt
                                             nlohmann_json::nlohmann_json)
target_compile_options(calib_specimens PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
