# The trike CLI: a thin client of the public API, one file per subcommand.
add_executable(trike_cli main.c cli.c cmd_info.c cmd_modes.c cmd_tf.c cmd_bode.c cmd_margins.c cmd_limits.c cmd_sweep.c cmd_merge.c cmd_check.c cmd_sim.c cmd_ride.c cmd_export.c)
set_target_properties(trike_cli PROPERTIES OUTPUT_NAME trike)
target_link_libraries(trike_cli PRIVATE trike::trike)
# run from the build tree without installing
set_target_properties(trike_cli PROPERTIES BUILD_RPATH "$<TARGET_FILE_DIR:trike_shared>"
                      INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
