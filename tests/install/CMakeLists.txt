# Checks of the shipped artefacts: the header as strict C99, the exported and
# versioned symbol table, two copies of the library in one process, and a C99
# program built against the installed tree (pkg-config and find_package).
add_test(NAME install_header_is_strict_c99
  COMMAND ${CMAKE_C_COMPILER} -std=c99 -pedantic-errors -Wall -Wextra -Werror -fsyntax-only
          -I${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/header_only.c)
add_test(NAME install_header_is_cxx
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++11 -pedantic-errors -Wall -Wextra -Werror -fsyntax-only -x c++
          -I${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/header_only.c)
add_test(NAME install_symbols_are_coray_only_and_versioned
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh $<TARGET_FILE:coray>)

add_executable(two_copies_loader two_copies.c)
target_link_libraries(two_copies_loader PRIVATE ${CMAKE_DL_LIBS})
target_include_directories(two_copies_loader PRIVATE ${PROJECT_SOURCE_DIR}/include)
add_test(NAME install_two_copies_in_one_process
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_two_copies.sh $<TARGET_FILE:two_copies_loader>
          $<TARGET_FILE:coray> ${CMAKE_CURRENT_BINARY_DIR}/two_copies)

add_test(NAME install_tree_builds_a_c99_program
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/tree ${CMAKE_C_COMPILER} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_header_is_strict_c99 install_header_is_cxx
  install_symbols_are_coray_only_and_versioned install_two_copies_in_one_process
  install_tree_builds_a_c99_program PROPERTIES LABELS "install")

# The C example in README.md is examples/c/first_program.c, compiles as strict C99 and runs.
add_test(NAME install_readme_example_runs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_example.sh ${PROJECT_SOURCE_DIR}/README.md
          ${PROJECT_SOURCE_DIR}/examples/c/first_program.c
          ${CMAKE_CURRENT_BINARY_DIR}/readme ${CMAKE_C_COMPILER} ${PROJECT_SOURCE_DIR}/include
          $<TARGET_FILE:coray>)
set_tests_properties(install_readme_example_runs PROPERTIES LABELS "install")

# The shared library's ABI against the stored baseline (libabigail's abidw/abidiff).
add_test(NAME install_abi_matches_baseline
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_abi.sh $<TARGET_FILE:coray> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/abi)
set_tests_properties(install_abi_matches_baseline PROPERTIES LABELS "install")
