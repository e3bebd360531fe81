# calib/io: curve CSVs with units, atomic output files, material-card export and read-back.
# Used by calib/fit and calib/cli; depends only on models (docs/design.md dependency direction).
add_library(calib_io STATIC
  csv.cpp
  nominal.cpp
  history.cpp
  atomic_file.cpp
  params.cpp
  text.cpp
  fixed_format.cpp
  inp_number.cpp
  deck_text.cpp
  card_set.cpp
  lsdyna_cards.cpp
  abaqus_cards.cpp
  radioss_cards.cpp
  rubber_cards.cpp
  html.cpp
)
target_include_directories(calib_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(calib_io PUBLIC calib_models nlohmann_json::nlohmann_json fmt::fmt)
