# The process-level tests run the built binaries.
if(TARGET firmware_gliderd_cli_test)
  add_dependencies(firmware_gliderd_cli_test gliderd glider-replay glider-command)
endif()
if(TARGET firmware_external_plant_test)
  add_dependencies(firmware_external_plant_test gliderd glider-plant)
endif()
