# Checks the consumer projects share (include()d from their CMakeLists.txt).

# Fails unless each package is unfindable: the test hides it with CMAKE_DISABLE_FIND_PACKAGE_<Pkg>, so
# that a component which needs it cannot load.
function(anv1_expect_unfindable)
  foreach(pkg IN LISTS ARGN)
    find_package(${pkg} QUIET)
    if(${pkg}_FOUND)
      message(FATAL_ERROR "${pkg} was found: this test must run with CMAKE_DISABLE_FIND_PACKAGE_${pkg}=ON")
    endif()
  endforeach()
endfunction()

# Fails if any of the targets after `what` (the find_package call, for the message) is defined: the
# components asked for loaded more than they need.
function(anv1_expect_no_targets what)
  foreach(t IN LISTS ARGN)
    if(TARGET ${t})
      message(FATAL_ERROR "${what} defined ${t}")
    endif()
  endforeach()
endfunction()
