# tests for benchmarks
find_package(benchmark REQUIRED)

# forward passes of the shared policy and the observation transform
add_executable(dcada_bench_nn nn_bench.cc)
target_link_libraries(dcada_bench_nn PRIVATE benchmark::benchmark dcada::nn)

# the per-sample compute floor of a joint step: 4 x (16-ray cast + MLP 73-256-256-4), single
# and batched over B worlds
add_executable(dcada_bench_floor floor_bench.cc)
target_link_libraries(dcada_bench_floor PRIVATE benchmark::benchmark dcada::nn)

# one joint step of the whole team per environment (sensors, transform, policy, physics)
add_executable(dcada_bench_step step_bench.cc)
target_link_libraries(dcada_bench_step PRIVATE benchmark::benchmark dcada::eval dcada::config)

# hand-written reference controllers: is each world solvable by a memoryless policy?
add_executable(dcada_reference_policies reference_policies.cc)
target_link_libraries(dcada_reference_policies PRIVATE dcada::eval dcada::config)
