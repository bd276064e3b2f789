# docs/RESULTS.md is generated from the committed per-run results (deploy/results_doc.py): it must
# be what its template and the data give, so that no figure in it drifts from the data
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docs_results_current_test
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/deploy/results_doc.py --check)
set_tests_properties(docs_results_current_test PROPERTIES LABELS unit TIMEOUT 60)
add_test(NAME docs_results_statistics_test
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/deploy/results_doc.py --self-test)
set_tests_properties(docs_results_statistics_test PROPERTIES LABELS unit TIMEOUT 60)
