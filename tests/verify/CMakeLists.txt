# The verification matrix (verify_matrix.cpp, docs/verification-matrix.md): every quasi-static
# specimen x friction x cords x loading x solver against the closed form or CalculiX. The whole
# matrix is LABEL verify (scripts/calib-run verify, one ctest test per specimen); the subset that
# touches every specimen and both frictions at fast loading is in the default suite.
add_executable(verify_matrix verify_matrix.cpp)
target_link_libraries(verify_matrix PRIVATE calib_decks)
foreach(specimen tension_x tension_y compression_prism compression_cylinder)
  add_test(NAME verify:matrix:${specimen}
           COMMAND verify_matrix --specimen ${specimen} --out ${CMAKE_CURRENT_BINARY_DIR}/${specimen}.md)
  set_tests_properties(verify:matrix:${specimen} PROPERTIES LABELS "verify;calculix")
  add_test(NAME verify:default:${specimen} COMMAND verify_matrix --subset default --specimen ${specimen})
  # COST: ctest -j starts the costliest tests first; these run 15-40 s each, among the suite's
  # longest, and a fresh build tree has no timings of its own to schedule by.
  set_tests_properties(verify:default:${specimen} PROPERTIES LABELS "calculix;long" COST 40)
endforeach()
