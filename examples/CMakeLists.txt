add_executable(parvis_demo demo.cpp)
target_link_libraries(parvis_demo PRIVATE parvis::parvis parvis::sim parvis_eval nlohmann_json::nlohmann_json
                                          parvis_warnings)
add_executable(parvis_paper_experiments paper_experiments.cpp)
target_link_libraries(parvis_paper_experiments PRIVATE parvis::parvis parvis::sim parvis_eval
                                                       nlohmann_json::nlohmann_json parvis_warnings)
add_executable(parvis_real_data_eval real_data_eval.cpp)
target_link_libraries(parvis_real_data_eval PRIVATE parvis::parvis parvis::sim parvis_eval parvis_warnings)
add_executable(parvis_colour_eval colour_eval.cpp)
target_link_libraries(parvis_colour_eval PRIVATE parvis::parvis parvis_eval parvis_warnings)
add_executable(parvis_tracking_eval tracking_eval.cpp)
target_link_libraries(parvis_tracking_eval PRIVATE parvis::parvis parvis::sim parvis_eval nlohmann_json::nlohmann_json
                                                   parvis_warnings)
add_executable(parvis_lut parvis_lut.cpp)
target_link_libraries(parvis_lut PRIVATE parvis::parvis parvis_eval parvis_warnings)

# The tools a robot team runs on its own data are installed with the library.
if(PARVIS_INSTALL)
  include(GNUInstallDirs)
  install(TARGETS parvis_demo parvis_lut RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
