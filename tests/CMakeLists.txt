## MeltDEM test suite: Catch2 unit tests (tests/unit) and output-diff tests
## (tests/<group>/<name>[.mpirun=N].output beside a .cc or .prm), see
## cmake/MeltDEMTests.cmake.
find_package(Catch2 REQUIRED)
include(Catch)

file(GLOB MELTDEM_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cc)
add_executable(meltdem_unit_tests ${MELTDEM_UNIT_TEST_SOURCES})
target_link_libraries(meltdem_unit_tests meltdem Catch2::Catch2)
DEAL_II_SETUP_TARGET(meltdem_unit_tests)
catch_discover_tests(meltdem_unit_tests)

include(${CMAKE_SOURCE_DIR}/cmake/MeltDEMTests.cmake)
foreach(_group dem input flow level_set coupling)
  meltdem_pickup_tests(${CMAKE_CURRENT_SOURCE_DIR}/${_group} ${_group})
endforeach()

add_test(NAME app/print_parameters
  COMMAND ${CMAKE_COMMAND} -DMELTDEM=$<TARGET_FILE:meltdem_app>
          -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/app/print_parameters
          -P ${CMAKE_CURRENT_SOURCE_DIR}/print_parameters.cmake)
set_tests_properties(app/print_parameters PROPERTIES
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

add_test(NAME input/include_cycles
  COMMAND ${CMAKE_COMMAND} -DMELTDEM=$<TARGET_FILE:meltdem_app>
          -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/input/include_cycles
          -P ${CMAKE_CURRENT_SOURCE_DIR}/include_cycles.cmake)
set_tests_properties(input/include_cycles PROPERTIES
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

foreach(_nproc 1 2)
  set(_name app/restart)
  if(_nproc GREATER 1)
    set(_name app/restart.mpirun=${_nproc})
  endif()
  add_test(NAME ${_name}
    COMMAND ${CMAKE_COMMAND} -DMELTDEM=$<TARGET_FILE:meltdem_app>
            -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/app
            -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/${_name}
            -DNUMDIFF=${NUMDIFF_EXECUTABLE}
            -DMPIEXEC=${DEAL_II_MPIEXEC} -DNPROC=${_nproc}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/restart.cmake)
  set_tests_properties(${_name} PROPERTIES
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
    PROCESSORS ${_nproc})
endforeach()

# checkpoint and restart of the scenes on a mesh, bit for bit
foreach(_case "flow_restart;flow;forces.csv,statistics.csv;degree"
              "level_set_restart;level set;statistics.csv;degree"
              "two_phase_restart;two phase;statistics.csv;level_set_degree"
              "coupled_restart;coupled;coupling.csv,statistics.csv,history.csv;degree"
              "coupled_wall_restart;coupled;coupling.csv,statistics.csv,history.csv;degree"
              "coupled_adaptive_restart;coupled;coupling.csv,statistics.csv,history.csv;degree"
              "coupled_two_phase_restart;coupled;coupling.csv,statistics.csv,history.csv;level_set_degree")
  list(GET _case 0 _prm)
  list(GET _case 1 _kind)
  list(GET _case 2 _files)
  list(GET _case 3 _degree_key)
  foreach(_nproc 1 2)
    set(_name app/${_prm})
    if(_nproc GREATER 1)
      set(_name app/${_prm}.mpirun=${_nproc})
    endif()
    add_test(NAME ${_name}
      COMMAND ${CMAKE_COMMAND} -DMELTDEM=$<TARGET_FILE:meltdem_app>
              -DPRM=${CMAKE_CURRENT_SOURCE_DIR}/app/${_prm}.prm
              -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/${_name}
              -DNUMDIFF=${NUMDIFF_EXECUTABLE}
              -DMPIEXEC=${DEAL_II_MPIEXEC} -DNPROC=${_nproc}
              "-DFILES=${_files}" "-DKIND=${_kind}" -DDEGREE_KEY=${_degree_key}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/mesh_restart.cmake)
    set_tests_properties(${_name} PROPERTIES
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
      PROCESSORS ${_nproc} TIMEOUT 600)
  endforeach()
endforeach()

# Tests that a Python script (tests/NAME.py) runs through the application
# on a parameter file and checks against physics: TEST the ctest name, PRM
# the parameter file; with NPROC > 1 the script launches the application on
# that many ranks (name TEST.mpirun=NPROC).
find_program(MELTDEM_PYTHON3 python3 REQUIRED)
function(meltdem_script_test _test _script _prm _nproc)
  set(_name ${_test})
  set(_launcher)
  if(_nproc GREATER 1)
    set(_name ${_test}.mpirun=${_nproc})
    set(_launcher ${DEAL_II_MPIEXEC} ${_nproc})
  endif()
  add_test(NAME ${_name}
    COMMAND ${MELTDEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/${_script}.py
            $<TARGET_FILE:meltdem_app> ${_prm}
            ${CMAKE_CURRENT_BINARY_DIR}/${_name} ${_launcher})
  if(_nproc GREATER 1)
    set_tests_properties(${_name} PROPERTIES
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
      PROCESSORS ${_nproc})
  endif()
endfunction()

# density ratios 1.001 and 1.01: a coupled fall that scales with
# rho_s - rho_f
meltdem_script_test(coupling/density_ratio_scaling density_ratio_scaling
  ${CMAKE_CURRENT_SOURCE_DIR}/app/density_ratio_scaling.prm 1)
# the momentum of the whole coupled system (fluid, particle, the fluid
# inside it) conserved in a periodic box
meltdem_script_test(coupling/momentum_balance momentum_balance
  ${CMAKE_CURRENT_SOURCE_DIR}/app/momentum_balance_2d.prm 1)
# no force spike from an unresolved gap at the start of a coupled run
meltdem_script_test(coupling/unresolved_gap_start unresolved_gap_start
  ${CMAKE_CURRENT_SOURCE_DIR}/app/coupled_restart.prm 1)
# the DEM's walls are solids of the flow: two sliding walls drive a shear
# flow that turns a disk at half its rate, on 1 and 2 ranks
foreach(_nproc 1 2)
  meltdem_script_test(coupling/wall_driven_shear wall_driven_shear
    ${CMAKE_CURRENT_SOURCE_DIR}/app/wall_driven_shear_2d.prm ${_nproc})
endforeach()
# a disk between a liquid and a gas (two phases) floats where Archimedes
# says, and at rest on the interface gets its weight back
foreach(_nproc 1 2)
  meltdem_script_test(coupling/floating_disk floating_disk
    ${CMAKE_CURRENT_SOURCE_DIR}/app/floating_disk_2d.prm ${_nproc})
endforeach()
# the same across periodic faces
meltdem_script_test(coupling/floating_disk_periodic floating_disk
  ${CMAKE_CURRENT_SOURCE_DIR}/app/floating_disk_periodic_2d.prm 2)
# gap relief: disks whose gaps are far below a cell land on the floor and
# rest there, the same on 1 and 2 ranks
foreach(_nproc 1 2)
  meltdem_script_test(coupling/gap_relief gap_relief
    ${CMAKE_CURRENT_SOURCE_DIR}/app/gap_relief_2d.prm ${_nproc})
endforeach()
# a disk spanning a periodic face is its own translate, on a uniform and on
# an adaptive mesh, and a sphere spanning two periodic directions, on 1 and
# 2 ranks
foreach(_nproc 1 2)
  meltdem_script_test(coupling/periodic_translation periodic_translation
    ${CMAKE_CURRENT_SOURCE_DIR}/app/periodic_disk_2d.prm ${_nproc})
  meltdem_script_test(coupling/periodic_translation_3d periodic_translation
    ${CMAKE_CURRENT_SOURCE_DIR}/app/periodic_sphere_3d.prm ${_nproc})
endforeach()
# a periodic sphere array does not depend on where its sphere sits, also
# across the periodic faces
meltdem_script_test(flow/sphere_array_translation sphere_array_translation
  ${CMAKE_SOURCE_DIR}/parameter_files/flow_sphere_array.prm 1)

# the spreading rig's generator: wall kinematics against the study's
# sequence (integrated from the written motion segments), and the
# application reads the rigs and runs their first steps
add_test(NAME dem/spreading_rig_generator
  COMMAND ${MELTDEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/spreading_rig_generator.py
          $<TARGET_FILE:meltdem_app> ${CMAKE_SOURCE_DIR}/scripts/make_spreading_rig.py
          ${CMAKE_CURRENT_BINARY_DIR}/dem/spreading_rig_generator)
set_tests_properties(dem/spreading_rig_generator PROPERTIES TIMEOUT 300)

# the flow physics tests (same tolerances) on two ranks: the mesh, the
# multigrid hierarchy and the obstacle forces split between the ranks
add_test(NAME flow/stokes.mpirun=2
  COMMAND ${DEAL_II_MPIEXEC} -np 2 $<TARGET_FILE:meltdem_unit_tests> "[flow]")
set_tests_properties(flow/stokes.mpirun=2 PROPERTIES
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
  PROCESSORS 2)

# the level-set tests on two ranks
# the coupling's rank-crossing state on two ranks
add_test(NAME coupling/unit.mpirun=2
  COMMAND ${DEAL_II_MPIEXEC} -np 2 $<TARGET_FILE:meltdem_unit_tests> "[mpi]")
set_tests_properties(coupling/unit.mpirun=2 PROPERTIES
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
  PROCESSORS 2)
add_test(NAME level_set/unit.mpirun=2
  COMMAND ${DEAL_II_MPIEXEC} -np 2 $<TARGET_FILE:meltdem_unit_tests> "[level_set]")
set_tests_properties(level_set/unit.mpirun=2 PROPERTIES
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
  PROCESSORS 2)

# the two-phase tests on two ranks (the rising bubble's scene included)
add_test(NAME two_phase/unit.mpirun=2
  COMMAND ${DEAL_II_MPIEXEC} -np 2 $<TARGET_FILE:meltdem_unit_tests> "[two_phase]")
set_tests_properties(two_phase/unit.mpirun=2 PROPERTIES
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
  PROCESSORS 2)

# hostile input: mutated parameter and CSV files of every scene kind must end
# with exit 0 and a sound result, or exit 2/3 and a message, within the time
# limit (tests/fuzz/fuzz_inputs.py; doc/reliability.md runs it large)
add_test(NAME input/fuzz
  COMMAND ${MELTDEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_inputs.py
          --meltdem $<TARGET_FILE:meltdem_app>
          --workdir ${CMAKE_CURRENT_BINARY_DIR}/input/fuzz
          --seed 1 --count 48 --timeout 60
          ${CMAKE_CURRENT_SOURCE_DIR}/dem/elastic_impact_3d.prm
          ${CMAKE_CURRENT_SOURCE_DIR}/dem/periodic_bed.prm
          ${CMAKE_CURRENT_SOURCE_DIR}/flow/box_disk_stokes.prm
          ${CMAKE_CURRENT_SOURCE_DIR}/level_set/zalesak_quarter_turn.prm
          ${CMAKE_CURRENT_SOURCE_DIR}/app/two_phase_restart.prm
          ${CMAKE_CURRENT_SOURCE_DIR}/coupling/settling_sphere_3d.prm)
set_tests_properties(input/fuzz PROPERTIES
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
  TIMEOUT 900)
