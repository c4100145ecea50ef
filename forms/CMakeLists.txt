# Every forms/<name>.py is a UFL file compiled by FFCx into C kernels at build
# time, into its own static library anxfsi_form_<name> (so one component's
# forms never block another's build). Files starting with "_" are shared
# UFL helpers imported by the forms. FFCx names the generated code after a
# form file's module-level names (form_<file>_<name>, and the coefficient
# and constant names the C++ binds by), so a form file assigns each form,
# coefficient and constant the solver uses to a module-level name. The
# viscosity laws (laws/fluid/) are compiled by the second half of this file.
file(GLOB helpers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/_*.py)
file(GLOB forms CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.py)
# All of them, for tools that parse our sources without building them
# (clang-tidy in scripts/lint.sh needs the generated headers).
add_custom_target(anxfsi_forms)
# The static library anxfsi_form_<name> of FFCx's <out>/<name>.c.
function(add_form_library name out)
  add_library(anxfsi_form_${name} STATIC ${out}/${name}.c)
  target_include_directories(anxfsi_form_${name} PUBLIC ${out})
  target_link_libraries(anxfsi_form_${name} PUBLIC dolfinx)
  target_compile_options(anxfsi_form_${name} PRIVATE -O2 -w)
  add_dependencies(anxfsi_forms anxfsi_form_${name})
endfunction()
foreach(form ${forms})
  get_filename_component(name ${form} NAME_WE)
  if(name MATCHES "^_")
    continue()
  endif()
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${name})
  add_custom_command(
    OUTPUT ${out}/${name}.c ${out}/${name}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}
            ${ANXFSI_PYTHON} -m ffcx ${form} -o ${out}
    DEPENDS ${form} ${helpers} ${PROJECT_SOURCE_DIR}/cpp/anxfsi/core/tags.h
    COMMENT "FFCx: forms/${name}.py"
    VERBATIM)
  add_form_library(${name} ${out})
endforeach()

# The viscosity laws: every forms/laws/fluid/<law>.py (and, in a build with
# tests, tests/laws/fluid/<law>.py) becomes one form file per fluid scheme,
# written by generate_laws.py and compiled like the forms above into
# anxfsi_form_fluid_<law>_<scheme>, and one entry of the registry
# (anxfsi_viscosity_laws: viscosity_laws() of
# cpp/anxfsi/fluid/viscosity_laws.h), which the solver and the case reader
# look laws up in. ANXFSI_FLUID_LAWS limits the build to the laws named.
set(ANXFSI_FLUID_LAWS "" CACHE STRING
    "Viscosity laws to compile (;-separated law names; empty: all found)")
set(law_dirs ${CMAKE_CURRENT_SOURCE_DIR}/laws/fluid)
if(BUILD_TESTING)
  list(APPEND law_dirs ${PROJECT_SOURCE_DIR}/tests/laws/fluid)
endif()
set(law_files "")
foreach(dir ${law_dirs})
  file(GLOB found CONFIGURE_DEPENDS ${dir}/*.py)
  list(APPEND law_files ${found})
endforeach()
set(generator ${CMAKE_CURRENT_SOURCE_DIR}/laws/generate_laws.py)
set(law_schemes newton semi_implicit p2_semi_implicit) # generate_laws.VARIANTS
set(registry ${CMAKE_CURRENT_BINARY_DIR}/viscosity_law_registry.cpp)
set(registered "")
set(law_form_libraries "")
foreach(law_file ${law_files})
  get_filename_component(law ${law_file} NAME_WE)
  if(ANXFSI_FLUID_LAWS AND NOT law IN_LIST ANXFSI_FLUID_LAWS)
    continue()
  endif()
  list(APPEND registered ${law_file})
  file(RELATIVE_PATH law_source ${PROJECT_SOURCE_DIR} ${law_file})
  foreach(scheme ${law_schemes})
    set(name fluid_${law}_${scheme})
    set(out ${CMAKE_CURRENT_BINARY_DIR}/${name})
    add_custom_command(
      OUTPUT ${out}/${name}.c ${out}/${name}.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
      COMMAND ${ANXFSI_PYTHON} ${generator} form ${law_file} ${scheme}
              ${out}/${name}.py
      COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}
              ${ANXFSI_PYTHON} -m ffcx ${out}/${name}.py -o ${out}
      DEPENDS ${law_file} ${generator} ${helpers}
              ${PROJECT_SOURCE_DIR}/cpp/anxfsi/core/tags.h
      COMMENT "FFCx: viscosity law ${law} (${law_source}), scheme ${scheme}"
      VERBATIM)
    add_form_library(${name} ${out})
    list(APPEND law_form_libraries anxfsi_form_${name})
  endforeach()
endforeach()
if(NOT registered)
  message(FATAL_ERROR "no viscosity law to compile (ANXFSI_FLUID_LAWS = "
                      "${ANXFSI_FLUID_LAWS})")
endif()
add_custom_command(
  OUTPUT ${registry}
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}
          ${ANXFSI_PYTHON} ${generator} registry ${registry}
          --root ${PROJECT_SOURCE_DIR} ${registered}
  DEPENDS ${registered} ${generator} ${helpers}
  COMMENT "Registering the viscosity laws"
  VERBATIM)
add_library(anxfsi_viscosity_laws STATIC ${registry})
target_include_directories(anxfsi_viscosity_laws PUBLIC
                           ${PROJECT_SOURCE_DIR}/cpp)
target_link_libraries(anxfsi_viscosity_laws PUBLIC dolfinx
                      ${law_form_libraries})
add_dependencies(anxfsi_forms anxfsi_viscosity_laws)
