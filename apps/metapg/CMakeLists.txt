add_executable(metapg main.cc env_command.cc graph_command.cc)
target_include_directories(metapg PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(metapg PRIVATE metapg_core metapg_env CLI11::CLI11)
