# Out-of-tree development: install, build the numbered examples of core/examples against the install as
# separate projects, run them (out_of_tree_test.sh).
add_test(NAME out_of_tree_plugin
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work "${HAPTEL_SANITIZE}")
set_tests_properties(out_of_tree_plugin PROPERTIES TIMEOUT 300 ENVIRONMENT "HAPTEL_PLUGIN_PATH=")
