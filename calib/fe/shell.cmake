# Belytschko-Tsay shells and node-to-surface contact (issue "5/7 Validation"), included from
# calib/fe/CMakeLists.txt after add_library(calib_fe ...).
target_sources(calib_fe PRIVATE ${CMAKE_CURRENT_LIST_DIR}/shell.cpp ${CMAKE_CURRENT_LIST_DIR}/contact.cpp)
