# models: constitutive laws and their closed-form homogeneous responses. Knows nothing of elements.
add_library(calib_models INTERFACE)
target_include_directories(calib_models INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(calib_models INTERFACE Eigen3::Eigen Ceres::ceres)
