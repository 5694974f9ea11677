# cmake -P script: configures the project SOURCE_DIR in a fresh CBUILD (a cache from an earlier run
# would hide a changed default), handing on ANV1_SOURCE_DIR and CASE where given. Configure only:
# the project's own checks are the test.
file(REMOVE_RECURSE ${CBUILD})
set(extra "")
foreach(v ANV1_SOURCE_DIR CASE)
  if(DEFINED ${v})
    list(APPEND extra -D${v}=${${v}})
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${CBUILD} -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
  ${extra} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configuring ${SOURCE_DIR} failed: ${rc}")
endif()
