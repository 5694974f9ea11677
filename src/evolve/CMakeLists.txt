# anv1::evolve, the evolution core: anv1::core and Eigen, nothing else. Header-only but for the batched
# forward passes (batched_mlp.cpp) and their lane kernels, whose AVX2 versions are compiled apart.
add_library(anv1_evolve STATIC batched_mlp.cpp lane_kernels.cpp)
add_library(anv1::evolve ALIAS anv1_evolve)
set_target_properties(anv1_evolve PROPERTIES EXPORT_NAME evolve POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_evolve PUBLIC anv1::core Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:anv1_warnings>)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # AVX2 without FMA (a multiply-add stays two roundings, as on baseline x86-64), at -O3 whatever the
  # build type: optimised, the object inlines all of Eigen it uses and so shares no inline function with
  # other objects at link time (tests/evolve checks the object's symbols).
  add_library(anv1_evolve_avx2 OBJECT lane_kernels_avx2.cpp)
  set_target_properties(anv1_evolve_avx2 PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(anv1_evolve_avx2 PRIVATE anv1::core Eigen3::Eigen $<BUILD_INTERFACE:anv1_warnings>)
  target_compile_options(anv1_evolve_avx2 PRIVATE -mavx2 -mno-fma -O3)
  target_sources(anv1_evolve PRIVATE $<TARGET_OBJECTS:anv1_evolve_avx2>)
  target_compile_definitions(anv1_evolve PRIVATE ANV1_HAVE_AVX2_KERNELS=1)
endif()
anv1_install_component(evolve anv1_evolve)
