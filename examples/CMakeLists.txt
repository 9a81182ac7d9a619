add_executable(parvis_demo demo.cpp)
target_link_libraries(parvis_demo PRIVATE parvis::parvis parvis_warnings)
