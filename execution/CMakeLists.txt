# The execution level: the control law (C++17/Eigen behind
# execution/include/firas/control.h), the process logic (C11) and the process.
add_library(firas_control STATIC control.cpp control_field.cpp control_step.cpp
  control_attitude.cpp)
target_include_directories(firas_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(firas_control PUBLIC firas_model PRIVATE Eigen3::Eigen)
set_target_properties(firas_control PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Bus-free logic of the process (message checks, task, status), shared with
# the tests.
# An EXEC_TASK as the law's task (public: task_control.h), for execution
# and the benchmark's replay.
add_library(firas_task_control STATIC task_control.c)
target_link_libraries(firas_task_control PUBLIC firas_control firas_lcmtypes)

add_library(firas_exec STATIC exec.c)
target_include_directories(firas_exec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(firas_exec PROPERTIES FIRAS_PRIVATE_TO execution)
target_link_libraries(firas_exec PUBLIC firas_task_control)

# The thread that sets tasks up off the tick (shared with the tests).
find_package(Threads REQUIRED)
add_library(firas_task_worker STATIC task_worker.c)
target_include_directories(firas_task_worker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(firas_task_worker PROPERTIES FIRAS_PRIVATE_TO execution)
target_link_libraries(firas_task_worker PUBLIC firas_exec Threads::Threads)

add_executable(firas-execution main.c exec_bus.c)
target_link_libraries(firas-execution PRIVATE firas_task_worker firas_exec firas_proc)
install(TARGETS firas-execution RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
