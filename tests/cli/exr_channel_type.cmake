# cmake -DCORAY=... -DSCENE=... -DOUT=... -DEXPECT=half|float -P exr_channel_type.cmake
# Renders SCENE with `coray render` and checks the EXR's channel type: the chlist entry
# of channel "A" is the name, a NUL and the pixel type as a little-endian int32
# (1 half, 2 float).
execute_process(COMMAND ${CORAY} render ${SCENE} -o ${OUT} --quiet RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "coray render ${SCENE} failed (${rc})")
endif()
file(READ ${OUT} header LIMIT 512 HEX)
if(EXPECT STREQUAL "float")
  set(want "410002000000")
else()
  set(want "410001000000")
endif()
string(FIND "${header}" "${want}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${OUT}: channel A is not ${EXPECT} (header ${header})")
endif()
