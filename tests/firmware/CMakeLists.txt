# The process-level tests run the built binaries.
if(TARGET firmware_gliderd_cli_test)
  add_dependencies(firmware_gliderd_cli_test gliderd glider-replay glider-command)
endif()
