# The `semireg` command: one executable, one file per subcommand (each registers itself).
add_executable(semireg
  semireg/main.cpp
  semireg/command.cpp
  semireg/memory_option.cpp
  semireg/option_cli.hpp
  semireg/output_plan.cpp
  semireg/threads_option.cpp
  semireg/batch_plan.cpp
  semireg/batch_runner.cpp
  semireg/batch_slurm.cpp
  semireg/cmd_info.cpp
  semireg/cmd_levels.cpp
  semireg/cmd_edit.cpp
  semireg/cmd_export.cpp
  semireg/cmd_compare.cpp
  semireg/cmd_convert.cpp
  semireg/cmd_decompose.cpp
  semireg/cmd_batch.cpp
)
target_link_libraries(semireg PRIVATE semireg::multires semireg::domain CLI11::CLI11
                      nlohmann_json::nlohmann_json TBB::tbb)
semireg_warnings(semireg)
set_target_properties(semireg PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS semireg EXPORT semiregTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
