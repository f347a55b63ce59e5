# Generates C++ headers and Python modules from lcmtypes/*.lcm with lcm-gen at build time.
# The lcm-gen of the LCM whose C++ headers we compile against (Debian's 1.3, found through lcm.pc):
# the C++ that PyPI's lcm-gen 1.5 writes does not compile against 1.3's lcm_coretypes.h, and a .venv
# on PATH would otherwise put that one first.
pkg_get_variable(PIGEON_LCM_PREFIX lcm prefix)
find_program(LCM_GEN_EXECUTABLE lcm-gen HINTS ${PIGEON_LCM_PREFIX}/bin NO_DEFAULT_PATH)
find_program(LCM_GEN_EXECUTABLE lcm-gen REQUIRED)

function(pigeon_generate_lcmtypes cpp_dir_var python_dir_var)
  file(GLOB lcm_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lcmtypes/*.lcm)
  set(cpp_dir ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes/cpp)
  set(python_dir ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes/python)
  set(stamp ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes/generated.stamp)
  # Every generated header named as a product: without them Ninja, not knowing the command writes
  # them, compiled sources against the previous headers in the build that regenerated them.
  set(generated_headers "")
  foreach(lcm_file ${lcm_files})
    get_filename_component(type_name ${lcm_file} NAME_WE)
    list(APPEND generated_headers ${cpp_dir}/pigeon_msgs/${type_name}.hpp)
  endforeach()
  add_custom_command(
    OUTPUT ${stamp}
    BYPRODUCTS ${generated_headers}
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${cpp_dir}
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${python_dir}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cpp_dir} ${python_dir}
    COMMAND ${LCM_GEN_EXECUTABLE} --cpp --cpp-hpath ${cpp_dir} --python --ppath ${python_dir} ${lcm_files}
    COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
    DEPENDS ${lcm_files}
    COMMENT "lcm-gen: C++ and Python message types"
    VERBATIM)
  add_custom_target(pigeon_lcmtypes ALL DEPENDS ${stamp})
  set(${cpp_dir_var} ${cpp_dir} PARENT_SCOPE)
  set(${python_dir_var} ${python_dir} PARENT_SCOPE)
endfunction()
