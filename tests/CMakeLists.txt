# Each tests/test_*.cpp is one GoogleTest executable. Its header comments say
# how ctest runs it:
#   // ctest-ranks: 1 2      MPI sizes to run at (default: 1)
#   // ctest-labels: long    labels (the default suite excludes "long")
#   // ctest-timeout: 600    seconds (default 300)
#   // ctest-libs: anxfsi_fluid   libraries to link (default: anxfsi, all)
#   // ctest-processors: 2  cores the test keeps busy (default: its ranks)
find_package(GTest REQUIRED)
find_program(MPIEXEC_EXECUTABLE NAMES mpirun mpiexec REQUIRED)
set(ANXFSI_MPIEXEC_FLAGS --allow-run-as-root --oversubscribe --bind-to none)

# ctest -j runs the longest tests first when it knows their costs, and a
# fresh build does not (then the long tests can run last; the measured
# effect is in docs/reproducing.md, "1. Build"). So a fresh build starts
# from the costs measured on an idle machine, tests/ctest_costs.txt (ctest's
# own format; refresh it from build/Testing/Temporary/CTestCostData.txt
# after an idle full run). ctest updates the copy as it runs.
set(cost_data ${PROJECT_BINARY_DIR}/Testing/Temporary/CTestCostData.txt)
if(NOT EXISTS ${cost_data})
  configure_file(ctest_costs.txt ${cost_data} COPYONLY)
endif()

add_library(anxfsi_test_main STATIC main.cpp)
target_link_libraries(anxfsi_test_main PUBLIC dolfinx GTest::gtest anxfsi_core)

# The unit tests: seconds each in Release, none of them meshing a fluid core.
# They carry the label "unit" and are what the sanitizer build runs
# (scripts/bootstrap.sh sanitize), which builds only them (target
# anxfsi_unit_tests). Tests that fill a core with TetGen cannot run under
# AddressSanitizer: meshing/core_fill.cpp loads libtet with RTLD_DEEPBIND
# (against libgmsh's clashing tetgenmesh), which ASan refuses
# (github.com/google/sanitizers/issues/611).
set(ANXFSI_UNIT_TESTS test_checkpoint test_config test_coupling_fixed_point
    test_solid_input test_solid_interface_load test_solid_patch test_solid_run
    test_study)
add_custom_target(anxfsi_unit_tests)
add_dependencies(anxfsi_unit_tests ${ANXFSI_UNIT_TESTS})

file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${tests})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE ${ANXFSI_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    ANXFSI_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ANXFSI_BINARY_DIR="${CMAKE_BINARY_DIR}")

  set(ranks 1)
  set(labels "")
  set(timeout 300)
  set(libs anxfsi)
  set(processors 0)
  file(STRINGS ${source} header REGEX "^// ctest-")
  foreach(line ${header})
    if(line MATCHES "^// ctest-ranks:(.*)$")
      separate_arguments(ranks UNIX_COMMAND "${CMAKE_MATCH_1}")
    elseif(line MATCHES "^// ctest-labels:(.*)$")
      separate_arguments(labels UNIX_COMMAND "${CMAKE_MATCH_1}")
    elseif(line MATCHES "^// ctest-timeout: *([0-9]+)")
      set(timeout ${CMAKE_MATCH_1})
    elseif(line MATCHES "^// ctest-processors: *([0-9]+)")
      set(processors ${CMAKE_MATCH_1})
    elseif(line MATCHES "^// ctest-libs:(.*)$")
      separate_arguments(libs UNIX_COMMAND "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  target_link_libraries(${name} PRIVATE anxfsi_test_main ${libs})
  if(name IN_LIST ANXFSI_UNIT_TESTS)
    list(APPEND labels unit)
  endif()
  foreach(n ${ranks})
    if(n EQUAL 1)
      set(test_name ${name})
      add_test(NAME ${test_name} COMMAND ${name}
               WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    else()
      set(test_name ${name}_np${n})
      add_test(NAME ${test_name}
               COMMAND ${MPIEXEC_EXECUTABLE} ${ANXFSI_MPIEXEC_FLAGS} -n ${n}
                       $<TARGET_FILE:${name}>
               WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    endif()
    set(cores ${n})
    if(processors GREATER n)
      set(cores ${processors})
    endif()
    set_tests_properties(${test_name} PROPERTIES TIMEOUT ${timeout}
                         PROCESSORS ${cores} LABELS "${labels};np${n}")
  endforeach()
endforeach()

# The command line: help, dry runs of the shipped cases, and bad input
# rejected with exit code 2 and a message naming the cause.
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh)
set(cli $<TARGET_FILE:anxfsi_cli>)
set(cases ${CMAKE_SOURCE_DIR}/cases)
add_test(NAME cli_help COMMAND ${expect} 0 "mesh.*info.*run|run.*" ${cli} --help)
add_test(NAME cli_dry_run_R2 COMMAND ${expect} 0 "coupling +yes.*aitken"
         ${cli} run ${cases}/R2.toml --dry-run --set time.t_end=0.1)
add_test(NAME cli_dry_run_rigid COMMAND ${expect} 0 "solid +no"
         ${cli} run ${cases}/R2_rigid.toml --dry-run)
add_test(NAME cli_negative_modulus COMMAND ${expect} 2
         "negative_modulus.toml:8:12: solid.youngs_modulus.aneurysm: must be > 0"
         ${cli} run ${CMAKE_CURRENT_SOURCE_DIR}/data/negative_modulus.toml --dry-run)
add_test(NAME cli_bad_override COMMAND ${expect} 2 "--set: time.dt: must be > 0|time.dt: must be > 0"
         ${cli} run ${cases}/R2.toml --dry-run --set time.dt=-1)
add_test(NAME cli_bad_weak_region COMMAND ${expect} 2 "mesh.weak_region: .jagged. is not one of"
         ${cli} run ${cases}/R2.toml --dry-run --set mesh.weak_region=jagged)
add_test(NAME cli_bad_fluid_scheme COMMAND ${expect} 2
         "fluid.scheme: .implicit. is not one of .newton., .semi_implicit."
         ${cli} run ${cases}/R2_rigid.toml --dry-run --set "fluid.scheme=\"implicit\"")
# The viscosity law (forms/laws/fluid/): chosen by name, its constants read
# by the names the law file declares; each refusal names the law, the
# constant and where it was given.
set(rigid_case ${cases}/R2_rigid.toml)
add_test(NAME cli_law_casson COMMAND ${expect} 0 "fluid +yes +ALE .*casson"
         ${cli} run ${rigid_case} --dry-run --set "fluid.viscosity_model=\"casson\""
         --set "fluid.casson={tau_y=0.005,mu_c=0.0035}")
add_test(NAME cli_law_unknown COMMAND ${expect} 2
         "fluid.viscosity_model: .bingham. is not one of .carreau_yasuda., .casson."
         ${cli} run ${rigid_case} --dry-run --set "fluid.viscosity_model=\"bingham\"")
add_test(NAME cli_law_missing_constant COMMAND ${expect} 2
         "--set fluid.viscosity_model=.casson.: fluid.viscosity_model: the law .casson. needs fluid.casson.tau_y .yield stress .Pa."
         ${cli} run ${rigid_case} --dry-run --set "fluid.viscosity_model=\"casson\"")
add_test(NAME cli_law_extra_constant COMMAND ${expect} 2
         "fluid.casson.yield_stress: is not a constant of the viscosity law .casson. .forms/laws/fluid/casson.py declares tau_y, mu_c, m."
         ${cli} run ${rigid_case} --dry-run --set "fluid.viscosity_model=\"casson\""
         --set "fluid.casson={tau_y=0.005,mu_c=0.0035,yield_stress=1}")
add_test(NAME cli_law_fixed_constant COMMAND ${expect} 2
         "fluid.carreau_yasuda.shear_rate_floor: is fixed by the law file forms/laws/fluid/carreau_yasuda.py"
         ${cli} run ${rigid_case} --dry-run --set "fluid.carreau_yasuda.shear_rate_floor=1")
add_test(NAME cli_law_out_of_range COMMAND ${expect} 2
         "casson_out_of_range.toml:11:9: fluid.casson.tau_y: must be >= 0 .got -0.005; viscosity law .casson.: tau_y .yield stress .Pa."
         ${cli} run ${CMAKE_CURRENT_SOURCE_DIR}/data/casson_out_of_range.toml --dry-run)
add_test(NAME cli_law_bound_by_constant COMMAND ${expect} 2
         "fluid.carreau_yasuda.mu_inf: must not exceed mu_0 .0.001."
         ${cli} run ${rigid_case} --dry-run --set fluid.carreau_yasuda.mu_0=0.001)
add_test(NAME cli_info_laws COMMAND ${expect} 0
         "tau_y +Pa +.0, inf. +required +yield stress"
         ${cli} info --laws)
# The wall law (forms/laws/solid/): chosen by name, each constant a table
# by wall region read by the names the law file declares.
set(mooney_rivlin_R2 --set "solid.material=\"mooney_rivlin\"")
add_test(NAME cli_wall_law_mooney_rivlin COMMAND ${expect} 0
         "solid +yes +mixed u-p Simo-Taylor/mooney_rivlin"
         ${cli} run ${cases}/R2.toml --dry-run ${mooney_rivlin_R2}
         --set "solid.mooney_rivlin={c1={artery=1.2e6,aneurysm=0.12e6},c2={artery=0,aneurysm=0}}")
add_test(NAME cli_wall_law_unknown COMMAND ${expect} 2
         "solid.material: .fung. is not one of .holzapfel_gasser_ogden., .mooney_rivlin., .neo_hookean."
         ${cli} run ${cases}/R2.toml --dry-run --set "solid.material=\"fung\"")
add_test(NAME cli_wall_law_missing_constant COMMAND ${expect} 2
         "--set solid.material=.mooney_rivlin.: solid.material: the wall law .mooney_rivlin. needs solid.mooney_rivlin.c1 .first-invariant coefficient .Pa."
         ${cli} run ${cases}/R2.toml --dry-run ${mooney_rivlin_R2})
add_test(NAME cli_wall_law_extra_constant COMMAND ${expect} 2
         "solid.mooney_rivlin.c3: is not a constant of the wall law .mooney_rivlin. .forms/laws/solid/mooney_rivlin.py declares c1, c2."
         ${cli} run ${cases}/R2.toml --dry-run ${mooney_rivlin_R2}
         --set "solid.mooney_rivlin={c1={artery=1e6},c2={artery=0},c3={artery=1}}")
add_test(NAME cli_wall_law_out_of_range COMMAND ${expect} 2
         "mooney_rivlin_out_of_range.toml:15:12: solid.mooney_rivlin.c2.aneurysm: must be >= 0 .got -10000; wall law .mooney_rivlin.: c2"
         ${cli} run ${CMAKE_CURRENT_SOURCE_DIR}/data/mooney_rivlin_out_of_range.toml --dry-run)
add_test(NAME cli_wall_law_region COMMAND ${expect} 2
         "solid.mooney_rivlin.c1.sac: not a solid cell tag"
         ${cli} run ${cases}/R2.toml --dry-run ${mooney_rivlin_R2}
         --set "solid.mooney_rivlin={c1={sac=1e6},c2={artery=0}}")
# The fibre law: its constants, and its fibre-direction field, which the
# program computes on the tube and the sphere-dome aneurysm only.
set(hgo_R2 --set "solid.material=\"holzapfel_gasser_ogden\"")
set(hgo_constants "c10={artery=0.2e6,aneurysm=0.05e6},k1={artery=0.1e6,aneurysm=0.02e6},k2={artery=5,aneurysm=5},fibre_angle={artery=40,aneurysm=40}")
add_test(NAME cli_wall_law_hgo COMMAND ${expect} 0
         "solid +yes +mixed u-p Simo-Taylor/holzapfel_gasser_ogden"
         ${cli} run ${cases}/R2.toml --dry-run ${hgo_R2}
         --set "solid.holzapfel_gasser_ogden={${hgo_constants}}")
add_test(NAME cli_wall_law_hgo_missing_constant COMMAND ${expect} 2
         "solid.material: the wall law .holzapfel_gasser_ogden. needs solid.holzapfel_gasser_ogden.c10 .ground-matrix coefficient"
         ${cli} run ${cases}/R2.toml --dry-run ${hgo_R2})
add_test(NAME cli_wall_law_hgo_extra_constant COMMAND ${expect} 2
         "solid.holzapfel_gasser_ogden.k3: is not a constant of the wall law .holzapfel_gasser_ogden. .forms/laws/solid/holzapfel_gasser_ogden.py declares c10, k1, k2, fibre_angle."
         ${cli} run ${cases}/R2.toml --dry-run ${hgo_R2}
         --set "solid.holzapfel_gasser_ogden={${hgo_constants},k3={artery=1}}")
add_test(NAME cli_wall_law_hgo_out_of_range COMMAND ${expect} 2
         "solid.holzapfel_gasser_ogden.fibre_angle.artery: must not exceed 90 .got 120; wall law .holzapfel_gasser_ogden.: fibre_angle"
         ${cli} run ${cases}/R2.toml --dry-run ${hgo_R2}
         --set "solid.holzapfel_gasser_ogden={${hgo_constants}}"
         --set "solid.holzapfel_gasser_ogden.fibre_angle.artery=120")
add_test(NAME cli_wall_law_hgo_no_field COMMAND ${expect} 2
         "solid.material: the wall law .holzapfel_gasser_ogden. needs the field fibre_direction .*not on mesh.family .aneurysm. with mesh.dome"
         ${cli} run ${cases}/S_ellipsoid.toml --dry-run ${hgo_R2}
         --set "solid.holzapfel_gasser_ogden={${hgo_constants}}")
add_test(NAME cli_info_wall_laws COMMAND ${expect} 0
         "c1 +Pa +.0, inf. +required +first-invariant coefficient"
         ${cli} info --laws)
# The mesh-motion stiffening (forms/laws/mesh_motion/), read like the
# viscosity laws.
set(power_R2 --set "mesh_motion.stiffening=\"inverse_distance_power\"")
add_test(NAME cli_motion_law_power COMMAND ${expect} 0
         "mesh_motion +yes +harmonic extension, stiffening inverse_distance_power"
         ${cli} run ${cases}/R2.toml --dry-run ${power_R2}
         --set mesh_motion.inverse_distance_power.exponent=1)
add_test(NAME cli_motion_law_unknown COMMAND ${expect} 2
         "mesh_motion.stiffening: .laplace. is not one of .inverse_distance_power., .inverse_distance_squared."
         ${cli} run ${cases}/R2.toml --dry-run --set "mesh_motion.stiffening=\"laplace\"")
add_test(NAME cli_motion_law_missing_constant COMMAND ${expect} 2
         "--set mesh_motion.stiffening=.inverse_distance_squared_copy.: mesh_motion.stiffening: the mesh-motion law .inverse_distance_squared_copy. needs mesh_motion.inverse_distance_squared_copy.eps .distance regularisation .m."
         ${cli} run ${cases}/R2.toml --dry-run
         --set "mesh_motion.stiffening=\"inverse_distance_squared_copy\"")
add_test(NAME cli_motion_law_extra_constant COMMAND ${expect} 2
         "mesh_motion.inverse_distance_power.p: is not a constant of the mesh-motion law .inverse_distance_power. .forms/laws/mesh_motion/inverse_distance_power.py declares eps, exponent."
         ${cli} run ${cases}/R2.toml --dry-run ${power_R2}
         --set "mesh_motion.inverse_distance_power={p=2}")
add_test(NAME cli_motion_law_out_of_range COMMAND ${expect} 2
         "motion_law_out_of_range.toml:13:12: mesh_motion.inverse_distance_power.exponent: must not exceed 4 .got 5; mesh-motion law .inverse_distance_power.: exponent"
         ${cli} run ${CMAKE_CURRENT_SOURCE_DIR}/data/motion_law_out_of_range.toml --dry-run)
add_test(NAME cli_info_motion_laws COMMAND ${expect} 0
         "distance_regularisation +m +.0, inf. +default 1e-05"
         ${cli} info --laws)
set(law_tests cli_law_casson cli_law_unknown cli_law_missing_constant
  cli_law_extra_constant cli_law_fixed_constant cli_law_out_of_range
  cli_law_bound_by_constant cli_info_laws
  cli_wall_law_mooney_rivlin cli_wall_law_unknown cli_wall_law_missing_constant
  cli_wall_law_extra_constant cli_wall_law_out_of_range cli_wall_law_region
  cli_info_wall_laws cli_wall_law_hgo cli_wall_law_hgo_missing_constant
  cli_wall_law_hgo_extra_constant cli_wall_law_hgo_out_of_range
  cli_wall_law_hgo_no_field
  cli_motion_law_power cli_motion_law_unknown cli_motion_law_missing_constant
  cli_motion_law_extra_constant cli_motion_law_out_of_range
  cli_info_motion_laws)

# The P2 velocity runs coupled too (semi-implicit only): a coupled case
# accepts it, and refuses it with the Newton scheme.
add_test(NAME cli_p2_velocity_coupled COMMAND ${expect} 0
         "fluid +yes +ALE Navier-Stokes P2-P1 Taylor-Hood.*semi_implicit"
         ${cli} run ${cases}/R2.toml --dry-run --set fluid.velocity_degree=2)
add_test(NAME cli_p2_velocity_coupled_newton COMMAND ${expect} 2
         "fluid.velocity_degree: 2 .Taylor-Hood. needs scheme = .semi_implicit."
         ${cli} run ${cases}/R2.toml --dry-run --set fluid.velocity_degree=2
         --set "fluid.scheme=\"newton\"")
add_test(NAME cli_garbage_msh COMMAND ${expect} 2 "garbage.msh: gmsh cannot read it"
         ${cli} info ${CMAKE_CURRENT_SOURCE_DIR}/data/garbage.msh)
add_test(NAME cli_missing_domain COMMAND ${expect} 2 "nowhere.xdmf does not exist"
         ${cli} info ${CMAKE_CURRENT_BINARY_DIR}/nowhere.xdmf)
add_test(NAME cli_mesh_tube_np2 COMMAND ${expect} 0 "solid mesh: 3696 tetrahedra.*on 2 rank"
         ${MPIEXEC_EXECUTABLE} ${ANXFSI_MPIEXEC_FLAGS} -n 2 ${cli} mesh --family tube
         --level tiny -o ${CMAKE_CURRENT_BINARY_DIR}/cli/tube_tiny)
set_tests_properties(cli_mesh_tube_np2 PROPERTIES PROCESSORS 2)
# Two processes generate bit-identical meshes (restarts, stored values).
add_test(NAME cli_mesh_reproducible COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/same_mesh_twice.sh
         ${cli} ${CMAKE_CURRENT_BINARY_DIR}/cli/reproducible --family tube --level tiny)
# The aneurysm with its conforming weak region (lumen split by OCC).
add_test(NAME cli_mesh_reproducible_aneurysm
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/same_mesh_twice.sh
         ${cli} ${CMAKE_CURRENT_BINARY_DIR}/cli/reproducible_aneurysm --level coarse)
set_tests_properties(cli_help cli_dry_run_R2 cli_dry_run_rigid cli_negative_modulus
  ${law_tests}
  cli_p2_velocity_coupled cli_p2_velocity_coupled_newton
  cli_bad_override cli_bad_weak_region cli_bad_fluid_scheme cli_garbage_msh cli_missing_domain cli_mesh_tube_np2 cli_mesh_reproducible
  cli_mesh_reproducible_aneurysm
  PROPERTIES TIMEOUT 120 ENVIRONMENT "ANXFSI_MESH_CACHE=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache")

# A segmented vessel surface (tests/data/basilar_tip, its README beside it):
# the openings table and a tagged mesh; bad input refused naming the cause.
set(basilar ${CMAKE_CURRENT_SOURCE_DIR}/data/basilar_tip/wall_open.stl.gz)
add_test(NAME cli_surface_basilar_tip COMMAND ${expect} 0
         "outlet_2 \\| \\(39\\.87, 37\\.05, 47\\.33\\) .*\\| 1\\.502 \\|"
         ${cli} mesh --surface ${basilar} -o ${CMAKE_CURRENT_BINARY_DIR}/cli/basilar_tip)
add_test(NAME cli_surface_unknown_unit COMMAND ${expect} 2
         "mesh.length_unit: .inch. is not one of"
         ${cli} mesh --surface ${basilar} --set length_unit=inch)
add_test(NAME cli_surface_ball_without_wall COMMAND ${expect} 2
         "aneurysm ball .* contains no wall"
         ${cli} mesh --surface ${basilar} --set "surface.aneurysm_centre=[0,0,0]"
         --set surface.aneurysm_radius=1 -o ${CMAKE_CURRENT_BINARY_DIR}/cli/no_wall)
add_test(NAME cli_surface_auto_with_ball COMMAND ${expect} 2
         "mesh.surface.aneurysm: .*give no aneurysm_centre"
         ${cli} mesh --surface ${basilar} --set "surface.aneurysm=\"auto\""
         --set "surface.aneurysm_centre=[0,0,0]" --set surface.aneurysm_radius=1)
add_test(NAME cli_surface_missing COMMAND ${expect} 2 "no such file"
         ${cli} mesh --surface ${CMAKE_CURRENT_SOURCE_DIR}/data/nowhere.stl)
add_test(NAME cli_dry_run_basilar_tip_rigid COMMAND ${expect} 0 "solid +no"
         ${cli} run ${cases}/basilar_tip_rigid.toml --dry-run)
add_test(NAME cli_dry_run_basilar_tip COMMAND ${expect} 0
         "outlet=resistance outlet_2=resistance"
         ${cli} run ${cases}/basilar_tip.toml --dry-run)
set_tests_properties(cli_surface_basilar_tip cli_surface_unknown_unit
  cli_surface_ball_without_wall cli_surface_auto_with_ball cli_surface_missing
  cli_dry_run_basilar_tip_rigid
  cli_dry_run_basilar_tip
  PROPERTIES TIMEOUT 120 ENVIRONMENT "ANXFSI_MESH_CACHE=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache")

# Output folders that cannot take the results are refused before any mesh
# is read, naming the path: a file, a path under a file, a folder that
# cannot be created and one that cannot be written (in /proc, since root
# ignores permission bits), on 1 and 2 ranks.
set(not_a_folder ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
add_test(NAME cli_output_is_a_file COMMAND ${expect} 2
         "output folder ${not_a_folder}: exists and is not a folder"
         ${cli} run ${cases}/R2_rigid.toml -o ${not_a_folder})
add_test(NAME cli_output_under_a_file_dry_run COMMAND ${expect} 2
         "output folder ${not_a_folder}/out: ${not_a_folder} is not a folder"
         ${cli} run ${cases}/R2_rigid.toml --dry-run -o ${not_a_folder}/out)
add_test(NAME cli_output_not_creatable_np2 COMMAND ${expect} 2
         "^anxfsi: error: cannot create output folder /proc/anxfsi-out"
         ${MPIEXEC_EXECUTABLE} ${ANXFSI_MPIEXEC_FLAGS} -n 2 ${cli} run
         ${cases}/R2_rigid.toml -o /proc/anxfsi-out)
add_test(NAME cli_output_not_writable COMMAND ${expect} 2
         "cannot write into output folder /proc/self "
         ${cli} run ${cases}/R2_rigid.toml -o /proc/self)
add_test(NAME cli_output_disk_full COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/disk_full.sh
         ${cli} ${cases}/R2_rigid.toml ${cases}/pressure_wave_C.toml)
add_test(NAME cli_unknown_option COMMAND ${expect} 2 "--frobnicate"
         ${cli} run ${cases}/R2_rigid.toml --frobnicate)
set_tests_properties(cli_output_not_creatable_np2 PROPERTIES PROCESSORS 2)
set_tests_properties(cli_output_disk_full PROPERTIES SKIP_RETURN_CODE 77)
set_tests_properties(cli_output_is_a_file cli_output_under_a_file_dry_run
  cli_output_not_creatable_np2 cli_output_not_writable cli_output_disk_full
  cli_unknown_option
  PROPERTIES TIMEOUT 120 ENVIRONMENT "ANXFSI_MESH_CACHE=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache")

# A step that fails on one rank only ends the job with that failure's exit
# code, naming the rank, instead of hanging in the others' collective call;
# failing on every rank, it leaves the checkpoint of the step before.
add_executable(rank_local_failure rank_local_failure.cpp)
target_compile_options(rank_local_failure PRIVATE ${ANXFSI_WARNINGS})
target_link_libraries(rank_local_failure PRIVATE anxfsi)
set(failing_run ${MPIEXEC_EXECUTABLE} ${ANXFSI_MPIEXEC_FLAGS} -n 2
    $<TARGET_FILE:rank_local_failure>)
add_test(NAME run_loop_rank_local_failure_np2 COMMAND ${expect} 6
         "error .rank 1 only, step 2/3.: fluid step 2: the velocity is NaN .rank 1."
         ${failing_run} one ${CMAKE_CURRENT_BINARY_DIR}/cli/rank_local_failure)
add_test(NAME run_loop_collective_failure_np2 COMMAND ${expect} 6
         "failed together .exit code 6, checkpoint of step 1 written.: fluid step 2"
         ${failing_run} all ${CMAKE_CURRENT_BINARY_DIR}/cli/collective_failure)
set_tests_properties(run_loop_rank_local_failure_np2 run_loop_collective_failure_np2
  PROPERTIES PROCESSORS 2 TIMEOUT 60)

# Whole runs from case files, kept short: a rigid and a solid-only case.
add_test(NAME cli_run_rigid_R2 COMMAND ${expect} 0 "results in .*fluid.xdmf"
         ${MPIEXEC_EXECUTABLE} ${ANXFSI_MPIEXEC_FLAGS} -n 2 ${cli} run ${cases}/R2_rigid.toml
         -o ${CMAKE_CURRENT_BINARY_DIR}/cli/R2_rigid --set time.t_end=0.01)
add_test(NAME cli_run_solid_R2_wall COMMAND ${expect} 0 "results in .*displacement.xdmf"
         ${cli} run ${cases}/R2_wall_inflation.toml -o ${CMAKE_CURRENT_BINARY_DIR}/cli/R2_wall
         --set solid.load_steps=2)
set_tests_properties(cli_run_rigid_R2 PROPERTIES PROCESSORS 2)
set_tests_properties(cli_run_rigid_R2 cli_run_solid_R2_wall PROPERTIES TIMEOUT 300
  ENVIRONMENT "ANXFSI_MESH_CACHE=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache")

# [petsc.PREFIX] options (issue #17): an option PETSc rejects, one that no
# solver reads once set up, or one of no solver of the run stops the run
# with exit code 2 naming it, in serial and on 2 ranks; an error on one rank
# only does not hang the other; valid options (monitors, the fluid's inner
# solvers, hypre, MUMPS) run. One step of the tiny rigid R mesh and of the
# tiny pressure-wave tube. expect.sh matches its pattern line by line: a
# valid run's exit code 0 says every option was read (or the run stops with
# 2), its pattern that one of the options took effect.
set(tiny_rigid ${cases}/R2_rigid.toml --set mesh.sizes.core_size=1.0
    --set mesh.sizes.bl_first_layer=0.1 --set mesh.sizes.bl_total=0.2
    --set mesh.sizes.solid_layers=1 --set time.t_end=0.005)
set(tiny_tube ${cases}/pressure_wave_C.toml --set mesh.level=tiny
    --set time.t_end=5e-5)
set(petsc_out ${CMAKE_CURRENT_BINARY_DIR}/cli/petsc)
set(mpirun2 ${MPIEXEC_EXECUTABLE} ${ANXFSI_MPIEXEC_FLAGS} -n 2)
set(bad_type "petsc.fluid_.ksp_type=\"nonsense\"")
set(bad_type_error
    "^anxfsi: error: \\[petsc.fluid_\\] ksp_type = .nonsense.: PETSc rejects it: KSPSetFromOptions failed .*Unable to find requested KSP type nonsense")
set(misspelt_error
    "^anxfsi: error: \\[petsc.fluid_\\] ksp_rtoll: no solver reads this PETSc option")
add_test(NAME cli_petsc_bad_type COMMAND ${expect} 2 "${bad_type_error}"
         ${cli} run ${tiny_rigid} -o ${petsc_out}/bad_type --set ${bad_type})
add_test(NAME cli_petsc_bad_type_np2 COMMAND ${expect} 2 "${bad_type_error}"
         ${mpirun2} ${cli} run ${tiny_rigid} -o ${petsc_out}/bad_type_np2
         --set ${bad_type})
add_test(NAME cli_petsc_bad_value COMMAND ${expect} 2
         "\\[petsc.fluid_\\] ksp_rtol = .1e-6x.: PETSc rejects it: .*1e-6x"
         ${cli} run ${tiny_rigid} -o ${petsc_out}/bad_value
         --set "petsc.fluid_.ksp_rtol=\"1e-6x\"")
add_test(NAME cli_petsc_misspelt COMMAND ${expect} 2 "${misspelt_error}"
         ${cli} run ${tiny_rigid} -o ${petsc_out}/misspelt
         --set "petsc.fluid_.ksp_rtoll=\"1e-6\"")
add_test(NAME cli_petsc_misspelt_np2 COMMAND ${expect} 2 "${misspelt_error}"
         ${mpirun2} ${cli} run ${tiny_rigid} -o ${petsc_out}/misspelt_np2
         --set "petsc.fluid_.ksp_rtoll=\"1e-6\"")
add_test(NAME cli_petsc_misspelt_inner COMMAND ${expect} 2
         "\\[petsc.fluid_\\] fieldsplit_u_ksp_rtoll: no solver reads"
         ${cli} run ${tiny_rigid} -o ${petsc_out}/misspelt_inner
         --set "petsc.fluid_.fieldsplit_u_ksp_rtoll=\"1e-6\"")
add_test(NAME cli_petsc_other_type COMMAND ${expect} 2
         "\\[petsc.mesh_motion_\\] ksp_gmres_restart: no solver reads"
         ${cli} run ${tiny_tube} -o ${petsc_out}/other_type
         --set "petsc.mesh_motion_.ksp_gmres_restart=\"50\"")
add_test(NAME cli_petsc_no_solver COMMAND ${expect} 2
         "\\[petsc.solid_\\] ksp_type: no solver of this run reads this option"
         ${cli} run ${tiny_rigid} --dry-run --set "petsc.solid_.ksp_type=\"gmres\"")
# Rank 0 alone gets the bad type: it waits 30 s for the other rank, stuck
# in a collective, then ends both (MPI_Abort).
add_test(NAME cli_petsc_rank_only_np2 COMMAND ${expect} 2
         "anxfsi: error \\(rank 0 only\\): \\[petsc.fluid_\\] ksp_type = .nonsense."
         ${MPIEXEC_EXECUTABLE} ${ANXFSI_MPIEXEC_FLAGS}
         -n 1 ${cli} run ${tiny_rigid} -o ${petsc_out}/rank_only --set ${bad_type}
         : -n 1 ${cli} run ${tiny_rigid} -o ${petsc_out}/rank_only)
add_test(NAME cli_petsc_valid_rigid COMMAND ${expect} 0
         "Linear fluid_fieldsplit_u_ solve converged"
         ${cli} run ${tiny_rigid} -o ${petsc_out}/valid_rigid
         --set "petsc.fluid_.ksp_rtol=\"1e-9\""
         --set "petsc.fluid_.ksp_monitor=\"\""
         --set "petsc.fluid_.ksp_converged_reason=\"\""
         --set "petsc.fluid_.fieldsplit_u_ksp_converged_reason=\"\""
         --set "petsc.fluid_.fieldsplit_u_sub_pc_factor_levels=\"1\""
         --set "petsc.fluid_.fieldsplit_p_laplacian_pc_hypre_boomeramg_strong_threshold=\"0.5\"")
# The Laplacian's own AMG defaults (HMIS, ...) are not the user's options:
# another pc_type there leaves none of them unread.
add_test(NAME cli_petsc_laplacian_gamg COMMAND ${expect} 0
         "Linear fluid_ solve converged"
         ${cli} run ${tiny_rigid} -o ${petsc_out}/laplacian_gamg
         --set "petsc.fluid_.ksp_converged_reason=\"\""
         --set "petsc.fluid_fieldsplit_p_laplacian_.pc_type=\"gamg\"")
# ... while the user's own BoomerAMG option there, which gamg does not
# read, is refused as any unread option is (looking for it must not mark
# it used).
add_test(NAME cli_petsc_laplacian_unread_amg_option COMMAND ${expect} 2
         "pc_hypre_boomeramg_P_max: no solver reads"
         ${cli} run ${tiny_rigid} -o ${petsc_out}/laplacian_unread
         --set "petsc.fluid_fieldsplit_p_laplacian_.pc_type=\"gamg\""
         --set "petsc.fluid_fieldsplit_p_laplacian_.pc_hypre_boomeramg_P_max=\"4\"")
add_test(NAME cli_petsc_valid_rigid_np2 COMMAND ${expect} 0
         "KSP Residual norm"
         ${mpirun2} ${cli} run ${tiny_rigid} -o ${petsc_out}/valid_rigid_np2
         --set "fluid.schur_preconditioner=\"selfp\""
         --set "petsc.fluid_.ksp_monitor=\"\""
         --set "petsc.fluid_.fieldsplit_u_pc_type=\"hypre\""
         --set "petsc.fluid_.fieldsplit_u_pc_hypre_boomeramg_max_iter=\"2\""
         --set "petsc.fluid_.fieldsplit_p_pc_hypre_boomeramg_strong_threshold=\"0.5\"")
add_test(NAME cli_petsc_valid_fsi COMMAND ${expect} 0
         "Linear solid_ solve converged"
         ${cli} run ${tiny_tube} -o ${petsc_out}/valid_fsi
         --set "petsc.mesh_motion_.ksp_rtol=\"1e-11\""
         --set "petsc.mesh_motion_.ksp_converged_reason=\"\""
         --set "petsc.mesh_motion_.pc_hypre_boomeramg_strong_threshold=\"0.6\""
         --set "petsc.solid_.ksp_converged_reason=\"\""
         --set "petsc.solid_.mat_mumps_icntl_14=\"40\"")
# A linear solve that fails names why: the KSP's reason by name, and for a
# MUMPS factorisation its INFOG(1) and what to change (here a memory limit
# of 1 MB per rank, on 2 ranks: INFOG is read on every rank).
add_test(NAME cli_petsc_solid_factorisation_fails_np2 COMMAND ${expect} 1
         "^anxfsi: error: solid step 1 .*linear solve failed: DIVERGED_PC_FAILED .reason -11.: preconditioner FACTOR_OTHER; MUMPS INFOG.1. = -19, .*mat_mumps_icntl_23 .MB per rank. is too small"
         ${mpirun2} ${cli} run ${tiny_tube} -o ${petsc_out}/mumps_memory
         --set "petsc.solid_.mat_mumps_icntl_23=\"1\"")
add_test(NAME cli_petsc_fluid_solve_fails COMMAND ${expect} 1
         "^anxfsi: error: NavierStokes: linear solve failed at t = 0.005.*: DIVERGED_ITS .reason -3.$"
         ${cli} run ${tiny_rigid} -o ${petsc_out}/fluid_max_it
         --set "petsc.fluid_.ksp_max_it=\"2\"")
# -v on 2 ranks: the wall's Newton lines hold collective maxima and norms,
# which every rank computes (when rank 0 alone did, the run hung).
add_test(NAME cli_verbose_fsi_np2 COMMAND ${expect} 0
         "solid step 1 .*: Newton 0 .R. = .* max.u. = "
         ${mpirun2} ${cli} run ${tiny_tube} -v -o ${petsc_out}/verbose_np2)
set(petsc_tests cli_petsc_bad_type cli_petsc_bad_type_np2 cli_petsc_bad_value
  cli_petsc_misspelt cli_petsc_misspelt_np2 cli_petsc_misspelt_inner
  cli_petsc_other_type cli_petsc_no_solver cli_petsc_rank_only_np2
  cli_petsc_valid_rigid cli_petsc_valid_rigid_np2 cli_petsc_valid_fsi
  cli_petsc_solid_factorisation_fails_np2 cli_petsc_fluid_solve_fails
  cli_verbose_fsi_np2)
set_tests_properties(${petsc_tests} PROPERTIES TIMEOUT 120
  ENVIRONMENT "ANXFSI_MESH_CACHE=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache")
set_tests_properties(cli_petsc_bad_type_np2 cli_petsc_misspelt_np2
  cli_petsc_rank_only_np2 cli_petsc_valid_rigid_np2
  cli_petsc_solid_factorisation_fails_np2 cli_verbose_fsi_np2
  PROPERTIES PROCESSORS 2)

# output.fields chooses the fields a run writes (rigid, coupled, solid-only).
add_test(NAME cli_output_fields COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/output_fields.sh
         ${cli} ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli/output_fields)
set_tests_properties(cli_output_fields PROPERTIES TIMEOUT 300
  ENVIRONMENT "ANXFSI_MESH_CACHE=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache")

# The aneurysm region as the field `aneurysm` of wall.xdmf and fluid.xdmf:
# the mesh's tag, serial, restarted, 2 ranks, coupled; none on the tube.
# Its own mesh cache: a cache may hold one mesh tagged two ways.
add_test(NAME cli_aneurysm_field COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/aneurysm_field.sh
         ${cli} ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli/aneurysm_field)
set_tests_properties(cli_aneurysm_field PROPERTIES TIMEOUT 300 PROCESSORS 2)

# `anxfsi study` on real short runs: runs, resumes, reruns, lists, --emit slurm.
add_test(NAME cli_study COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/study.sh ${cli}
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli/study)
set_tests_properties(cli_study PROPERTIES PROCESSORS 2 TIMEOUT 600
  ENVIRONMENT "ANXFSI_MESH_CACHE=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache")

# A real Slurm (Debian slurm-wlm and munge, started by the test in a
# temporary folder) runs a study written by --emit slurm: a job cut by its
# time limit, submitted again, continues from its checkpoint; the report job
# runs after the cases. Skipped (77) only when Slurm cannot start here.
add_test(NAME cli_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/slurm.sh ${cli}
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli/slurm)
set_tests_properties(cli_slurm PROPERTIES PROCESSORS 2 TIMEOUT 900 SKIP_RETURN_CODE 77
  LABELS slurm ENVIRONMENT "ANXFSI_MESH_CACHE=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache")

# Checkpoint/restart (issue #6): exact continuation in serial, on 2 ranks,
# across rank counts, after kill -9, for a rigid run; refused restarts;
# failure checkpoints of a diverging rigid run and of a coupled run whose
# coupling fails after step 2 (issue #17), and the restart from the latter.
foreach(t fsi_serial fsi_p2 fsi_np2 fsi_ranks kill rigid errors failures
        coupling_failure fsi_serial_newton rigid_newton stop_serial stop_np2
        rigid_p2 fsi_p2_velocity)
  add_test(NAME cli_restart_${t}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/restart.sh ${cli}
                   ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli/restart ${t})
endforeach()
set_tests_properties(cli_restart_fsi_np2 cli_restart_fsi_ranks cli_restart_kill
  cli_restart_stop_np2 PROPERTIES PROCESSORS 2)
set_tests_properties(cli_restart_fsi_serial cli_restart_fsi_p2 cli_restart_fsi_np2 cli_restart_fsi_ranks
  cli_restart_kill cli_restart_rigid cli_restart_errors cli_restart_failures
  cli_restart_coupling_failure cli_restart_fsi_serial_newton cli_restart_rigid_newton
  cli_restart_stop_serial cli_restart_stop_np2 cli_restart_rigid_p2
  cli_restart_fsi_p2_velocity
  PROPERTIES TIMEOUT 600
  ENVIRONMENT "ANXFSI_MESH_CACHE=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache")

# The Windkessel outlet from a case file (issue #18): each step's P_out is
# the 0D recursion of its Q_out, in a rigid run continued from a checkpoint
# and in a coupled one with a pressure inlet.
foreach(t rigid fsi)
  add_test(NAME cli_windkessel_${t}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/windkessel.sh ${cli}
                   ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli/windkessel ${t})
endforeach()
set_tests_properties(cli_windkessel_rigid cli_windkessel_fsi PROPERTIES
  TIMEOUT 300
  ENVIRONMENT "ANXFSI_MESH_CACHE=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache")

# A wall ten times lighter than the blood (issue #32): one step of the tiny
# tube at rho_s = 100 kg/m3, dt 0.1 ms, must pass the wall's first solves
# (converged, or the coupling's exit 4 named; the wall Newton's failure in
# sub-iteration 2 was exit 1), and a wall solve the coupling retries must
# have stopped as stalled, not at the iteration limit; prints its
# sub-iterations.
add_test(NAME cli_light_wall
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/light_wall.sh ${cli}
                 ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli/light_wall 100 1)
set_tests_properties(cli_light_wall PROPERTIES
  TIMEOUT 300
  ENVIRONMENT "ANXFSI_MESH_CACHE=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache")

# Postprocessing (Debian /usr/bin/python3): the report from the stored run
# folders of data/runs; the Table 2 spots on the wall of data/runs/R2_rigid;
# the Richardson estimate of postprocess/wss_levels.py;
# the ParaView views (pvpython, Debian python3-paraview, which
# scripts/bootstrap.sh installs; skipped, exit 77, only without it) of
# data/views and data/runs/R2_rigid, checked against the runs' files.
set(ANXFSI_PYTHON /usr/bin/python3)
add_test(NAME postprocess_report
         COMMAND ${ANXFSI_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/postprocess/test_report.py
                 ${CMAKE_CURRENT_BINARY_DIR}/postprocess)
add_test(NAME postprocess_spots
         COMMAND ${ANXFSI_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/postprocess/test_spots.py
                 ${CMAKE_CURRENT_BINARY_DIR}/postprocess/spots)
add_test(NAME postprocess_scene
         COMMAND ${ANXFSI_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/postprocess/test_scene.py)
add_test(NAME postprocess_wss_levels
         COMMAND ${ANXFSI_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/postprocess/test_wss_levels.py)
add_test(NAME postprocess_pvpython
         COMMAND ${ANXFSI_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/postprocess/test_views.py
                 ${CMAKE_CURRENT_BINARY_DIR}/postprocess/views)
set_tests_properties(postprocess_report postprocess_spots postprocess_wss_levels
                     postprocess_scene postprocess_pvpython
                     PROPERTIES TIMEOUT 300)
set_tests_properties(postprocess_pvpython PROPERTIES SKIP_RETURN_CODE 77)

# The sanitizer build (ANXFSI_SANITIZE): run-time options for every test.
# Any ASan or UBSan report fails the test; so does a leak, except those
# inside Open MPI and gmsh (tests/lsan.supp, which needs the slower full
# unwinding and MPI's plug-ins kept loaded to name the libraries in a leak's
# stack).
if(ANXFSI_SANITIZE)
  get_property(all_tests DIRECTORY PROPERTY TESTS)
  set_property(TEST ${all_tests} APPEND PROPERTY ENVIRONMENT
    "ASAN_OPTIONS=fast_unwind_on_malloc=0:detect_stack_use_after_return=1:strict_string_checks=1"
    "OMPI_MCA_mca_base_component_disable_dlclose=1"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1"
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endif()
