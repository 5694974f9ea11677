# anv1::tasks: a task wires a world and a policy together for the evolution loop; one file per task.
# The centering task sees its robot through anv1::HeadRobot (core) and its perception through a
# callback, so it links no robot, simulator or LocNet.
add_library(anv1_tasks STATIC flappy_task.cpp center_task.cpp changed_head.cpp object_motion.cpp track_task.cpp)
add_library(anv1::tasks ALIAS anv1_tasks)
set_target_properties(anv1_tasks PROPERTIES EXPORT_NAME tasks POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_tasks PUBLIC anv1::evolve anv1::flappy PRIVATE $<BUILD_INTERFACE:anv1_warnings>)
anv1_install_component(tasks anv1_tasks)
