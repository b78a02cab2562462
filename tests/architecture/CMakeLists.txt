# The layer rule of docs/architecture.md on the real tree's includes and link graph, and proof that both checks
# can fail.
if(NOT DIFFBOT_BUILD_TESTS)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "tests/architecture: no python3, the layer check is not registered")
  return()
endif()

set(_dir ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME architecture.layers
         COMMAND ${Python3_EXECUTABLE} ${_dir}/check_layers.py --root ${PROJECT_SOURCE_DIR})
add_test(NAME architecture.layers_rejects_forbidden_include
         COMMAND ${Python3_EXECUTABLE} ${_dir}/check_layers_selftest.py forbidden)
add_test(NAME architecture.layers_rejects_sim_in_a_shipped_program
         COMMAND ${Python3_EXECUTABLE} ${_dir}/check_layers_selftest.py shipped)
add_test(NAME architecture.layers_rejects_sim_back_edges
         COMMAND ${Python3_EXECUTABLE} ${_dir}/check_layers_selftest.py sim_stack)
add_test(NAME architecture.layers_rejects_unresolved_include
         COMMAND ${Python3_EXECUTABLE} ${_dir}/check_layers_selftest.py unresolved)
add_test(NAME architecture.layers_rejects_file_outside_components
         COMMAND ${Python3_EXECUTABLE} ${_dir}/check_layers_selftest.py unplaced)
add_test(NAME architecture.layers_rejects_malformed_rule
         COMMAND ${Python3_EXECUTABLE} ${_dir}/check_layers_selftest.py malformed)
# The link graph (cmake/DiffbotLinkGraph.cmake, written at configure time) against the same rule.
add_test(NAME architecture.links
         COMMAND ${Python3_EXECUTABLE} ${_dir}/check_links.py --graph ${CMAKE_BINARY_DIR}/link_graph.tsv
                 --rule ${PROJECT_SOURCE_DIR}/docs/architecture.md)
add_test(NAME architecture.links_rejects_upward_edges
         COMMAND ${Python3_EXECUTABLE} ${_dir}/check_links_selftest.py)
set_tests_properties(architecture.links architecture.links_rejects_upward_edges
                     PROPERTIES LABELS "unit;architecture" TIMEOUT 60)
set_tests_properties(architecture.layers architecture.layers_rejects_forbidden_include
                     architecture.layers_rejects_sim_in_a_shipped_program
                     architecture.layers_rejects_sim_back_edges
                     architecture.layers_rejects_unresolved_include
                     architecture.layers_rejects_file_outside_components
                     architecture.layers_rejects_malformed_rule
                     PROPERTIES LABELS "unit;architecture" TIMEOUT 120)
