## Benchmark programs: each prints CSV on standard output. The scripts beside
## them run a program, keep the CSV and plot it (PNG); see README.md.
foreach(_name hertz_impact_convergence dem_throughput schaefer_turek_2d1
              flow_operator_throughput obstacle_exchange obstacle_iterations)
  add_executable(${_name} ${_name}.cc)
  target_link_libraries(${_name} meltdem)
  target_compile_definitions(${_name} PRIVATE MELTDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  DEAL_II_SETUP_TARGET(${_name})
endforeach()

