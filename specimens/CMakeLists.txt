# specimens: the virtual laboratory of [KM07] §3-5 (tension_x/y, compression prism/cylinder,
# drop hammer, gas gun) on the explicit engine; sources listed explicitly. specimens/calculix.*
# (the CalculiX cross-check) is another room's and is added when present.
set(CALIB_SPECIMEN_SOURCES specimen.cpp meshes.cpp synthetic.cpp curve_text.cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/calculix.cpp)
  list(APPEND CALIB_SPECIMEN_SOURCES calculix.cpp)
endif()
add_library(calib_specimens STATIC ${CALIB_SPECIMEN_SOURCES})
target_include_directories(calib_specimens PUBLIC ${PROJECT_SOURCE_DIR})
if(TARGET calib_fe_static)
  target_link_libraries(calib_specimens PUBLIC calib_fe_static)
  target_compile_definitions(calib_specimens PUBLIC CALIB_HAVE_FE_STATIC=1)
endif()
# fmt after calib_fe: calib/fe/vtu.cpp uses fmt but calib_fe does not link it (reported to the
# fe-core room); a static library's dependencies must follow it on the link line.
target_link_libraries(calib_specimens PUBLIC calib_fe fmt::fmt nlohmann_json::nlohmann_json)
target_compile_options(calib_specimens PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
