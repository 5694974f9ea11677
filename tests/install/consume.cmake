# cmake -P script: configures the consumer project SOURCE_DIR against the installed PREFIX, builds it
# in CBUILD and runs its `consumer` binary. HIDE_PACKAGES (comma-separated) are made unfindable with
# CMAKE_DISABLE_FIND_PACKAGE_<Pkg>, as if they were not installed. SANITIZE: the package was built with
# ANV1_SANITIZE.
file(REMOVE_RECURSE ${CBUILD})
set(hide "")
if(HIDE_PACKAGES)
  string(REPLACE "," ";" pkgs "${HIDE_PACKAGES}")
  foreach(p IN LISTS pkgs)
    list(APPEND hide -DCMAKE_DISABLE_FIND_PACKAGE_${p}=ON)
  endforeach()
endif()
# A sanitizer build installs instrumented static libraries: a consumer that links them needs the
# sanitizers' runtimes too, as any project linking such a build would.
set(sanitize "")
if(SANITIZE)
  set(sanitize -DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined)
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${CBUILD} -G ${GENERATOR}
  -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_BUILD_TYPE=Release ${hide} ${sanitize} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "consumer configure failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${CBUILD} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "consumer build failed: ${rc}")
endif()
execute_process(COMMAND ${CBUILD}/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "${out}")
if(rc)
  message(FATAL_ERROR "consumer run failed: ${rc}")
endif()
