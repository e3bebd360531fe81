# validation: the validation event of [KM07] section 7 (tyre ribbon on a clamped aluminium
# plate), its section 7.4 studies and section 8's full-scale case, on the shells and the contact
# of calib/fe and the cord-reinforced rubber of specimens.
add_library(calib_validation STATIC plate_impact_model.cpp plate_impact.cpp plate_impact_contact.cpp
                                    plate_impact_vtu.cpp plate_impact_report.cpp
                                    plate_impact_study.cpp full_scale.cpp)
target_include_directories(calib_validation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(calib_validation PUBLIC calib_specimens calib_fe calib_io fmt::fmt
                                              nlohmann_json::nlohmann_json)
target_compile_options(calib_validation PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
