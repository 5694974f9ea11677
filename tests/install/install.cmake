# cmake -P script: installs the build tree into PREFIX (the fixture the consumer tests share).
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
if(NOT EXISTS ${PREFIX}/bin/anv1)
  message(FATAL_ERROR "the anv1 binary was not installed")
endif()
# The installed CLI runs from its own run path (an OpenCV outside the system's folders included).
execute_process(COMMAND ${PREFIX}/bin/anv1 --version RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "the installed anv1 does not run: ${rc} ${err}")
endif()
