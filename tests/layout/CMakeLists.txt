# the module layout: each node executable holds only its own node, and includes point down the
# tiers (no process folder or DDS kit file includes the tooling)
add_test(NAME layout_node_executables_test
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/node_executables_test.sh
                 $<TARGET_FILE:dcada_sim_server> $<TARGET_FILE:dcada_robot_agent>
                 $<TARGET_FILE:dcada_coordinator>)
add_test(NAME layout_include_tiers_test
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/include_tiers_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layout_node_executables_test layout_include_tiers_test
                     PROPERTIES LABELS unit TIMEOUT 60)
