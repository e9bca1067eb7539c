# The `coray` program's choices: the EXR is half unless a value exceeds half's range.
# (Builds without the program, CORAY_BUILD_CLI=OFF as the TSan preset has it, skip them.)
if(NOT TARGET coray_cli)
  return()
endif()
foreach(case bright:float dim:half)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 name)
  list(GET parts 1 type)
  add_test(NAME cli_exr_${name}_is_${type}
    COMMAND ${CMAKE_COMMAND} -DCORAY=$<TARGET_FILE:coray_cli> -DSCENE=${CMAKE_CURRENT_SOURCE_DIR}/${name}_emitter.json
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name}.exr -DEXPECT=${type}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/exr_channel_type.cmake)
  set_tests_properties(cli_exr_${name}_is_${type} PROPERTIES LABELS "native;cli")
endforeach()
