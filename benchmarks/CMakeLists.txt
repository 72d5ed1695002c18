## Benchmark programs: each prints CSV on standard output. The scripts beside
## them run a program, keep the CSV and plot it (PNG); see README.md.
foreach(_name hertz_impact_convergence)
  add_executable(${_name} ${_name}.cc)
  target_link_libraries(${_name} meltdem)
  DEAL_II_SETUP_TARGET(${_name})
endforeach()
