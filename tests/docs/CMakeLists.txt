# The manual (docs/): its code snippets are the example files the other tests run.
evo_test(docs_snippets_test snippets_test.cpp)
target_compile_definitions(docs_snippets_test PRIVATE EVO_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

evo_test(docs_problems_test problems_page_test.cpp)
target_link_libraries(docs_problems_test PRIVATE evo_sim)
target_compile_definitions(docs_problems_test PRIVATE EVO_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

evo_test(docs_manual_test manual_test.cpp)
target_compile_definitions(docs_manual_test PRIVATE EVO_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
