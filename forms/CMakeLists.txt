# Every forms/<name>.py is a UFL file compiled by FFCx into C kernels at build
# time, into its own static library anxfsi_form_<name> (so one component's
# forms never block another's build). Files starting with "_" are shared
# UFL helpers imported by the forms. FFCx names the generated code after a
# form file's module-level names (form_<file>_<name>, and the coefficient
# and constant names the C++ binds by), so a form file assigns each form,
# coefficient and constant the solver uses to a module-level name.
file(GLOB helpers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/_*.py)
file(GLOB forms CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.py)
# All of them, for tools that parse our sources without building them
# (clang-tidy in scripts/lint.sh needs the generated headers).
add_custom_target(anxfsi_forms)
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
  add_library(anxfsi_form_${name} STATIC ${out}/${name}.c)
  target_include_directories(anxfsi_form_${name} PUBLIC ${out})
  target_link_libraries(anxfsi_form_${name} PUBLIC dolfinx)
  target_compile_options(anxfsi_form_${name} PRIVATE -O2 -w)
  add_dependencies(anxfsi_forms anxfsi_form_${name})
endforeach()
