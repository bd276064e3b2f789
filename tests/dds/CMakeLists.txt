# the distributed runtime with real processes over real Cyclone DDS participants (loopback,
# each run in its own domain)
dcada_add_test(dds_wire_test LABEL unit SOURCES wire_test.cc LIBS dcada::dds)
dcada_add_test(dds_domain_config_test LABEL unit SOURCES domain_config_test.cc
               LIBS dcada::dds dcada::config)
dcada_add_test(dds_distributed_test LABEL integration TIMEOUT 600 SOURCES distributed_test.cc
               LIBS dcada::dds dcada::launch dcada::config nlohmann_json::nlohmann_json)
add_dependencies(dds_distributed_test dcada dcada_sim_server dcada_robot_agent dcada_coordinator)
dcada_add_test(dds_node_runner_test LABEL unit SOURCES node_runner_test.cc LIBS dcada::dds)
dcada_add_test(dds_stop_test LABEL integration TIMEOUT 300 SOURCES stop_test.cc
               LIBS dcada::dds dcada::launch dcada::config nlohmann_json::nlohmann_json)
add_dependencies(dds_stop_test dcada dcada_sim_server dcada_robot_agent dcada_coordinator)
# hung processes: SIGSTOP of a robot (back in time) and of the simulator (beyond the hang timeout)
dcada_add_test(dds_fault_test LABEL fault TIMEOUT 300 SOURCES fault_test.cc
               LIBS dcada::launch nlohmann_json::nlohmann_json)
add_dependencies(dds_fault_test dcada dcada_sim_server dcada_robot_agent dcada_coordinator)
# dead processes: kill -9 of each process (restarted from a checkpoint) and of the launcher
# (--resume); every run ends identical to the undisturbed one
dcada_add_test(dds_restart_test LABEL fault TIMEOUT 600 SOURCES restart_test.cc
               LIBS dcada::launch nlohmann_json::nlohmann_json)
add_dependencies(dds_restart_test dcada dcada_sim_server dcada_robot_agent dcada_coordinator)
# 20 % loss on a best-effort world channel with resends: identical to the loss-free run
dcada_add_test(dds_loss_test LABEL fault TIMEOUT 300 SOURCES loss_test.cc
               LIBS dcada::launch nlohmann_json::nlohmann_json)
add_dependencies(dds_loss_test dcada dcada_sim_server dcada_robot_agent dcada_coordinator)
# a run split by a launch plan across two launchers on loopback; a host whose experiment
# differs is refused by name
dcada_add_test(dds_plan_test LABEL integration TIMEOUT 300 SOURCES plan_test.cc
               LIBS dcada::launch nlohmann_json::nlohmann_json)
add_dependencies(dds_plan_test dcada dcada_sim_server dcada_robot_agent dcada_coordinator)
# the same split across network namespaces joined by veth pairs with a 1500-byte MTU
# (deploy/netns_testbed.sh; needs root: skipped with a message otherwise), compared with the
# loopback run: two namespaces with multicast, and five (one per robot) with unicast peers
foreach(variant "two;on" "five;off")
  list(GET variant 0 layout)
  list(GET variant 1 multicast)
  add_test(NAME multihost_netns_${layout}_multicast_${multicast}
           COMMAND "${PROJECT_SOURCE_DIR}/deploy/netns_testbed.sh" --layout ${layout}
                   --multicast ${multicast} --budget 3000)
  set_tests_properties(multihost_netns_${layout}_multicast_${multicast} PROPERTIES
    LABELS multihost SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "DCADA_BUILD_DIR=${PROJECT_BINARY_DIR}")
endforeach()
# per-topic QoS overrides, their DDS events (a missed deadline, an incompatible reader) in the
# proc files and summary.json, and dcada top during and after the run
dcada_add_test(dds_qos_test LABEL integration TIMEOUT 300 SOURCES qos_test.cc
               LIBS dcada::dds dcada::launch dcada::config nlohmann_json::nlohmann_json)
add_dependencies(dds_qos_test dcada dcada_sim_server dcada_robot_agent dcada_coordinator)
