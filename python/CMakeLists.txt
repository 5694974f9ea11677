# The Python package's extension modules (nanobind), one per C++ component so that `import anv1` loads
# only what it uses: _evolve (Eigen only), _flappy (Box2D, OpenCV), _locnet (OpenCV DNN), and _head
# (MuJoCo, OSMesa), which anv1.head imports on first use. Built from this project's own targets.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
  OUTPUT_VARIABLE nanobind_ROOT OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE nanobind_found)
if(NOT nanobind_found EQUAL 0)
  message(FATAL_ERROR "ANV1_PYTHON needs nanobind for ${Python_EXECUTABLE} (tools/setup-python.sh installs it)")
endif()
find_package(nanobind CONFIG REQUIRED)

# Where the package lands: the wheel's anv1/ under scikit-build-core, else the interpreter's site-packages.
if(SKBUILD)
  set(ANV1_PYTHON_DIR anv1)
else()
  set(ANV1_PYTHON_DIR ${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages/anv1)
  install(DIRECTORY anv1/ DESTINATION ${ANV1_PYTHON_DIR} COMPONENT python FILES_MATCHING PATTERN "*.py" PATTERN "*.pyi"
    PATTERN "py.typed")
endif()
# The modules are built into <build>/python/anv1, which the stub generator imports from. An empty
# __init__.py makes it a regular package, so an anv1 installed in the interpreter cannot shadow it, and
# importing one module runs none of the package's own Python.
set(ANV1_PYTHON_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR}/anv1)
file(WRITE ${ANV1_PYTHON_BUILD_DIR}/__init__.py "# build-tree staging of anv1's extension modules, for the stub generator\n")

# anv1_python_module(<name> SOURCES ... LIBS ...): anv1.<name>, its stub anv1/<name>.pyi, both installed.
function(anv1_python_module name)
  cmake_parse_arguments(M "" "" "SOURCES;LIBS" ${ARGN})
  # NOMINSIZE: nanobind builds with -Os by default; the strategies' breeding (header code compiled into
  # _evolve) then runs at about half the speed of the CLI's -O3 build.
  nanobind_add_module(${name} NB_DOMAIN anv1 NOMINSIZE ${M_SOURCES})
  target_link_libraries(${name} PRIVATE ${M_LIBS})
  # The anv1 static libraries are not built with hidden visibility: without this every module would
  # export its copy of them, and a module loaded RTLD_GLOBAL would interpose them on the others.
  # Each module exports its PyInit only.
  # A version script, since template instances compiled into a module itself (std::vector of a header's
  # lambda) are default-visible even under -fvisibility=hidden.
  target_link_options(${name} PRIVATE LINKER:--exclude-libs,ALL LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
  target_compile_definitions(${name} PRIVATE ANV1_VERSION_STRING="${PROJECT_VERSION}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ANV1_PYTHON_BUILD_DIR})
  nanobind_add_stub(${name}_stub MODULE anv1.${name} OUTPUT ${ANV1_PYTHON_BUILD_DIR}/${name}.pyi
    PYTHON_PATH ${CMAKE_CURRENT_BINARY_DIR} DEPENDS ${name} ${M_STUB_DEPENDS})
  install(TARGETS ${name} LIBRARY DESTINATION ${ANV1_PYTHON_DIR} COMPONENT python)
  install(FILES ${ANV1_PYTHON_BUILD_DIR}/${name}.pyi DESTINATION ${ANV1_PYTHON_DIR} COMPONENT python)
endfunction()

anv1_python_module(_evolve SOURCES src/evolve_module.cpp src/evolve_shape.cpp src/evolve_operators.cpp
  src/evolve_strategies.cpp LIBS anv1::evolve)
anv1_python_module(_flappy SOURCES src/flappy_module.cpp src/flappy_game_binding.cpp LIBS anv1::flappy_task)
add_dependencies(_flappy_stub _evolve)
anv1_python_module(_locnet SOURCES src/locnet_module.cpp LIBS anv1::locnet)
# _head draws through anv1::head's render processes (anv1-render), so it loads no GL itself.
anv1_python_module(_head SOURCES src/head_module.cpp LIBS anv1::head anv1::tasks)

# LocNet's shipped model and the head scene travel inside the package (anv1/models).
install(FILES ${PROJECT_SOURCE_DIR}/models/locnet.json ${PROJECT_SOURCE_DIR}/models/locnet.onnx
  DESTINATION ${ANV1_PYTHON_DIR}/models COMPONENT python)
