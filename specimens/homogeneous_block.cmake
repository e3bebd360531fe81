# FE homogeneous block (calib/fit's check of the FE loop against the direct fits); included
# from specimens/CMakeLists.txt.
target_sources(calib_specimens PRIVATE ${CMAKE_CURRENT_LIST_DIR}/homogeneous_block.cpp)
