# the distributed runtime with real processes over real Cyclone DDS participants (loopback,
# each run in its own domain)
dcada_add_test(dds_wire_test LABEL unit SOURCES wire_test.cc LIBS dcada::dds)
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
# per-topic QoS overrides, their DDS events (a missed deadline, an incompatible reader) in the
# proc files and summary.json, and dcada top during and after the run
dcada_add_test(dds_qos_test LABEL integration TIMEOUT 300 SOURCES qos_test.cc
               LIBS dcada::dds dcada::launch dcada::config nlohmann_json::nlohmann_json)
add_dependencies(dds_qos_test dcada dcada_sim_server dcada_robot_agent dcada_coordinator)
