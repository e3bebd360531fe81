# specimens: the virtual laboratory of [KM07] §3-5 (tension_x/y, compression prism/cylinder,
# drop hammer, gas gun) on the explicit engine; sources listed explicitly. specimens/calculix.*
# (the CalculiX cross-check) is another room's and is added when present.
set(CALIB_SPECIMEN_SOURCES specimen.cpp meshes.cpp synthetic.cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/calculix.cpp)
  list(APPEND CALIB_SPECIMEN_SOURCES calculix.cpp)
endif()
add_library(calib_specimens STATIC ${CALIB_SPECIMEN_SOURCES})
target_include_directories(calib_specimens PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(calib_specimens PUBLIC calib_fe)
if(TARGET calib_fe_static)
  target_link_libraries(calib_specimens PUBLIC calib_fe_static)
  target_compile_definitions(calib_specimens PUBLIC CALIB_HAVE_FE_STATIC=1)
endif()
target_compile_options(calib_specimens PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
