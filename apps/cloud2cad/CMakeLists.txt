add_executable(cloud2cad main.cpp cli_support.cpp info_command.cpp convert_command.cpp
               fit_command.cpp synth_command.cpp models_command.cpp eval_command.cpp
               report_command.cpp
               index_command.cpp search_command.cpp)
target_link_libraries(cloud2cad PRIVATE c2c::io c2c::neigh c2c::fit c2c::segment c2c::brep c2c::export c2c::synth c2c::eval c2c::report c2c::pipeline c2c::retrieve
                      CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
c2c_warnings(cloud2cad)
install(TARGETS cloud2cad RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
