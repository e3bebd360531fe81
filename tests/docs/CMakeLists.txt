# The repository's own documents: every citation of a tracked document and of its sections
# resolves, and nothing names the reference notes outside the repository (citations.sh says how
# a citation is read). Runs on the source tree, a few seconds.
add_test(NAME "docs: every cited document, section and heading exists"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/citations.sh ${PROJECT_SOURCE_DIR})
set_tests_properties("docs: every cited document, section and heading exists" PROPERTIES
                     TIMEOUT 120)
