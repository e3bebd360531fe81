# specimens: the virtual laboratory of [KM07] §3-5 (tension_x/y, compression prism/cylinder,
# drop hammer, gas gun) on the explicit engine; sources listed explicitly. The parts in .cmake
# files (calculix.cmake: the CalculiX cross-check; homogeneous_block.cmake: calib/fit's FE block)
# are included when present.
add_library(calib_specimens STATIC specimen.cpp meshes.cpp synthetic.cpp curve_text.cpp)
target_include_directories(calib_specimens PUBLIC ${PROJECT_SOURCE_DIR})
if(TARGET calib_fe_static)
  target_link_libraries(calib_specimens PUBLIC calib_fe_static)
  target_compile_definitions(calib_specimens PUBLIC CALIB_HAVE_FE_STATIC=1)
  target_sources(calib_specimens PRIVATE static_simulate.cpp)  # Solver::static_equilibrium
endif()
# fmt after calib_fe: calib/fe/vtu.cpp uses fmt but calib_fe does not link it; a static
# library's dependencies must follow it on the link line.
target_link_libraries(calib_specimens PUBLIC calib_fe fmt::fmt nlohmann_json::nlohmann_json)
target_compile_options(calib_specimens PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)

foreach(part calculix homogeneous_block plate_impact decks)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
  endif()
endforeach()
