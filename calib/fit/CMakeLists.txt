# calib/fit: parameters, residuals and fits. For now the direct (closed-form) curve fits; the
# FE-specimen calibration joins it (issue 4/7).
add_library(calib_fit STATIC curve_fit.cpp)
target_include_directories(calib_fit PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(calib_fit PUBLIC calib_models Ceres::ceres)
