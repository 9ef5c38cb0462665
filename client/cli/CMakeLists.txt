# The `symbolizer` command-line client (output: <build>/client/symbolizer).
add_library(sym_cli_flags flags.cc)
target_link_libraries(sym_cli_flags PUBLIC sym_server_common sym_search absl::flags
  absl::flags_reflection absl::time absl::strings)

set(cli_srcs main.cc plan_command.cc plan_picture.cc progress.cc list_commands.cc)
set(cli_defs "")
# Commands other issues add: client/cli/<name>_command.cc with int Run<Name>Command(argc, argv).
foreach(cmd render ground)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${cmd}_command.cc)
    list(APPEND cli_srcs ${cmd}_command.cc)
    string(TOUPPER ${cmd} upper)
    list(APPEND cli_defs HAVE_${upper}_COMMAND=1)
  endif()
endforeach()
add_executable(symbolizer_cli ${cli_srcs})
set_target_properties(symbolizer_cli PROPERTIES OUTPUT_NAME symbolizer
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/client)
target_compile_definitions(symbolizer_cli PRIVATE ${cli_defs})
target_link_libraries(symbolizer_cli PRIVATE sym_cli_flags sym_embedded sym_grounder_flags
  sym_client sym_render nlohmann_json::nlohmann_json absl::str_format)
# Extra libraries the optional commands need (they append to this list in their own .cmake).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/commands.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/commands.cmake)
endif()
