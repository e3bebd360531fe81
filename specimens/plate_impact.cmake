# [KM07] section 7 validation model (tyre ribbon on the clamped aluminium plate): needs the
# shells and the contact of calib/fe.
target_sources(calib_specimens PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/plate_impact.cpp)
