# A task wires a world and a policy together for the evolution loop; one file per task.
# anv1::tasks: the head tasks (centering, tracking, the changed head, the object's motion). They see
# the robot through anv1::HeadRobot (core) and perception through a callback, so they link no robot,
# simulator, LocNet or Box2D.
add_library(anv1_tasks STATIC center_task.cpp reward_names.cpp changed_head.cpp object_motion.cpp track_task.cpp)
add_library(anv1::tasks ALIAS anv1_tasks)
set_target_properties(anv1_tasks PROPERTIES EXPORT_NAME tasks POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_tasks PUBLIC anv1::evolve PRIVATE $<BUILD_INTERFACE:anv1_warnings>)
anv1_install_component(tasks anv1_tasks)

# anv1::flappy_task: the Flappy task, a target of its own because it brings Box2D in (anv1::flappy).
add_library(anv1_flappy_task STATIC flappy_task.cpp)
add_library(anv1::flappy_task ALIAS anv1_flappy_task)
set_target_properties(anv1_flappy_task PROPERTIES EXPORT_NAME flappy_task POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_flappy_task PUBLIC anv1::evolve anv1::flappy PRIVATE $<BUILD_INTERFACE:anv1_warnings>)
anv1_install_component(flappy_task anv1_flappy_task)
