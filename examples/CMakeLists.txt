add_executable(parvis_demo demo.cpp)
target_link_libraries(parvis_demo PRIVATE parvis::parvis nlohmann_json::nlohmann_json parvis_warnings)
